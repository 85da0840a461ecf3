// The core's wasm32 test cases, included by `tests/wasm_browser.rs` (in Chromium) and
// `tests/wasm_node.rs` (in Node.js), so that both runtimes are held to the same checks.

use dp_lab::sim::corrector::transfer;
use dp_lab::sim::golden::{Checkpoints, GOLDEN_TIMES, checkpoints};
use dp_lab::sim::closed_loop::ClosedLoop;
use dp_lab::sim::tuning::tune_at;
use dp_lab::sim::{ConfigError, ScenarioConfig, SimError, Simulation};
use nalgebra::{Complex, Matrix3};
use wasm_bindgen_test::*;

const GOLDEN: &str = include_str!("../golden/paper1_checkpoints.json");
const GOLDEN_JONSWAP: &str = include_str!("../golden/jonswap_checkpoints.json");

fn rel(a: &Matrix3<Complex<f64>>, b: &Matrix3<Complex<f64>>) -> f64 {
    let n = |m: &Matrix3<Complex<f64>>| m.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    n(&(a - b)) / n(b)
}

#[wasm_bindgen_test]
fn tuning_identities_hold_in_wasm() {
    let m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
    let psi = 30f64.to_radians();
    let k_delta = m.k_delta(psi);
    let lp = m.wave_to_thrust(psi);
    for w in [0.2, 0.3, 0.455, 0.7] {
        let c = tune_at(&lp, &m.structure, &k_delta, w).expect("tuning");
        let f0 = transfer(&m.structure, &c, Complex::new(0.0, 0.0));
        let fw = transfer(&m.structure, &c, Complex::new(0.0, w));
        let e0 = rel(&f0, &k_delta.map(|x| Complex::new(x, 0.0)));
        let ew = rel(&fw, &lp.f_star_from_loop(w).expect("F*"));
        assert!(e0 < 1e-12 && ew < 1e-12, "ω0 = {w}: F(0) {e0:e}, F(jω0) {ew:e}");
    }
}

#[wasm_bindgen_test]
fn paper1_in_wasm_matches_the_native_golden_run() {
    let want: Checkpoints = serde_json::from_str(GOLDEN).expect("golden file");
    let got = checkpoints(ScenarioConfig::paper1(), &GOLDEN_TIMES).expect("paper1 runs in wasm");
    let diff = got.max_relative_difference(&want).expect("same checkpoint times");
    console_log!("paper1 wasm vs native: max relative difference {diff:e}");
    assert!(diff <= 1e-9, "wasm differs from native by {diff:e}");
}

#[wasm_bindgen_test]
fn the_irregular_sea_in_wasm_matches_the_native_run() {
    // The sea's frequencies and phases come from the seed through SplitMix64 and libm: the same
    // sea on every target.
    let want: Checkpoints = serde_json::from_str(GOLDEN_JONSWAP).expect("golden file");
    let got = checkpoints(ScenarioConfig::jonswap(), &GOLDEN_TIMES).expect("jonswap runs in wasm");
    let diff = got.max_relative_difference(&want).expect("same checkpoint times");
    console_log!("jonswap wasm vs native: max relative difference {diff:e}");
    assert!(diff <= 1e-9, "wasm differs from native by {diff:e}");
}

#[wasm_bindgen_test]
fn validation_errors_are_errors_in_wasm() {
    let err = ScenarioConfig::paper1().with_set("estimator.h", "4.01").expect_err("invalid");
    assert!(matches!(err, ConfigError::Invalid { ref field, .. } if field == "estimator.h"), "{err}");
    assert!(matches!(ScenarioConfig::paper1().with_set("no.such", "1"), Err(ConfigError::UnknownKey { .. })));
    assert!(ScenarioConfig::paper1().with_set("dt", "nan").is_err());
}

#[wasm_bindgen_test]
fn divergence_is_an_error_in_wasm() {
    let cfg = ScenarioConfig::paper1()
        .with_set("controller.kp", "[[2.13e11, 0, 0], [0, 9.9e10, 0], [0, 0, 4.49e13]]")
        .expect("valid gains");
    let mut sim = Simulation::with_history(cfg, 8).expect("sim");
    let err = loop {
        if let Err(e) = sim.step() {
            break e;
        }
        assert!(sim.time() < 1000.0, "must diverge");
    };
    assert!(matches!(err, SimError::OutOfBounds { .. }), "a blow-up, caught before it overflows: {err}");
    assert!(err.to_string().contains("diverged at t ="));
}
