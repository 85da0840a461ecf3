//! The browser API and the session in Node.js: `wasm-pack test --node -- --no-default-features
//! --test 'wasm_*'` (see `check.sh`). No `run_in_browser` here, so this file is what the Node.js
//! run tests; the browser run skips it (the scheme is in `tests/wasm_browser.rs`). The real core's
//! cases (`wasm_shared/core_cases.rs`, the same as in the browser) are in the module `core_cases`.
//!
//! It checks on wasm32 the paper's claim that the end-to-end check makes on the page: with the
//! dynamical corrector on, the wave-frequency thrust is small; switched off, the thrusters follow
//! the waves and the amplitude rises by orders of magnitude in surge and yaw.
#![cfg(target_arch = "wasm32")]

/// The tuning identities, the whole `paper1` run against the native golden file, and errors that
/// stay errors (no panic) in wasm.
mod core_cases {
    include!("wasm_shared/core_cases.rs");
}

use dp_lab::web_api::DpLab;
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

fn js(s: &str) -> JsValue {
    JsValue::from_str(s)
}

fn step(api: &DpLab, n: u32) {
    let out = api.step(JsValue::from(n));
    assert_eq!(out.as_f64(), Some(f64::from(n)), "step({n}) gave {out:?}");
}

fn state(api: &DpLab) -> serde_json::Value {
    let text = api.state();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("state() is not JSON ({e}): {text}"))
}

fn amp(s: &serde_json::Value) -> [f64; 3] {
    let a = s["wave_thrust_amp"].as_array().unwrap_or_else(|| panic!("no wave_thrust_amp: {s}"));
    [0, 1, 2].map(|i| a[i].as_f64().expect("amplitude is a number"))
}

#[wasm_bindgen_test]
fn api_round_trip_in_node() {
    let api = DpLab::new();
    assert_eq!(api.set(js("estimator.gain"), js("0.2")), "");
    assert_eq!(api.get(js("estimator.gain")), "0.2");
    assert!(api.set(js("no.such.key"), js("1")).contains("no.such.key"));
    assert!(!api.speed(JsValue::from_f64(-1.0)).is_empty());
    assert!(api.set(JsValue::symbol(None), js("1")).starts_with("error: set: key must be a string"));
    step(&api, 100);
    assert!((state(&api)["t"].as_f64().expect("t") - 5.0).abs() < 1e-9);
}

#[wasm_bindgen_test]
fn switching_the_corrector_off_lets_wave_thrust_through() {
    let api = DpLab::new();
    // paper1: dt = 0.05 s; the corrector switches from astatic to dynamical at 200 s.
    step(&api, 6000); // 300 s
    let on = state(&api);
    assert_eq!(on["mode"], "dynamical", "{on}");
    assert!(on["error"].is_null(), "{on}");
    let a_on = amp(&on);
    assert_eq!(api.set(js("corrector.mode"), js("off")), "");
    step(&api, 1600); // 80 s: several wave periods (2π/0.455 ≈ 13.8 s)
    let off = state(&api);
    assert_eq!(off["mode"], "off", "{off}");
    let a_off = amp(&off);
    for (i, axis) in [(0, "X"), (2, "N")] {
        let ratio = a_off[i] / a_on[i];
        assert!(ratio > 100.0, "{axis}: {:.3e} → {:.3e} is only ×{ratio:.1}", a_on[i], a_off[i]);
    }
}
