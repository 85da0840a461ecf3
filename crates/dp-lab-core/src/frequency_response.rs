//! The closed-loop frequency response from the wave to the thrust, `G(jω)`, spec §6 and §8.
//!
//! ```text
//! X' = A_cl X + B η_w,   τ = C X + D η_w,   G(s) = C (s I₁₈ − A_cl)⁻¹ B + D       (3×3)
//! ```
//!
//! `η_w` is added to the measurement (`y = η + η_w`, spec §1) and `τ = τ_dp + τ_f` is the whole
//! thrust. Both are linearised at the set-point with heading ψ* by [`super::linear::linearise`],
//! the exact linearisation of [`ClosedLoop::rhs`]. There η enters only through `y`: the
//! observer (5), the PD law (7) and the corrector (8) all read `y`, and the plant kinematics
//! `η' = R(ψ) ν` depends on ψ only through `R'(ψ) ν = 0` at `ν = 0`. So `∂f/∂η_w = ∂f/∂η` at the
//! equilibrium: **B is the η-columns of `A_cl` and D is the η-columns of `∂τ/∂X`** (checked
//! against finite differences of the nonlinear right-hand side in the tests).
//!
//! Units: `G_11, G_22` in N/m, `G_33` in N·m/rad (the off-diagonal entries in N/m, N/rad, N·m/m).
//!
//! Because `ỹ = T_obs(s) η_w` is exogenous (the cascade of spec §2), `G = (P1 + P2 F) T_obs`:
//! the dynamical corrector tuned at ω0 makes `F(jω0) = F*(ω0)` and so `G(jω0) = 0`, a zero of the
//! wave-to-thrust path at the wave frequency (Proposition 3, (16), (21)–(23)), while `F(0) = K_Δ`
//! (14) keeps `G(0)` equal to the astatic corrector's, which rejects constant loads.
//!
//! The wave filter (mode `wave_filter`, [`super::wave_filter`]) reads none of the paper's observer
//! and corrector states: its G is realised on the plant and its own states, 24 in all, exactly.
//!
//! Evaluating G at one frequency is an LU solve of a fixed-size complex 18×18 (24×24) system: no heap
//! allocation, no panic (a singular `jωI − A_cl`, impossible for the Hurwitz `A_cl` of a valid
//! configuration, gives `None`).

use nalgebra::{Complex, Matrix3, SMatrix, SVector};

use super::closed_loop::ClosedLoop;
use super::corrector::{CorrectorCoeffs, CorrectorMode};
use super::error::TuningError;
use super::linear::linearise;
use super::tuning::tune_at;

type C64 = Complex<f64>;

/// The index of the first η state in `X = (ν, η, ν̂, η̂, x_f)` (and in the wave filter's loop).
const ETA: usize = 3;

/// A balanced state-space realisation `(A, B, C, D)` of `η_w → τ` with N states.
#[derive(Debug, Clone, PartialEq)]
struct Realisation<const N: usize> {
    /// `D⁻¹ A_cl D` with the balancing diagonal D (the spectrum and G are unchanged; the entries,
    /// which span 1e-10…1e9 in SI units, are brought to similar sizes for the LU).
    a: SMatrix<f64, N, N>,
    /// `D⁻¹ B`.
    b: SMatrix<f64, N, 3>,
    /// `C D`.
    c: SMatrix<f64, 3, N>,
    /// The direct feed-through `∂τ/∂y` \[N/m, N·m/rad\].
    d: Matrix3<f64>,
}

// nalgebra's LU of a generic `Const<N>` needs bounds that only concrete sizes meet: the two sizes
// get the same code by this macro.
macro_rules! realisation_of_size {
    ($n:literal) => {
        impl Realisation<$n> {
            /// From the linearisation `(A_cl, ∂τ/∂X)`, whose η-columns are B and D; `None` if not finite.
            fn new(mut a: SMatrix<f64, $n, $n>, dtau: SMatrix<f64, 3, $n>) -> Option<Self> {
                let b = a.fixed_columns::<3>(ETA).into_owned();
                let d = dtau.fixed_columns::<3>(ETA).into_owned();
                if !(a.iter().chain(dtau.iter()).all(|v| v.is_finite())) {
                    return None;
                }
                // Balancing (Parlett–Reinsch, powers of two, so it is exact): A ← D⁻¹AD.
                let scale: SVector<f64, $n> = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a);
                let b = SMatrix::<f64, $n, 3>::from_fn(|i, j| b[(i, j)] / scale[i]);
                let c = SMatrix::<f64, 3, $n>::from_fn(|i, j| dtau[(i, j)] * scale[j]);
                Some(Self { a, b, c, d })
            }

            /// `C (sI − A)⁻¹ B + D` at `s = jω`.
            fn at(&self, omega_rad_s: f64) -> Option<Matrix3<C64>> {
                let s = Complex::new(0.0, omega_rad_s);
                let m = SMatrix::<C64, $n, $n>::from_fn(|i, j| {
                    let aij = Complex::new(-self.a[(i, j)], 0.0);
                    if i == j { s + aij } else { aij }
                });
                let x = m.lu().solve(&self.b.map(|v| Complex::new(v, 0.0)))?;
                let g = self.c.map(|v| Complex::new(v, 0.0)) * x + self.d.map(|v| Complex::new(v, 0.0));
                g.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(g)
            }
        }
    };
}

realisation_of_size!(18);
realisation_of_size!(24);

/// The realisation of a mode: the paper's 18 states, or the wave filter's loop of 24
/// ([`crate::wave_filter::WaveFilter::linearise`]: the plant and the filter's 18 states).
// The sizes differ by 2.3 kB on the stack: a box would put the realisation on the heap for a
// saving that does not matter (a response is built once and evaluated many times).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Loop {
    Paper(Realisation<18>),
    WaveFilter(Realisation<24>),
}

/// The linear map `η_w → τ` of the closed loop in one corrector mode at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveToThrustResponse {
    realisation: Loop,
    /// The mode the response is of.
    pub mode: CorrectorMode,
    /// The frequency the notch modes are tuned to, and the wave filter's ω_o \[rad/s\] (ignored
    /// by astatic and off).
    pub tuned_rad_s: f64,
    /// The heading of the linearisation \[rad\].
    pub psi_star_rad: f64,
}

impl WaveToThrustResponse {
    /// The response with a given tuning (β, μ) and K_Δ(ψ*), as the running simulation holds them
    /// (`wave_filter`: its ω_o is the tuning's frequency). `None` if the linearisation is not
    /// finite (or ω_o is not positive).
    pub fn new(
        model: &ClosedLoop,
        mode: CorrectorMode,
        coeffs: &CorrectorCoeffs,
        k_delta: &Matrix3<f64>,
        psi_star_rad: f64,
    ) -> Option<Self> {
        let omega_o = model.wave_filter.omega_o(coeffs.omega_rad_s);
        Self::with_omega_o(model, mode, coeffs, k_delta, psi_star_rad, omega_o)
    }

    /// As [`WaveToThrustResponse::new`], the wave filter's wave model at `omega_o_rad_s`.
    fn with_omega_o(
        model: &ClosedLoop,
        mode: CorrectorMode,
        coeffs: &CorrectorCoeffs,
        k_delta: &Matrix3<f64>,
        psi_star_rad: f64,
        omega_o: f64,
    ) -> Option<Self> {
        let realisation = if mode == CorrectorMode::WaveFilter {
            if omega_o.is_nan() || omega_o <= 0.0 {
                return None;
            }
            let (a, dtau) =
                model.wave_filter.linearise(&model.vessel, &model.observer, &model.pd, omega_o, psi_star_rad);
            Loop::WaveFilter(Realisation::<24>::new(a, dtau)?)
        } else {
            let (a, dtau) = linearise(model, mode, coeffs, k_delta, psi_star_rad);
            Loop::Paper(Realisation::<18>::new(a, dtau)?)
        };
        let tuned_rad_s = if mode == CorrectorMode::WaveFilter { omega_o } else { coeffs.omega_rad_s };
        Some(Self { realisation, mode, tuned_rad_s, psi_star_rad })
    }

    /// The response of `mode` at heading ψ*, the notch modes (dynamical, fixed) tuned at
    /// `tuned_rad_s` by the corrector's own tuning [`tune_at`] (F(0) = K_Δ, F(jω0) = F*(ω0)), the
    /// wave filter's wave model at ω_o = `tuned_rad_s` (whatever the model's own ω_o). Astatic, off and the wave filter do not use
    /// β, μ (x_f does not reach τ), so they are never tuned.
    pub fn for_mode(
        model: &ClosedLoop,
        mode: CorrectorMode,
        tuned_rad_s: f64,
        psi_star_rad: f64,
    ) -> Result<Self, TuningError> {
        let k_delta = model.k_delta(psi_star_rad);
        let coeffs = match mode {
            CorrectorMode::Dynamical | CorrectorMode::Fixed => {
                tune_at(&model.wave_to_thrust(psi_star_rad), &model.structure, &k_delta, tuned_rad_s)?
            }
            CorrectorMode::Astatic | CorrectorMode::Off | CorrectorMode::WaveFilter => {
                CorrectorCoeffs { beta: SMatrix::zeros(), mu: Matrix3::zeros(), omega_rad_s: tuned_rad_s }
            }
        };
        Self::with_omega_o(model, mode, &coeffs, &k_delta, psi_star_rad, tuned_rad_s)
            .ok_or(TuningError::NonFinite { omega: tuned_rad_s })
    }

    /// `G(jω)` (3×3 complex): column j is the thrust per unit wave in DOF j. `None` for a
    /// non-finite or negative ω, or if `jωI − A_cl` is singular.
    pub fn at(&self, omega_rad_s: f64) -> Option<Matrix3<C64>> {
        if !(omega_rad_s.is_finite() && omega_rad_s >= 0.0) {
            return None;
        }
        match &self.realisation {
            Loop::Paper(r) => r.at(omega_rad_s),
            Loop::WaveFilter(r) => r.at(omega_rad_s),
        }
    }
}

/// `n` frequencies from `from` to `to` (both included), equally spaced in log ω; `n = 1` gives
/// `from`. The caller checks `0 < from < to`.
pub fn log_spaced(from_rad_s: f64, to_rad_s: f64, n: usize) -> impl Iterator<Item = f64> {
    let (lo, hi) = (libm::log10(from_rad_s), libm::log10(to_rad_s));
    let last = n.saturating_sub(1);
    (0..n).map(move |k| match k {
        0 => from_rad_s,
        k if k == last => to_rad_s,
        k => libm::pow(10.0, lo + (hi - lo) * k as f64 / last as f64),
    })
}

/// The magnitude of a complex gain in SI units.
pub fn magnitude(z: C64) -> f64 {
    libm::hypot(z.re, z.im)
}

/// The phase of a complex gain in degrees, in (−180, 180].
pub fn phase_deg(z: C64) -> f64 {
    libm::atan2(z.im, z.re).to_degrees()
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;
    use crate::ScenarioConfig;
    use crate::closed_loop::{Held, State};
    use crate::waves::WaveSegment;

    fn model() -> ClosedLoop {
        ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model")
    }

    fn max_abs(g: &Matrix3<C64>) -> f64 {
        g.iter().map(|z| magnitude(*z)).fold(0.0, f64::max)
    }

    #[test]
    fn the_dynamical_corrector_zeroes_the_wave_thrust_at_its_tuning_frequency_eq_16() {
        let m = model();
        let psi = 30f64.to_radians();
        for w0 in [0.3, 0.455, 0.7] {
            let astatic =
                WaveToThrustResponse::for_mode(&m, CorrectorMode::Astatic, w0, psi).expect("astatic");
            let dynamical =
                WaveToThrustResponse::for_mode(&m, CorrectorMode::Dynamical, w0, psi).expect("dynamical");
            let ga = astatic.at(w0).expect("G astatic");
            let gd = dynamical.at(w0).expect("G dynamical");
            for i in 0..3 {
                let (a, d) = (magnitude(ga[(i, i)]), magnitude(gd[(i, i)]));
                assert!(d * 1e6 <= a, "ω0 = {w0}: |G_{i}{i}| dynamical {d:e} vs astatic {a:e}");
            }
            // The whole matrix vanishes, not only its diagonal.
            assert!(max_abs(&gd) * 1e6 <= max_abs(&ga), "ω0 = {w0}: {gd}");
            // Away from ω0 the dynamical corrector does not vanish: the zero is a notch.
            let away = dynamical.at(2.0 * w0).expect("G");
            assert!(max_abs(&away) > 1e-2 * max_abs(&astatic.at(2.0 * w0).expect("G")));
        }
    }

    #[test]
    fn at_low_frequency_the_dynamical_corrector_acts_as_the_astatic_one_eq_14() {
        // A constant measurement offset moves the ship, not the thrust: G(0) = 0 in every mode
        // (at rest τ = −d = 0). F(0) = K_Δ makes the dynamical corrector's G agree with the
        // astatic one's to second order in ω (measured: 2.4e-4 at 1e-3 rad/s, 2.4e-6 at 1e-4).
        let m = model();
        let psi = 30f64.to_radians();
        let r = |mode| WaveToThrustResponse::for_mode(&m, mode, 0.455, psi).expect("response");
        let (a, d, off) = (r(CorrectorMode::Astatic), r(CorrectorMode::Dynamical), r(CorrectorMode::Off));
        assert!(max_abs(&d.at(0.0).expect("G")) < 1e-6 && max_abs(&a.at(0.0).expect("G")) < 1e-6);
        let rel = |x: &WaveToThrustResponse, w: f64| {
            let (ga, gx) = (a.at(w).expect("G"), x.at(w).expect("G"));
            max_abs(&(ga - gx)) / max_abs(&ga)
        };
        let (e3, e4) = (rel(&d, 1e-3), rel(&d, 1e-4));
        assert!(e4 < 1e-4 && e4 < 0.02 * e3, "dynamical vs astatic: {e3:e} at 1e-3, {e4:e} at 1e-4 rad/s");
        // Off (F = 0) differs to first order in ω: about 1.9e-3 at 1e-4 rad/s.
        let off4 = rel(&off, 1e-4);
        assert!(off4 > 100.0 * e4, "off vs astatic {off4:e}, dynamical vs astatic {e4:e}");
    }

    /// B and D are the η-columns of A_cl and of ∂τ/∂X: the derivative of the nonlinear RHS with
    /// respect to the measurement wave (held in `delta`, which is added to η_w) equals them.
    #[test]
    fn b_and_d_are_the_eta_columns_checked_by_finite_differences_of_the_nonlinear_rhs() {
        let mut m = model();
        m.amplitude = Vector3::zeros();
        let eta_star = Vector3::new(10.0, 20.0, 30f64.to_radians());
        let k_delta = m.k_delta(eta_star.z);
        let coeffs = tune_at(&m.wave_to_thrust(eta_star.z), &m.structure, &k_delta, 0.455).expect("tune");
        for mode in CorrectorMode::CORRECTORS {
            let (a, dtau) = linearise(&m, mode, &coeffs, &k_delta, eta_star.z);
            let mut x0 = State::zeros();
            x0.fixed_rows_mut::<3>(3).copy_from(&eta_star);
            x0.fixed_rows_mut::<3>(9).copy_from(&eta_star);
            let held = |delta: Vector3<f64>| Held {
                segment: WaveSegment { omega_rad_s: 0.455, phase_rad: 0.0 },
                irregular: None,
                thrust: None,
                blend: None,
                delta,
                eta_star,
                mode,
                k_delta: &k_delta,
                coeffs: &coeffs,
            };
            for j in 0..3 {
                let h = if j == 2 { 1e-7 } else { 1e-5 };
                let mut e = Vector3::zeros();
                e[j] = h;
                let (fp, op) = m.rhs(&held(e), 0.0, &x0);
                let (fm, om) = m.rhs(&held(-e), 0.0, &x0);
                let df = ((fp - fm) / (2.0 * h)).fixed_rows::<18>(0).into_owned();
                let dt = (op.tau - om.tau) / (2.0 * h);
                let col = a.column(ETA + j);
                let err = (col - df).norm() / col.norm().max(1e-12);
                assert!(err < 1e-6, "{mode:?}: ∂f/∂η_w{j} differs from A_cl column by {err:e}");
                let dcol = dtau.column(ETA + j);
                let err = (dcol - dt).norm() / dcol.norm().max(1e-12);
                assert!(err < 1e-6 || dcol.norm() == dt.norm(), "{mode:?}: ∂τ/∂η_w{j} differs by {err:e}");
            }
        }
    }

    #[test]
    fn balancing_does_not_change_g() {
        // The balanced realisation against the plain one, solved without balancing here.
        let m = model();
        let psi = 15f64.to_radians();
        let k_delta = m.k_delta(psi);
        let coeffs = tune_at(&m.wave_to_thrust(psi), &m.structure, &k_delta, 0.3).expect("tune");
        let r = WaveToThrustResponse::new(&m, CorrectorMode::Dynamical, &coeffs, &k_delta, psi).expect("r");
        let (a, dtau) = linearise(&m, CorrectorMode::Dynamical, &coeffs, &k_delta, psi);
        for w in [0.05, 0.2, 1.0, 3.0] {
            let s = Complex::new(0.0, w);
            let si_a = SMatrix::<C64, 18, 18>::from_fn(|i, j| {
                let v = Complex::new(-a[(i, j)], 0.0);
                if i == j { s + v } else { v }
            });
            let b = a.fixed_columns::<3>(ETA).map(|v| Complex::new(v, 0.0));
            let x = si_a.lu().solve(&b).expect("solve");
            let plain = dtau.map(|v| Complex::new(v, 0.0)) * x
                + dtau.fixed_columns::<3>(ETA).map(|v| Complex::new(v, 0.0));
            let g = r.at(w).expect("G");
            // The unbalanced LU rounds differently (its entries span 19 decades): agreement to
            // rounding, not to the last digit.
            assert!(max_abs(&(g - plain)) < 1e-7 * max_abs(&plain), "ω = {w}: {g} vs {plain}");
        }
    }

    #[test]
    fn bad_frequencies_are_none_not_a_panic() {
        let r = WaveToThrustResponse::for_mode(&model(), CorrectorMode::Off, 0.455, 0.0).expect("r");
        for w in [f64::NAN, f64::INFINITY, -1.0] {
            assert!(r.at(w).is_none());
        }
        assert!(WaveToThrustResponse::for_mode(&model(), CorrectorMode::Dynamical, -1.0, 0.0).is_err());
    }

    #[test]
    fn log_spacing_hits_both_ends() {
        let w: Vec<f64> = log_spaced(0.05, 2.0, 5).collect();
        assert_eq!(w.len(), 5);
        assert_eq!((w[0], w[4]), (0.05, 2.0));
        assert!((w[1] / w[0] - w[4] / w[3]).abs() < 1e-12);
        assert_eq!(log_spaced(0.3, 2.0, 1).collect::<Vec<_>>(), vec![0.3]);
    }
}
