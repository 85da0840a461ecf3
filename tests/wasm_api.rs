//! The browser API `window.dpLab` ([`dp_lab::web_api::DpLab`]) in a real browser:
//! `wasm-pack test --headless --chrome -- --no-default-features --test 'wasm_*'` (see `check.sh`).
//!
//! Test files of this crate for wasm32 follow one scheme:
//! - `tests/wasm_*.rs` start with `#![cfg(target_arch = "wasm32")]`;
//! - files that call `wasm_bindgen_test_configure!(run_in_browser)` (this one, `wasm_core.rs`) run
//!   only under `wasm-pack test --headless --chrome`;
//! - `wasm_node.rs` does not configure a browser, so it runs under `wasm-pack test --node` (and
//!   is skipped by the browser run).
//!
//! The API never throws: every method returns text, so these tests read the returned text.
#![cfg(target_arch = "wasm32")]

use dp_lab::web_api::DpLab;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

fn state(api: &DpLab) -> serde_json::Value {
    let text = api.state();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("state() is not JSON ({e}): {text}"))
}

#[wasm_bindgen_test]
fn new_session_reports_every_state_field() {
    let api = DpLab::new();
    let s = state(&api);
    for field in [
        "t",
        "running",
        "error",
        "mode",
        "omega",
        "omega_hat",
        "w_tuned",
        "eta",
        "eta_star",
        "tau",
        "wave_thrust_amp",
        "speed",
        "scenario",
        "retunes",
        "tuning_error",
    ] {
        assert!(s.get(field).is_some(), "state() lacks `{field}`: {s}");
    }
    assert_eq!(s["t"].as_f64(), Some(0.0), "{s}");
    assert_eq!(s["scenario"], "paper1");
    assert!(s["error"].is_null(), "{s}");
    let mode = s["mode"].as_str().expect("mode is text");
    assert!(["astatic", "dynamical", "off", "fixed"].contains(&mode), "mode {mode}");
    for vec3 in ["eta", "eta_star", "tau"] {
        assert_eq!(s[vec3].as_array().map(Vec::len), Some(3), "{vec3}: {s}");
    }
    assert!(s["omega"].as_f64().is_some_and(|w| w > 0.0), "{s}");
}

#[wasm_bindgen_test]
fn set_then_get_returns_the_value() {
    let api = DpLab::new();
    assert_eq!(api.set("estimator.gain", "0.2"), "");
    assert_eq!(api.get("estimator.gain"), "0.2");
    assert_eq!(api.set("corrector.mode", "off"), "");
    assert_eq!(api.get("corrector.mode").trim_matches('"'), "off");
}

#[wasm_bindgen_test]
fn unknown_key_is_an_error_naming_the_key() {
    let api = DpLab::new();
    let err = api.set("estimator.no_such_key", "1");
    assert!(err.contains("estimator.no_such_key"), "set: {err}");
    let err = api.get("estimator.no_such_key");
    assert!(err.starts_with("error:") && err.contains("estimator.no_such_key"), "get: {err}");
    // The session is still usable.
    assert_eq!(api.step(1), 1);
    assert!(state(&api)["error"].is_null());
}

#[wasm_bindgen_test]
fn bad_value_is_refused_and_the_old_value_kept() {
    let api = DpLab::new();
    let before = api.get("estimator.h");
    assert!(!before.starts_with("error"), "{before}");
    // 4.01 s is not a multiple of dt = 0.05 s.
    let err = api.set("estimator.h", "4.01");
    assert!(err.contains("estimator.h"), "set: {err}");
    assert_eq!(api.get("estimator.h"), before);
    let err = api.set("estimator.gain", "not a number");
    assert!(err.contains("estimator.gain"), "set: {err}");
}

#[wasm_bindgen_test]
fn step_advances_time_by_n_dt() {
    let api = DpLab::new();
    assert_eq!(api.step(100), 100);
    let t = state(&api)["t"].as_f64().expect("t");
    assert!((t - 5.0).abs() < 1e-9, "t = {t} after 100 steps of 0.05 s");
    api.reset();
    assert_eq!(state(&api)["t"].as_f64(), Some(0.0));
}

#[wasm_bindgen_test]
fn speed_is_checked() {
    let api = DpLab::new();
    assert!(!api.speed(-1.0).is_empty(), "a negative speed must be refused");
    assert!(!api.speed(f64::NAN).is_empty(), "NaN must be refused");
    assert_eq!(api.speed(0.0), "");
    assert_eq!(state(&api)["running"], false);
    assert_eq!(api.speed(100.0), "");
    assert_eq!(state(&api)["speed"].as_f64(), Some(100.0));
}

#[wasm_bindgen_test]
fn presets_load_and_unknown_presets_are_refused() {
    let api = DpLab::new();
    assert_eq!(api.preset("paper2"), "");
    assert_eq!(state(&api)["scenario"], "paper2");
    let err = api.preset("paper3");
    assert!(err.contains("paper3"), "{err}");
    assert_eq!(state(&api)["scenario"], "paper2");
}
