//! The tuning identities of spec §5–§7: K_Δ (14), F(0) = K_Δ and F(jω0) = F*(ω0) (24), (16),
//! F* = −P2⁻¹P1 (23) against its closed form, and the zero wave-thrust condition P1 + P2F = 0 (22).

use dp_lab::sim::closed_loop::ClosedLoop;
use dp_lab::sim::corrector::transfer;
use dp_lab::sim::scenario::ScenarioConfig;
use dp_lab::sim::tuning::{WaveToThrust, f_star_closed_form, tune, tune_at};
use dp_lab::sim::{CorrectorMode, TuningError};
use nalgebra::{Complex, Matrix3};

const OMEGAS: [f64; 4] = [0.2, 0.3, 0.455, 0.7];

fn model() -> ClosedLoop {
    ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("paper model")
}

fn rel_err(a: &Matrix3<Complex<f64>>, b: &Matrix3<Complex<f64>>) -> f64 {
    let diff: f64 = (a - b).iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let scale: f64 = b.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    diff / scale
}

fn norm(a: &Matrix3<Complex<f64>>) -> f64 {
    a.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

fn complex(m: &Matrix3<f64>) -> Matrix3<Complex<f64>> {
    m.map(|x| Complex::new(x, 0.0))
}

#[test]
fn astatic_gain_at_30_degrees_is_the_spec_matrix_eq_14() {
    let k = model().k_delta(30f64.to_radians());
    let expected = Matrix3::new(-2.204e6, -1.216e6, 0.0, 1.109e6, -1.821e6, 0.0, 0.0, 0.0, -9.513e8);
    for i in 0..3 {
        for j in 0..3 {
            let (got, want) = (k[(i, j)], expected[(i, j)]);
            // The spec prints four significant digits.
            assert!(
                (got - want).abs() <= 5e-4 * want.abs().max(1.0),
                "K_Δ[{i},{j}] = {got:e}, spec {want:e}"
            );
        }
    }
}

#[test]
fn tuned_corrector_meets_both_conditions_to_machine_precision_eq_16_24() {
    let m = model();
    for psi_deg in [30.0, 15.0] {
        let psi = f64::to_radians(psi_deg);
        let k_delta = m.k_delta(psi);
        let lp = m.wave_to_thrust(psi);
        for w in OMEGAS {
            let coeffs = tune_at(&lp, &m.structure, &k_delta, w).expect("tuning");
            let f0 = transfer(&m.structure, &coeffs, Complex::new(0.0, 0.0));
            let fw = transfer(&m.structure, &coeffs, Complex::new(0.0, w));
            let f_star = lp.f_star_from_loop(w).expect("F*");
            let e0 = rel_err(&f0, &complex(&k_delta));
            let ew = rel_err(&fw, &f_star);
            assert!(e0 < 1e-12, "F(0) vs K_Δ at ω0 = {w}, ψ = {psi_deg}°: {e0:e}");
            assert!(ew < 1e-12, "F(jω0) vs F* at ω0 = {w}, ψ = {psi_deg}°: {ew:e}");
        }
    }
}

#[test]
fn f_star_from_the_loop_equals_the_closed_form_of_spec_6() {
    let m = model();
    let psi = 30f64.to_radians();
    let lp = m.wave_to_thrust(psi);
    for w in OMEGAS {
        let from_loop = lp.f_star_from_loop(w).expect("F*");
        let closed = f_star_closed_form(&m.vessel, &m.observer, &m.pd, psi, w).expect("closed form");
        let e = rel_err(&from_loop, &closed);
        assert!(e < 1e-12, "ω = {w}: {e:e}");
        // What the corrector is tuned with (the closed form, precomputed per heading).
        for psi_deg in [-170.0, 0.0, 15.0, 30.0, 90.0] {
            let lp = m.wave_to_thrust(f64::to_radians(psi_deg));
            let tuned_with = lp.f_star(w).expect("F*");
            let e = rel_err(&lp.f_star_from_loop(w).expect("F*"), &tuned_with);
            assert!(e < 1e-12, "ω = {w}, ψ = {psi_deg}°: {e:e}");
        }
    }
}

#[test]
fn tuned_corrector_zeroes_the_wave_to_thrust_path_eq_22() {
    let m = model();
    let psi = 30f64.to_radians();
    let lp = m.wave_to_thrust(psi);
    let k_delta = m.k_delta(psi);
    for w in OMEGAS {
        let (p1, p2) = lp.p(w).expect("P");
        let coeffs = tune_at(&lp, &m.structure, &k_delta, w).expect("tuning");
        let f = transfer(&m.structure, &coeffs, Complex::new(0.0, w));
        let residual = p1 + p2 * f;
        let e = norm(&residual) / norm(&p1);
        assert!(e < 1e-12, "|P1 + P2 F(jω0)| / |P1| at ω0 = {w}: {e:e}");
        // Off the notch the thrust path is open again: the condition is specific to ω0.
        let f_off = transfer(&m.structure, &coeffs, Complex::new(0.0, 2.0 * w));
        let (q1, q2) = lp.p(2.0 * w).expect("P");
        assert!(norm(&(q1 + q2 * f_off)) / norm(&q1) > 1e-3);
    }
}

#[test]
fn loop_matrix_a_has_the_spec_eigenvalues_at_30_and_15_degrees() {
    let m = model();
    let cases: [(f64, [f64; 5]); 2] = [
        // Real parts listed in spec §4 (−0.1332 ± 0.0791j counted once).
        (30.0, [-0.2821, -0.1332, -0.1197, -0.1000, -0.0708]),
        (15.0, [-0.2459, -0.1451, -0.1197, -0.1000, -0.0832]),
    ];
    for (psi_deg, expected) in cases {
        let lp = WaveToThrust::new(&m.vessel, &m.observer, &m.pd, f64::to_radians(psi_deg));
        let eig = lp.a.complex_eigenvalues();
        for want in expected {
            assert!(eig.iter().any(|z| (z.re - want).abs() < 6e-5), "ψ = {psi_deg}°: {want} not in {eig:?}");
        }
        assert!(eig.iter().all(|z| z.re < 0.0));
    }
}

#[test]
fn bad_frequencies_and_singular_systems_are_errors_not_nan() {
    let m = model();
    let psi = 30f64.to_radians();
    let lp = m.wave_to_thrust(psi);
    let k = m.k_delta(psi);
    for w in [0.0, -0.3, f64::NAN, f64::INFINITY] {
        assert!(matches!(tune_at(&lp, &m.structure, &k, w), Err(TuningError::BadFrequency(_))), "ω = {w}");
    }
    // An unobservable (α_i, γ_i) makes N_i singular: γ_i = 0.
    let mut structure = m.structure;
    structure.gamma_i[1] = nalgebra::RowVector2::zeros();
    let f_star = lp.f_star(0.455).expect("F*");
    match tune(&structure, &k, &f_star, 0.455) {
        Err(TuningError::SingularN { channel, .. }) => assert_eq!(channel, 2),
        other => panic!("expected a singular N in channel 2, got {other:?}"),
    }
    // A non-finite F* (P2 singular upstream) must not produce NaN coefficients either.
    let nan = Matrix3::from_element(Complex::new(f64::NAN, 0.0));
    assert!(matches!(tune(&m.structure, &k, &nan, 0.455), Err(TuningError::NonFinite { .. })));
}

#[test]
fn a_failed_retune_keeps_the_last_good_tuning_and_is_reported() {
    let mut sim = dp_lab::sim::Simulation::new(ScenarioConfig::paper1()).expect("sim");
    sim.set_mode(CorrectorMode::Dynamical).expect("mode");
    for _ in 0..10 {
        sim.step().expect("step");
    }
    let good = *sim.coeffs();
    // Far above the corrector poles N_i becomes ill-conditioned (cond ∝ ω): 1e13 rad/s exceeds the
    // 1e12 limit. Validation keeps such a notch out of a configuration, so ask for it directly.
    let err = sim.retune_now(1e13).expect_err("cannot tune there");
    assert!(matches!(err, TuningError::SingularN { .. }));
    assert_eq!(*sim.coeffs(), good, "the last good tuning is kept");
    assert_eq!(sim.stats().tuning_failures, 1);
    assert!(matches!(sim.stats().last_tuning_error, Some(TuningError::SingularN { .. })));
    assert!(sim.events().any(|e| e.kind == dp_lab::sim::events::EventKind::TuningFailed), "and marked");
    assert!(sim.set("corrector.fixed_omega", "1e13").is_err(), "validation refuses the absurd notch");
    for _ in 0..10 {
        let s = sim.step().expect("the run goes on");
        assert!(s.tau.iter().all(|x| x.is_finite()));
    }
    sim.set("corrector.fixed_omega", "0.455").expect("valid");
    sim.set_mode(CorrectorMode::Fixed).expect("mode");
    sim.step().expect("step");
    assert_eq!(sim.coeffs().omega_rad_s, 0.455);
    assert!(sim.stats().last_tuning_error.is_none());
}
