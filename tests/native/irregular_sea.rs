//! The irregular JONSWAP sea: the preset runs in every corrector mode, the sea is a
//! function of its seed, the regular default is untouched, and the wave-band thrust agrees with
//! the amplitude fit where both apply.

use crate::common::run;
use dp_lab::sim::fit::FitWindow;
use dp_lab::sim::jonswap::UNIT_STD;
use dp_lab::sim::scenario::SeaSpectrum;
use dp_lab::sim::{Edit, ScenarioConfig, Simulation};

fn band_std(samples: &[dp_lab::sim::Sample], from: f64, to: f64) -> [f64; 3] {
    let mut w = FitWindow::new(from, to);
    samples.iter().for_each(|s| w.add(s));
    w.band().std().expect("window long enough").into()
}

#[test]
fn the_jonswap_preset_runs_in_every_corrector_mode_with_the_estimate_in_its_bounds() {
    for mode in ["switch", "astatic", "dynamical", "off", "fixed"] {
        let c = ScenarioConfig::jonswap().with_set("corrector.mode", mode).expect("valid");
        let (lo, hi) = (c.estimator.w_lo, c.estimator.w_hi);
        let samples = run(c);
        assert_eq!(samples.len(), 20_000, "{mode}: the whole 1000 s");
        for s in &samples {
            assert!(lo <= s.omega_hat && s.omega_hat <= hi, "{mode}: ω^ = {} at t = {}", s.omega_hat, s.t);
        }
        // It still holds position: the error after the set-point step stays metres, not tens.
        let last = samples.last().expect("samples");
        let err = (last.eta - last.eta_star).xy().norm();
        assert!(err < 5.0, "{mode}: position error {err} m at the end");
    }
}

#[test]
fn the_measured_wave_is_the_amplitude_times_a_unit_signal_of_std_one_half() {
    let c = ScenarioConfig::jonswap().with_set("corrector.mode", "astatic").expect("valid");
    let a = c.wave.amplitude;
    let samples = run(c);
    // The measured wave motion of 1000 s (≈ 70 peak periods) has std ≈ A/2 per axis (4σ = 2A).
    for (i, ai) in [a[0], a[1], a[2].to_radians()].into_iter().enumerate() {
        let v: Vec<f64> = samples.iter().map(|s| s.eta_w[i]).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let std = (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / v.len() as f64).sqrt();
        assert!((std / ai - UNIT_STD).abs() < 0.05, "axis {i}: std/A = {}", std / ai);
    }
    // The three axes move together: the same s(t).
    for s in samples.iter().step_by(97) {
        let (x, y) = (s.eta_w.x / a[0], s.eta_w.y / a[1]);
        assert!((x - y).abs() < 1e-12, "t = {}", s.t);
    }
}

#[test]
fn the_sea_is_a_function_of_the_seed() {
    let short = |seed: &str| {
        let c = ScenarioConfig::jonswap().with_set("t_end", "100").and_then(|c| c.with_set("seed", seed));
        run(c.expect("valid")).iter().map(|s| s.eta_w.x).collect::<Vec<f64>>()
    };
    assert_eq!(short("5"), short("5"));
    assert_ne!(short("5"), short("6"));
}

#[test]
fn the_regular_default_is_the_papers_sinusoid() {
    let c = ScenarioConfig::paper1();
    assert_eq!(c.wave.spectrum, SeaSpectrum::Regular);
    // A configuration that spells the JONSWAP parameters out but keeps `regular` runs the same sea.
    let tuned = c.clone().with_set("wave.gamma", "7").and_then(|c| c.with_set("wave.components", "13"));
    let (a, b) = (
        run(c.with_set("t_end", "50").expect("valid")),
        run(tuned.and_then(|c| c.with_set("t_end", "50")).expect("valid")),
    );
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.eta_w, y.eta_w);
        assert_eq!(x.tau, y.tau);
    }
}

#[test]
fn in_a_regular_sea_the_band_std_is_the_amplitude_over_root_two() {
    // Astatic: the wave passes to the thrust, so the thrust is a clean sinusoid at ω after the
    // transient; a window of exactly 20 periods of 0.455 rad/s.
    // One set-point, and a window late enough for the slow observer/astatic transient (τ ≈ 100 s)
    // to have died out: what is left is the wave.
    let c = ScenarioConfig::paper1()
        .with_set("corrector.mode", "astatic")
        .and_then(|c| c.with_set("setpoint", "10,20,30"))
        // Without the heading wave the loop is linear around the set-point: τ has no harmonics.
        .and_then(|c| c.with_set("wave.amplitude", "2.729,1.75,0"))
        .and_then(|c| c.with_set("t_end", "2000"))
        .expect("valid");
    let samples = run(c);
    let period = std::f64::consts::TAU / 0.455;
    let (from, to) = (1500.0, 1500.0 + 20.0 * period);
    let mut w = FitWindow::new(from, to);
    samples.iter().for_each(|s| w.add(s));
    let amp = w.fit().amplitude().expect("fit");
    let std = w.band().std().expect("std");
    for j in 0..3 {
        let ratio = std[j] * std::f64::consts::SQRT_2 / amp[j];
        assert!((ratio - 1.0).abs() < 0.01, "channel {j}: std·√2/amplitude = {ratio}");
    }
}

#[test]
fn the_dynamical_corrector_cuts_the_wave_band_thrust_of_an_irregular_sea_less_than_of_a_regular_one() {
    // A notch removes one frequency, not a band: in JONSWAP the reduction astatic → dynamical is
    // real but far from the regular sea's ×10⁴.
    let ratio = |c: ScenarioConfig| {
        let s = run(c);
        let (a, d) = (band_std(&s, 100.0, 200.0), band_std(&s, 400.0, 500.0));
        [a[0] / d[0], a[1] / d[1], a[2] / d[2]]
    };
    let irregular = ratio(ScenarioConfig::jonswap());
    // In the regular sea the wave-frequency amplitude is the measure (×440 … ×69 000).
    let s = run(ScenarioConfig::paper1());
    let (a, d) = (crate::common::wave_thrust(&s, 100.0, 200.0), crate::common::wave_thrust(&s, 400.0, 500.0));
    for j in 0..3 {
        let regular = a[j] / d[j];
        assert!(irregular[j] > 2.0, "channel {j}: the notch still helps ({})", irregular[j]);
        assert!(
            regular > 10.0 * irregular[j],
            "channel {j}: regular {regular} vs irregular {}",
            irregular[j]
        );
    }
}

#[test]
fn the_sea_switches_live_between_regular_and_jonswap() {
    let mut sim = Simulation::new(ScenarioConfig::paper1()).expect("valid");
    for _ in 0..400 {
        sim.step().expect("step");
    }
    sim.edit(Edit::WaveSpectrum(SeaSpectrum::Jonswap)).expect("switch to jonswap");
    let a = sim.config().wave.amplitude[0];
    let mut seen = Vec::new();
    for _ in 0..400 {
        seen.push(sim.step().expect("step").eta_w.x / a);
    }
    // No longer A sin(ωt): the unit signal exceeds 1 somewhere or differs from the sinusoid.
    let t0 = 400.0 * 0.05;
    let sinus = |k: usize| libm::sin(0.455 * (t0 + k as f64 * 0.05));
    assert!(seen.iter().enumerate().any(|(k, v)| (v - sinus(k)).abs() > 0.1));
    sim.edit(Edit::WaveSpectrum(SeaSpectrum::Regular)).expect("back to regular");
    let s = sim.step().expect("step");
    assert!((s.eta_w.x / a - libm::sin(0.455 * s.t)).abs() < 1e-12);
    // A new peak rebuilds the sea around it.
    sim.edit(Edit::WaveSpectrum(SeaSpectrum::Jonswap)).expect("jonswap");
    sim.edit(Edit::WaveOmega(0.3)).expect("ω_p = 0.3");
    let s = sim.step().expect("step");
    assert_eq!(s.w_true, 0.3);
}

#[test]
fn bad_sea_parameters_are_refused_with_their_key() {
    let c = ScenarioConfig::jonswap();
    for (key, value, needle) in [
        ("wave.gamma", "0.5", "wave.gamma"),
        ("wave.gamma", "11", "wave.gamma"),
        ("wave.components", "0", "wave.components"),
        ("wave.components", "1001", "wave.components"),
        ("wave.components", "2.5", "wave.components"),
        ("wave.band", "[1.2, 3]", "wave.band"),
        ("wave.band", "[0.3, 0.9]", "wave.band"),
        ("wave.band", "[3, 0.3]", "wave.band"),
        ("wave.band", "[0.3, 1e9]", "wave.band"),
        ("wave.spectrum", "choppy", "wave.spectrum"),
    ] {
        let e = c.clone().with_set(key, value).expect_err(value).to_string();
        assert!(e.contains(needle), "{key}={value}: {e}");
    }
    // The Nyquist rule: components above π/dt would alias.
    let e = c
        .with_set("wave.band", "[0.3, 10]")
        .and_then(|c| c.with_set("wave.omega", "8"))
        .expect_err("aliasing");
    assert!(e.to_string().contains("Nyquist"), "{e}");
}
