//! The closed loop linearised at the set-point (spec §8): its spectrum is the union of the
//! observer-error (6), controller-loop A (18) and corrector α (33) spectra, all in the left
//! half-plane, whatever β and μ (hence ω̂) are; and the analytic linearisation matches a
//! finite-difference Jacobian of the nonlinear right-hand side.

use dp_lab::sim::CorrectorMode;
use dp_lab::sim::closed_loop::{ClosedLoop, Held, State};
use dp_lab::sim::linear::closed_loop_linear;
use dp_lab::sim::scenario::ScenarioConfig;
use dp_lab::sim::tuning::tune_at;
use dp_lab::sim::waves::WaveSegment;
use nalgebra::linalg::balancing::balance_parlett_reinsch;
use nalgebra::{Complex, SMatrix, Vector3};

fn union_spectrum(m: &ClosedLoop, psi: f64) -> Vec<Complex<f64>> {
    let mut all: Vec<Complex<f64>> =
        m.observer.error_matrix(&m.vessel, psi).complex_eigenvalues().iter().copied().collect();
    all.extend(m.wave_to_thrust(psi).a.complex_eigenvalues().iter().copied());
    all.extend(m.structure.alpha.complex_eigenvalues().iter().copied());
    all
}

/// Greedy matching of two eigenvalue lists; returns the largest relative distance.
fn max_mismatch(got: &[Complex<f64>], want: &[Complex<f64>]) -> f64 {
    assert_eq!(got.len(), want.len());
    let mut used = vec![false; got.len()];
    let mut worst: f64 = 0.0;
    for w in want {
        let (idx, d) = got
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, g)| (i, (g - w).norm() / w.norm().max(1e-3)))
            .fold((usize::MAX, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        used[idx] = true;
        worst = worst.max(d);
    }
    worst
}

#[test]
fn closed_loop_spectrum_is_observer_union_loop_union_corrector_and_stable() {
    let m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
    for psi_deg in [30.0, 15.0] {
        let psi = f64::to_radians(psi_deg);
        let k_delta = m.k_delta(psi);
        let want = union_spectrum(&m, psi);
        for w in [0.3, 0.455, 0.6] {
            let coeffs = tune_at(&m.wave_to_thrust(psi), &m.structure, &k_delta, w).expect("tuning");
            for mode in CorrectorMode::CORRECTORS {
                let mut a = closed_loop_linear(&m, mode, &coeffs, &k_delta, psi);
                // β spans 1e-7…1e9: balance (a diagonal similarity, spectrum unchanged) so that the
                // QR iteration resolves the clustered eigenvalues near −0.1 and −1.1.
                balance_parlett_reinsch(&mut a);
                let got: Vec<Complex<f64>> = a.complex_eigenvalues().iter().copied().collect();
                assert!(got.iter().all(|z| z.re < 0.0), "{mode:?} at ψ = {psi_deg}°: unstable {got:?}");
                let e = max_mismatch(&got, &want);
                assert!(e < 1e-6, "{mode:?}, ω0 = {w}, ψ = {psi_deg}°: spectrum differs by {e:e}");
            }
        }
    }
}

#[test]
fn analytic_linearisation_matches_the_nonlinear_rhs() {
    let mut m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
    m.amplitude = Vector3::zeros();
    let eta_star = Vector3::new(10.0, 20.0, 30f64.to_radians());
    let k_delta = m.k_delta(eta_star.z);
    let coeffs = tune_at(&m.wave_to_thrust(eta_star.z), &m.structure, &k_delta, 0.455).expect("tuning");
    for mode in CorrectorMode::CORRECTORS {
        let held = Held {
            segment: WaveSegment { omega_rad_s: 0.455, phase_rad: 0.0 },
            irregular: None,
            delta: Vector3::zeros(),
            eta_star,
            mode,
            k_delta: &k_delta,
            coeffs: &coeffs,
            thrust: None,
            blend: None,
        };
        let mut x0 = State::zeros();
        x0.fixed_rows_mut::<3>(3).copy_from(&eta_star);
        x0.fixed_rows_mut::<3>(9).copy_from(&eta_star);
        let (f0, _) = m.rhs(&held, 0.0, &x0);
        assert!(f0.norm() < 1e-9, "the set-point is an equilibrium: {f0}");
        let mut fd = SMatrix::<f64, 18, 18>::zeros();
        for j in 0..18 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x0, x0);
            xp[j] += h;
            xm[j] -= h;
            let col = ((m.rhs(&held, 0.0, &xp).0 - m.rhs(&held, 0.0, &xm).0) / (2.0 * h))
                .fixed_rows::<18>(0)
                .into_owned();
            fd.set_column(j, &col);
        }
        let a = closed_loop_linear(&m, mode, &coeffs, &k_delta, eta_star.z);
        for j in 0..18 {
            let scale = a.column(j).norm().max(1e-12);
            let e = (a.column(j) - fd.column(j)).norm() / scale;
            assert!(e < 1e-6, "{mode:?}: column {j} differs by {e:e}");
        }
    }
}
