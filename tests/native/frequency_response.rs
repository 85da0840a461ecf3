//! G(jω) of `sim::frequency_response` against the nonlinear closed loop in the time domain: a small
//! sinusoidal wave in one DOF, integrated with the simulation's own RK4 of `ClosedLoop::rhs` from
//! the set-point, and the complex amplitude of each τ_i fitted after the transient (spec §8).

use dp_lab::sim::CorrectorMode;
use dp_lab::sim::closed_loop::{ClosedLoop, Held, State, rk4_step};
use dp_lab::sim::frequency_response::{WaveToThrustResponse, magnitude};
use dp_lab::sim::scenario::ScenarioConfig;
use dp_lab::sim::tuning::tune_at;
use dp_lab::sim::waves::WaveSegment;
use nalgebra::{Complex, Matrix4, Vector3, Vector4};

const DT: f64 = 0.05;

/// τ_i(t) ≈ m + b t + c cos ωt + s sin ωt over the samples; for `η_w = ε sin ωt` the complex gain
/// is `(s + j c)/ε` (`ε|G| sin(ωt + ∠G)`).
fn complex_amplitude(samples: &[(f64, Vector3<f64>)], omega: f64, eps: f64) -> [Complex<f64>; 3] {
    let t0 = samples[0].0;
    let mut gram = Matrix4::zeros();
    let mut rhs = [Vector4::zeros(); 3];
    for (t, tau) in samples {
        let r = Vector4::new(1.0, t - t0, (omega * t).cos(), (omega * t).sin());
        gram += r * r.transpose();
        for i in 0..3 {
            rhs[i] += r * tau[i];
        }
    }
    let chol = gram.cholesky().expect("well-posed fit");
    [0, 1, 2].map(|i| {
        let x = chol.solve(&rhs[i]);
        Complex::new(x[3], x[2]) / eps
    })
}

#[test]
fn g_matches_the_time_domain_response_of_the_nonlinear_loop() {
    let config = ScenarioConfig::paper1();
    let base = ClosedLoop::from_config(&config).expect("model");
    let eta_star = Vector3::new(10.0, 20.0, 30f64.to_radians());
    let k_delta = base.k_delta(eta_star.z);
    let tuned = 0.455;
    let coeffs = tune_at(&base.wave_to_thrust(eta_star.z), &base.structure, &k_delta, tuned).expect("tune");
    // Small enough that the R(y₃) products are negligible, large enough to stay above rounding.
    let eps = [1e-3, 1e-3, 1e-5];
    let mut worst: f64 = 0.0;
    for mode in [CorrectorMode::Astatic, CorrectorMode::Dynamical, CorrectorMode::Off] {
        let response = WaveToThrustResponse::new(&base, mode, &coeffs, &k_delta, eta_star.z).expect("G");
        let astatic = WaveToThrustResponse::new(&base, CorrectorMode::Astatic, &coeffs, &k_delta, eta_star.z)
            .expect("G");
        for omega in [0.2, tuned, 1.0] {
            let g = response.at(omega).expect("G");
            let ga = astatic.at(omega).expect("G");
            for j in 0..3 {
                let mut m = base.clone();
                m.amplitude = Vector3::zeros();
                m.amplitude[j] = eps[j];
                let held = Held {
                    segment: WaveSegment { omega_rad_s: omega, phase_rad: 0.0 },
                    irregular: None,
                    thrust: None,
                    blend: None,
                    delta: Vector3::zeros(),
                    eta_star,
                    mode,
                    k_delta: &k_delta,
                    coeffs: &coeffs,
                };
                let mut x = State::zeros();
                x.fixed_rows_mut::<3>(3).copy_from(&eta_star);
                x.fixed_rows_mut::<3>(9).copy_from(&eta_star);
                // 1500 s: the slowest mode (−0.0095 s⁻¹, the observer's surge error) has decayed
                // by e⁻⁹ at the start of the fit window [600, 1500) s.
                let steps = (1500.0 / DT) as usize;
                let mut samples = Vec::with_capacity(steps);
                for k in 0..steps {
                    let t = k as f64 * DT;
                    let (k1, out) = m.rhs(&held, t, &x);
                    if t >= 600.0 {
                        samples.push((t, out.tau));
                    }
                    x = rk4_step(&m, &held, t, DT, &x, &k1);
                }
                let measured = complex_amplitude(&samples, omega, eps[j]);
                // Relative to the column's size in this mode, or (in the notch, where G ≈ 0) to a
                // thousandth of the astatic column.
                let col = (0..3).map(|i| magnitude(g[(i, j)])).fold(0.0, f64::max);
                let col_a = (0..3).map(|i| magnitude(ga[(i, j)])).fold(0.0, f64::max);
                let scale = col.max(1e-3 * col_a);
                // Measured: at most 2.3e-5 (RK4 at dt = 0.05 s and the decayed transient).
                for i in 0..3 {
                    let e = magnitude(measured[i] - g[(i, j)]) / scale;
                    worst = worst.max(e);
                    assert!(
                        e < 2e-4,
                        "{mode:?}, ω = {omega}, G_{}{}: time domain {} vs G {} (error {e:e} of {scale:e})",
                        i + 1,
                        j + 1,
                        measured[i],
                        g[(i, j)]
                    );
                }
            }
        }
    }
    eprintln!("largest relative difference between G and the time-domain fit: {worst:e}");
}
