//! The wave-filtering observer with PID (Fossen & Strand 1999, corrector mode `wave_filter`):
//! its frequency response against an independently computed reference table (linearised at
//! ψ* = 30°, η_w → τ), the static offset a leaky bias leaves without integral action, the new keys'
//! rules, a live switch (τ's low-frequency part kept, no cold start), and nonlinear runs against the
//! linear JONSWAP figures.

use dp_lab::sim::closed_loop::ClosedLoop;
use dp_lab::sim::frequency_response::{WaveToThrustResponse, magnitude};
use dp_lab::sim::jonswap::IrregularSea;
use dp_lab::sim::scenario::ModeSetting;
use dp_lab::sim::wave_filter::WaveFilter;
use dp_lab::sim::{CorrectorMode, Edit, ScenarioConfig, Simulation};
use nalgebra::{Complex, SMatrix, SVector, Vector3};

use crate::common::run;

fn model() -> ClosedLoop {
    ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model")
}

fn diagonal(mode: CorrectorMode, tuned: f64, omega: f64) -> [f64; 3] {
    let r = WaveToThrustResponse::for_mode(&model(), mode, tuned, 30f64.to_radians()).expect("response");
    let g = r.at(omega).expect("G");
    [0, 1, 2].map(|i| magnitude(g[(i, i)]))
}

/// `got` agrees with a reference printed to three digits: within half a unit of its last digit,
/// and 1e-3 relative beyond that.
fn agrees(got: f64, reference: f64) -> bool {
    let half_unit = 0.5 * 10f64.powf(reference.abs().log10().floor() - 2.0);
    (got - reference).abs() <= half_unit + 1e-3 * reference.abs()
}

fn check(what: &str, got: [f64; 3], reference: [f64; 3]) {
    for i in 0..3 {
        assert!(
            agrees(got[i], reference[i]),
            "{what}, |G{i}{i}|: {:.5e} vs the reference {:.3e}",
            got[i],
            reference[i]
        );
    }
}

#[test]
fn the_frequency_response_reproduces_the_reference_table() {
    use CorrectorMode::{Astatic, Dynamical, WaveFilter};
    check("astatic at 0.455", diagonal(Astatic, 0.455, 0.455), [7.20e5, 6.62e5, 3.56e8]);
    check("astatic at 0.3", diagonal(Astatic, 0.455, 0.3), [4.24e5, 4.34e5, 2.39e8]);
    check("astatic at 1.0", diagonal(Astatic, 0.455, 1.0), [1.43e6, 1.21e6, 6.37e8]);
    check("dynamical at 0.3", diagonal(Dynamical, 0.455, 0.3), [1.03e5, 6.53e4, 5.55e7]);
    check("dynamical at 1.0", diagonal(Dynamical, 0.455, 1.0), [2.70e5, 1.29e5, 1.20e8]);
    check("wave filter at 0.455", diagonal(WaveFilter, 0.455, 0.455), [2.33e4, 9.45e3, 5.22e6]);
    check("wave filter at 0.3", diagonal(WaveFilter, 0.455, 0.3), [6.89e4, 3.49e4, 1.95e7]);
    check("wave filter at 1.0", diagonal(WaveFilter, 0.455, 1.0), [8.70e4, 4.14e4, 2.19e7]);
    // The notch: zero to rounding.
    let (a, d) = (diagonal(Astatic, 0.455, 0.455), diagonal(Dynamical, 0.455, 0.455));
    assert!((0..3).all(|i| d[i] < 1e-6 * a[i]), "dynamical at its notch: {d:?}");
    // Mistuned at ω_o = 0.3 in a 0.455 sea the filter still passes 14 times less than astatic.
    let mistuned = diagonal(WaveFilter, 0.3, 0.455);
    assert!(agrees(mistuned[0], 5.26e4) && (5.25e4..5.35e4).contains(&mistuned[0]), "{mistuned:?}");
    assert!(a[0] / mistuned[0] > 13.5, "×{} below astatic", a[0] / mistuned[0]);
}

/// The linear τ std in paper1's sea amplitudes over the realised JONSWAP sea of the `jonswap`
/// preset (100 components; the sum of a_k²/2 |G(jω_k) A|²), at ψ* = 30°, tuned at ω_p.
fn linear_jonswap_std(mode: CorrectorMode) -> [f64; 3] {
    let c = ScenarioConfig::preset("jonswap").expect("preset");
    let sea = IrregularSea::new(0.455, &c.irregular_sea().expect("irregular"));
    let a = c.wave.amplitude;
    let amp = Vector3::new(a[0], a[1], a[2].to_radians()).map(|v| Complex::new(v, 0.0));
    let r = WaveToThrustResponse::for_mode(&model(), mode, 0.455, 30f64.to_radians()).expect("response");
    let mut var = Vector3::zeros();
    for k in sea.components() {
        let tau = r.at(k.omega_rad_s).expect("G") * amp;
        var += tau.map(|z| z.norm_sqr()) * (0.5 * k.amplitude * k.amplitude);
    }
    var.map(f64::sqrt).into()
}

#[test]
fn the_linear_jonswap_thrust_is_the_reference_within_two_percent() {
    // The reference table (1.57e6 …) was computed on the continuous spectrum; the realised sea's
    // 100 components and the continuous integral (a converged grid) agree with each other to 0.3 %,
    // the astatic column with the reference to 0.2 %, the notch modes 0.7 … 1.2 % above it.
    for (mode, reference) in [
        (CorrectorMode::Astatic, [1.57e6, 4.64e4, 5.23e6]),
        (CorrectorMode::Dynamical, [1.58e5, 1.83e4, 5.40e5]),
        (CorrectorMode::WaveFilter, [6.40e4, 1.64e4, 1.35e5]),
    ] {
        let got = linear_jonswap_std(mode);
        for i in 0..3 {
            let e = got[i] / reference[i] - 1.0;
            assert!(e.abs() < 0.02, "{mode:?} τ{i} std: {:.4e} vs {:.3e} ({e:+.4})", got[i], reference[i]);
        }
    }
}

/// The steady η − η* per unit load in body surge (column 0) and sway (column 1), from the
/// filter's linearisation with the integrator left out when Ki = 0 (then z, which no longer reaches
/// τ, is a free integrator of the error).
fn static_offset(ki: Vector3<f64>) -> [Vector3<f64>; 2] {
    let m = model();
    let filter = WaveFilter { ki, ..m.wave_filter };
    let (a, _) = filter.linearise(&m.vessel, &m.observer, &m.pd, 0.455, 30f64.to_radians());
    let n = if ki == Vector3::zeros() { 21 } else { 24 };
    let a =
        SMatrix::<f64, 24, 24>::from_fn(|i, j| if i < n && j < n { a[(i, j)] } else { f64::from(i == j) });
    let inv = a.try_inverse().expect("the loop without its free integrator is invertible");
    [0, 1].map(|j| {
        let mut b = SVector::<f64, 24>::zeros();
        b.fixed_rows_mut::<3>(0).copy_from(&m.vessel.m_inv.column(j));
        (-inv * b).fixed_rows::<3>(3).into_owned()
    })
}

#[test]
fn integral_action_removes_the_offset_the_leaky_bias_leaves() {
    let with = static_offset(model().wave_filter.ki);
    assert!(with.iter().all(|e| e.norm() < 1e-12), "with Ki: {with:?}");
    let without = static_offset(Vector3::zeros());
    let (surge, sway) = (without[0].x, without[1].y);
    assert!(agrees(surge, 2.56e-4), "surge offset {surge:e} m/N");
    assert!(agrees(sway, 8.9e-5) || (sway / 8.9e-5 - 1.0).abs() < 5e-3, "sway offset {sway:e} m/N");
}

#[test]
fn the_new_keys_are_validated_naming_the_key_and_the_rule() {
    let c = ScenarioConfig::paper1();
    for (key, value, needle) in [
        ("observer.lambda", "0", "must be in [0.01, 0.99]"),
        ("observer.lambda", "nan", "finite"),
        ("observer.bias_time_s", "0.5", "must be in [1, 1e7] s"),
        ("observer.k3", "-1,0,0", "must be in [0, 1e12]"),
        ("controller.ki", "1,2,-3", "must be in [0, 1e14]"),
        ("corrector.wave_filter_omega_rad_s", "0.001", "must be in [0.01, 10] rad/s"),
        ("corrector.mode", "wave", "wave_filter"),
    ] {
        let e = c.with_set(key, value).expect_err(key).to_string();
        assert!(e.starts_with(key) && e.contains(needle), "{key}={value}: {e}");
    }
    for (key, value) in [
        ("controller.ki", "0,0,0"),
        ("corrector.mode", "wave_filter"),
        ("corrector.wave_filter_omega_rad_s", "0"),
        ("corrector.wave_filter_omega_rad_s", "0.3"),
        ("observer.k3", "0,0,0"),
    ] {
        c.with_set(key, value).unwrap_or_else(|e| panic!("{key}={value}: {e}"));
    }
    assert_eq!(CorrectorMode::WaveFilter.code(), 4);
    assert_eq!(
        Edit::parse("corrector.mode", "wave_filter").ok(),
        Some(Edit::CorrectorMode(ModeSetting::WaveFilter))
    );
}

fn max_abs(
    s: &[dp_lab::sim::Sample],
    from: f64,
    to: f64,
    f: impl Fn(&dp_lab::sim::Sample) -> Vector3<f64>,
) -> Vector3<f64> {
    s.iter()
        .filter(|s| s.t >= from && s.t < to)
        .fold(Vector3::zeros(), |m, s| m.zip_map(&f(s), |a, b| a.max(b.abs())))
}

/// paper1 to 450 s under the constant load `d0`, in the mode `from` until 300 s, then switched to
/// `wave_filter` by an edit (as the GUI does).
fn switched_at_300(from: ModeSetting, d0: [f64; 3]) -> Vec<dp_lab::sim::Sample> {
    let mut c = ScenarioConfig::paper1();
    c.t_end = 450.0;
    c.corrector.mode = from;
    c.load.d0 = d0;
    let mut sim = Simulation::with_history(c, 1).expect("sim");
    let mut samples = Vec::new();
    while sim.time() < 450.0 - 1e-9 {
        if (sim.time() - 300.0).abs() < 1e-9 {
            sim.edit(Edit::CorrectorMode(ModeSetting::WaveFilter)).expect("switch");
        }
        samples.push(sim.step().expect("step"));
    }
    assert_eq!(samples.last().map(|s| s.mode), Some(CorrectorMode::WaveFilter));
    samples
}

/// τ's low-frequency part over `[from, to)`: the mean m of a least-squares fit
/// `τ ≈ m + c cos θ + s sin θ` at the wave's phase θ.
fn low_frequency_tau(s: &[dp_lab::sim::Sample], from: f64, to: f64) -> Vector3<f64> {
    let (mut gram, mut rhs) = (nalgebra::Matrix3::<f64>::zeros(), [Vector3::<f64>::zeros(); 3]);
    for s in s.iter().filter(|s| s.t >= from && s.t < to) {
        let r = Vector3::new(1.0, s.wave_phase.cos(), s.wave_phase.sin());
        gram += r * r.transpose();
        for (j, rhs) in rhs.iter_mut().enumerate() {
            *rhs += r * s.tau[j];
        }
    }
    let inv = gram.try_inverse().expect("a window of whole wave periods");
    Vector3::from_fn(|j, _| (inv * rhs[j])[0])
}

#[test]
fn a_live_switch_keeps_the_low_frequency_thrust() {
    // Under a constant load the old law's low-frequency τ holds it (τ̄ = −d0). The filter starts
    // from the running observer with its bias and integral set from τ̄, so over the four wave
    // periods after the switch τ̄ stays near it; a filter started from rest (b̂ = 0, z = 0) would
    // drop the whole load. Measured from dynamical: τ̄ −2.00e5 → −2.42e5 N, 1.50e5 → 1.56e5 N,
    // −7.99e6 → −8.17e6 N·m (the old law eased out over the first periods, and ξ starting at
    // zero, leak into this fit). From astatic, whose 2.8 MN wave thrust fades over those periods,
    // this fit sees −2.00e5 → −2.88e5 N in surge: only the return to the load is held here, the
    // fit that allows for the fading is the next test's. Both are back on the load over [400, 450).
    let d0 = [2e5, -1.5e5, 8e6];
    let load = Vector3::from(d0);
    for from in [ModeSetting::Dynamical, ModeSetting::Astatic] {
        let s = switched_at_300(from, d0);
        let before = low_frequency_tau(&s, 300.0 - 55.25, 300.0);
        let after = low_frequency_tau(&s, 300.0, 300.0 + 55.25);
        let late = low_frequency_tau(&s, 400.0, 450.0);
        for i in 0..3 {
            let tol = 0.05 * load[i].abs();
            assert!((before[i] + load[i]).abs() < tol, "{from:?}: τ̄{i} {:.4e} must hold the load", before[i]);
            assert!(
                from == ModeSetting::Astatic || (after[i] - before[i]).abs() < 0.35 * load[i].abs(),
                "{from:?}: τ̄{i} {:.4e} → {:.4e}",
                before[i],
                after[i]
            );
            assert!((late[i] + load[i]).abs() < tol, "{from:?}: τ̄{i} {:.4e} over [400, 450)", late[i]);
        }
    }
}

/// τ's low-frequency part over `[from, to)` while the wave thrust's amplitude may change (a
/// switch eases one law's out): the mean m of a fit `τ ≈ m + (c + c' u) cos θ + (s + s' u) sin θ`,
/// u the time from the window's middle in windows. Without the amplitude's terms a wave thrust
/// that fades within the window leaks into m (a fading 2.8 MN would seem a shift of 0.5 MN).
fn low_frequency_tau_fading(s: &[dp_lab::sim::Sample], from: f64, to: f64) -> Vector3<f64> {
    let (mut gram, mut rhs) = (SMatrix::<f64, 5, 5>::zeros(), [SVector::<f64, 5>::zeros(); 3]);
    let mid = 0.5 * (from + to);
    for s in s.iter().filter(|s| s.t >= from && s.t < to) {
        let u = (s.t - mid) / (to - from);
        let (c, si) = (s.wave_phase.cos(), s.wave_phase.sin());
        let r = SVector::<f64, 5>::from_column_slice(&[1.0, c, si, u * c, u * si]);
        gram += r * r.transpose();
        for (j, rhs) in rhs.iter_mut().enumerate() {
            *rhs += r * s.tau[j];
        }
    }
    let inv = gram.try_inverse().expect("a window of a whole wave period");
    Vector3::from_fn(|j, _| (inv * rhs[j])[0])
}

#[test]
fn a_live_switch_from_astatic_eases_the_old_law_out_without_a_low_frequency_jump() {
    // The astatic law sends the wave to the thrusters (2.8 MN in surge): cut within one step, it
    // leaves the vessel with the 1.1 m/s it gave it, and the filter's PID pulls the drift back
    // with 3.5 times the load in the first wave period (measured). Eased out over
    // `BLEND_PERIODS` of the filter's ω_o, the low-frequency τ of every wave period after the
    // switch stays within a fifth of the load (measured: 0.16 in surge, the worst).
    let d0 = [2e5, -1.5e5, 8e6];
    let load = Vector3::from(d0);
    let s = switched_at_300(ModeSetting::Astatic, d0);
    let period = std::f64::consts::TAU / 0.455;
    let before = low_frequency_tau(&s, 300.0 - 4.0 * period, 300.0);
    for k in 0..8 {
        let from = 300.0 + k as f64 * period;
        let after = low_frequency_tau_fading(&s, from, from + period);
        for i in 0..3 {
            assert!(
                (before[i] + load[i]).abs() < 0.05 * load[i].abs(),
                "τ̄{i} {:.4e} holds the load",
                before[i]
            );
            assert!(
                (after[i] + load[i]).abs() < 0.2 * load[i].abs(),
                "wave period {k} after the switch: τ̄{i} {:.4e} against the load {:.4e}",
                after[i],
                -load[i]
            );
        }
    }
}

#[test]
fn a_live_switch_changes_the_wave_thrust_without_a_cold_start() {
    // Dynamical until 300 s, then wave_filter, against wave_filter from t = 0 (the same sea).
    let switched = switched_at_300(ModeSetting::Dynamical, [0.0; 3]);
    let mut c = ScenarioConfig::paper1();
    c.t_end = 450.0;
    c.corrector.mode = ModeSetting::WaveFilter;
    let steady = run(c);
    // At the switch the filter starts from the running observer with no wave state: a transient
    // of the new loop while ξ learns the wave (measured: peaks of 4.7e5 N, 1.1e5 N, 1.0e6 N·m over
    // [300, 450) against the steady run's 8.1e4, 1.6e4, 1.5e5). The bound: below three tenths of
    // the astatic law's wave thrust |G_ii(ω)| A_i (the reference table: 1.96e6 N, 1.16e6 N,
    // 9.2e6 N·m), where a start from rest gives 2.1e6 N, 2.0e6 N, 2.4e7 N·m (the steady run's
    // first step); and gone within 100 s: over [400, 450) the two runs' τ differ by less than a
    // fifth of the steady peak (measured: 8.3e2 N, 1.0e3 N, 7.7e3 N·m).
    let a = ScenarioConfig::paper1().wave.amplitude;
    let astatic = diagonal(CorrectorMode::Astatic, 0.455, 0.455);
    let wave_thrust = [astatic[0] * a[0], astatic[1] * a[1], astatic[2] * a[2].to_radians()];
    let tau = |s: &dp_lab::sim::Sample| s.tau;
    let (after, own) = (max_abs(&switched, 300.0, 450.0, tau), max_abs(&steady, 300.0, 450.0, tau));
    let cold = steady[0].tau;
    let late = switched
        .iter()
        .zip(&steady)
        .filter(|(s, _)| s.t >= 400.0)
        .fold(Vector3::<f64>::zeros(), |m, (s, q)| m.zip_map(&(s.tau - q.tau), |a, b| a.max(b.abs())));
    for i in 0..3 {
        assert!(after[i] <= 0.3 * wave_thrust[i], "τ{i}: {:.3e} after the switch", after[i]);
        assert!(cold[i].abs() > 0.3 * wave_thrust[i], "the bound must tell a cold start: {cold}");
        assert!(late[i] <= 0.2 * own[i], "τ{i} over [400, 450): {:.3e} from the steady run's", late[i]);
    }
}

#[test]
fn nonlinear_runs_are_close_to_the_linear_jonswap_figures() {
    // The jonswap preset holding ψ* = 30° (its set-point step at 500 s would change the loop),
    // measured over [300, 1000) s against the linearisation over the same realised sea.
    for mode in [ModeSetting::Dynamical, ModeSetting::WaveFilter] {
        let mut c = ScenarioConfig::preset("jonswap").expect("preset");
        c.setpoints = dp_lab::sim::Schedule::constant([10.0, 20.0, 30.0]);
        c.corrector.mode = mode;
        c.corrector.retune = dp_lab::sim::scenario::RetunePolicy::Fixed;
        let samples = run(c);
        let mut w = dp_lab::sim::fit::FitWindow::new(300.0, 1000.0);
        samples.iter().for_each(|s| w.add(s));
        let got = w.band().std().expect("std");
        let cm =
            if mode == ModeSetting::Dynamical { CorrectorMode::Dynamical } else { CorrectorMode::WaveFilter };
        let lin = linear_jonswap_std(cm);
        eprintln!("{mode:?}: nonlinear {got:?} vs linear {lin:?}");
        for i in 0..3 {
            let e = got[i] / lin[i] - 1.0;
            assert!(
                e.abs() < 0.15,
                "{mode:?} τ{i}: nonlinear {:.3e} vs linear {:.3e} ({e:+.3})",
                got[i],
                lin[i]
            );
        }
    }
}
