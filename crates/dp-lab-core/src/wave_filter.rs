//! The wave-filtering observer of Fossen & Strand (1999) with PID on its low-frequency estimate:
//! the industrial structure the paper's observer (5) is a reduction of (spec §2 removes the wave
//! and bias states), with the gains of Fossen's MSS toolbox (`exPassiveObs.m`). It is the
//! corrector mode `wave_filter`: no corrector, the thrust does not read ỹ of (5).
//!
//! ```text
//! ξ'   = A_w(ω_o) ξ + K_ξ(ω_o) ỹ_w,   A_w = [[0, I], [−ω_o² I, −2λω_o I]]     (ξ ∈ R⁶)
//! K_ξ  = [ −2(1−λ)(ω_c/ω_o) I ; 2ω_o(1−λ) I ],  ω_c = diag K2 (1.1 rad/s in the paper)
//! η̂'   = R(y₃) ν̂ + K2 ỹ_w
//! b̂'   = −b̂ / T_b + K3 ỹ_w                     (K3 = 0.1·K1, T_b = 1000 s by default)
//! M ν̂' = −D ν̂ + Rᵀ(y₃) b̂ + τ + Rᵀ(y₃) K1 ỹ_w    (K1, K2 of (5); K1 is MSS's K4)
//! ỹ_w  = y − η̂ − [0 I] ξ
//! z'   = Rᵀ(y₃)(y − η*)                          (integral action on the measured position)
//! τ_wf = −Kd ν̂ − Rᵀ(y₃) Kp (η̂ − η*) − Rᵀ(y₃) b̂ − Ki z
//! ```
//!
//! ω_o, the wave model's frequency, is by default the frequency of the corrector's tuning in use
//! (the CSV's `w_tuned`): ω̂ through the re-tuning policy of spec §10 (or the true ω under the
//! oracle policy), so the wave filter follows the sea exactly as the dynamical corrector's notch
//! does; in `wave_filter` mode the tuning follows the policy as in `dynamical`. The key
//! `corrector.wave_filter_omega_rad_s` > 0 holds ω_o fixed instead (the wave filter's counterpart of
//! the `fixed` notch); `corrector.fixed_omega` belongs to the `fixed` mode alone and never sets ω_o.
//!
//! The 18 states `(ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z)` are the closed loop's states 18–35. They are
//! integrated in every mode, driven by the applied thrust and the measurement as in `wave_filter`
//! mode, so that a switch to it finds them converged (as `x_f` is for the dynamical corrector);
//! they reach τ only in `wave_filter` mode, so the other modes' arithmetic is that of the paper.
//! In the other modes the integrator would wind up (it sums an error the active law does not act
//! on: the transit to a new set-point, or the offset of `off` under a load), so there z also
//! tracks the active law (back-calculation over [`TRACKING_TIME_S`]):
//!
//! ```text
//! z' = Rᵀ(y₃)(y − η*) + (τ_wf − τ) ⊘ (Ki T_t)    (per DOF with Ki > 0; the term is zero in `wave_filter` mode)
//! ```
//!
//! so that at a live switch τ_wf already equals the old law's low-frequency τ: the switch keeps the
//! thrust's low-frequency part and changes its wave part from the old law's to the filter's (no
//! step from a cold observer or a wound-up integral).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::controller::PdGains;
use super::frames::{Rotation, ned_from_body};
use super::observer::ObserverGains;
use super::vessel::Vessel;

/// The number of wave-filter states `(ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z)`.
pub const STATES: usize = 18;
/// The wave filter's states.
pub type FilterState = SVector<f64, STATES>;

/// Offsets of the blocks of [`FilterState`].
const NU_HAT: usize = 0;
const ETA_HAT: usize = 3;
const XI_1: usize = 6;
const XI_2: usize = 9;
const BIAS: usize = 12;
const INTEGRAL: usize = 15;

/// The relative damping λ of the wave model (MSS `exPassiveObs.m`).
pub const DEFAULT_LAMBDA: f64 = 0.1;
/// The bias time constant T_b \[s\] (MSS `exPassiveObs.m`).
pub const DEFAULT_BIAS_TIME_S: f64 = 1000.0;
/// diag K3 = 0.1·K1 of the paper \[N/(m·s), N/(m·s), N·m/(rad·s)\] (MSS: K3 = 0.1·K4).
pub const DEFAULT_K3: [f64; 3] = [0.01, 0.01, 0.001];
/// diag Ki \[N/(m·s), N/(m·s), N·m/(rad·s)\]: the integral gain of the PID on the estimate.
pub const DEFAULT_KI: [f64; 3] = [8.53e3, 2.17e3, 9.83e5];

/// The time constant of the integrator's tracking in the other modes \[s\]: z follows the value
/// that makes τ_wf equal the active law's τ (back-calculation, Åström & Hägglund), slowly enough
/// that the wave part of an astatic τ moves Ki·z by little (|τ_f|/(ω T_t): about 1.5e4 N in
/// paper1's astatic phase against its 7e5 N wave thrust).
pub const TRACKING_TIME_S: f64 = 100.0;

/// What the loop gives the wave filter at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    /// R(y₃).
    pub r_y: &'a Rotation,
    /// ω_o \[rad/s\].
    pub omega_o_rad_s: f64,
    /// The thrust the vessel receives (the model input of ν̂_w).
    pub tau_applied: Vector3<f64>,
    /// The thrust the active law commands (τ_wf itself in `wave_filter` mode).
    pub tau_commanded: Vector3<f64>,
    /// The measurement y.
    pub y: Vector3<f64>,
    /// η* (ψ in rad).
    pub eta_star: Vector3<f64>,
}

/// The wave filter's own parameters (K1, K2 are the observer's, Kp, Kd the PD law's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveFilter {
    /// λ, the wave model's relative damping.
    pub lambda: f64,
    /// T_b \[s\].
    pub bias_time_s: f64,
    /// diag K3 \[N/(m·s), N/(m·s), N·m/(rad·s)\].
    pub k3: Vector3<f64>,
    /// diag Ki \[N/(m·s), N/(m·s), N·m/(rad·s)\].
    pub ki: Vector3<f64>,
    /// ω_o held fixed \[rad/s\], or `None`: the frequency of the tuning in use.
    pub fixed_omega_o_rad_s: Option<f64>,
}

/// The named blocks of a [`FilterState`].
struct Blocks {
    nu_hat: Vector3<f64>,
    eta_hat: Vector3<f64>,
    xi_1: Vector3<f64>,
    xi_2: Vector3<f64>,
    bias: Vector3<f64>,
    integral: Vector3<f64>,
}

impl Blocks {
    fn of(s: &FilterState) -> Self {
        let b = |i| s.fixed_rows::<3>(i).into_owned();
        Self {
            nu_hat: b(NU_HAT),
            eta_hat: b(ETA_HAT),
            xi_1: b(XI_1),
            xi_2: b(XI_2),
            bias: b(BIAS),
            integral: b(INTEGRAL),
        }
    }
}

impl WaveFilter {
    /// ω_o when the corrector's tuning in use is at `tuned_rad_s`.
    pub fn omega_o(&self, tuned_rad_s: f64) -> f64 {
        self.fixed_omega_o_rad_s.unwrap_or(tuned_rad_s)
    }

    /// The gains `K_ξ` at ω_o: the rows of ξ₁ (per DOF, from ω_c = diag K2) and of ξ₂.
    fn k_xi(&self, observer: &ObserverGains, omega_o_rad_s: f64) -> (Vector3<f64>, f64) {
        let k_xi_1 = observer.k2_diagonal() * (-2.0 * (1.0 - self.lambda) / omega_o_rad_s);
        (k_xi_1, 2.0 * omega_o_rad_s * (1.0 - self.lambda))
    }

    /// The state η̂_w of a filter at rest on the estimate `eta_hat` (the start of a run).
    pub fn at_rest(eta_hat: &Vector3<f64>) -> FilterState {
        let mut s = FilterState::zeros();
        s.fixed_rows_mut::<3>(ETA_HAT).copy_from(eta_hat);
        s
    }

    /// The low-frequency estimates `(ν̂_w, η̂_w)` of a filter state.
    pub fn estimates(s: &FilterState) -> (Vector3<f64>, Vector3<f64>) {
        (s.fixed_rows::<3>(NU_HAT).into_owned(), s.fixed_rows::<3>(ETA_HAT).into_owned())
    }

    /// `τ_wf`, the PID on the low-frequency estimate (`r_y` = R(y₃)).
    pub fn thrust(
        &self,
        pd: &PdGains,
        r_y: &Rotation,
        eta_star: &Vector3<f64>,
        s: &FilterState,
    ) -> Vector3<f64> {
        let x = Blocks::of(s);
        pd.tau_dp(&x.nu_hat, &x.eta_hat, eta_star, r_y)
            - r_y.body_from_ned(&x.bias)
            - self.ki.component_mul(&x.integral)
    }

    /// The state derivative (`drive`: what the loop gives the filter at this instant).
    pub fn derivative(
        &self,
        vessel: &Vessel,
        observer: &ObserverGains,
        pd: &PdGains,
        drive: &Drive<'_>,
        s: &FilterState,
    ) -> FilterState {
        let x = Blocks::of(s);
        let (r_y, y, omega_o) = (drive.r_y, &drive.y, drive.omega_o_rad_s);
        let y_tilde = y - x.eta_hat - x.xi_2;
        let (k_xi_1, k_xi_2) = self.k_xi(observer, omega_o);
        let w2 = omega_o * omega_o;
        let damping = 2.0 * self.lambda * omega_o;
        let force = r_y.body_from_ned(&(x.bias + observer.k1_diagonal().component_mul(&y_tilde)));
        // Tracking: zero in `wave_filter` mode, where the law's τ is τ_wf itself.
        let mismatch = self.thrust(pd, r_y, &drive.eta_star, s) - drive.tau_commanded;
        let tracking = Vector3::from_fn(|i, _| match self.ki[i] > 0.0 {
            true => mismatch[i] / (self.ki[i] * TRACKING_TIME_S),
            false => 0.0,
        });
        let mut d = FilterState::zeros();
        let mut put = |i: usize, v: Vector3<f64>| d.fixed_rows_mut::<3>(i).copy_from(&v);
        put(NU_HAT, vessel.m_inv * (drive.tau_applied - vessel.d * x.nu_hat + force));
        put(ETA_HAT, r_y.ned_from_body(&x.nu_hat) + observer.k2_diagonal().component_mul(&y_tilde));
        put(XI_1, x.xi_2 + k_xi_1.component_mul(&y_tilde));
        put(XI_2, -x.xi_1 * w2 - x.xi_2 * damping + y_tilde * k_xi_2);
        put(BIAS, -x.bias / self.bias_time_s + self.k3.component_mul(&y_tilde));
        put(INTEGRAL, r_y.body_from_ned(&(y - drive.eta_star)) + tracking);
        d
    }

    /// The exact linearisation at the set-point (heading ψ*, all rates, errors, ξ, b̂ and z zero)
    /// in the states `(ν, η, ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z)` (24): `(A, ∂τ/∂X)`. The paper's observer and
    /// `x_f` are left out: in `wave_filter` mode τ reads neither, so they do not change G(jω).
    /// Every rotation is R(ψ*); its derivative multiplies ν̂_w, b̂ or an error, zero there.
    pub fn linearise(
        &self,
        vessel: &Vessel,
        observer: &ObserverGains,
        pd: &PdGains,
        omega_o_rad_s: f64,
        psi_star_rad: f64,
    ) -> (SMatrix<f64, 24, 24>, SMatrix<f64, 3, 24>) {
        // Column offsets in X = (ν, η, ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z).
        let (nu, eta, nh, eh, x1, x2, b, z) = (0, 3, 6, 9, 12, 15, 18, 21);
        let r = ned_from_body(psi_star_rad);
        let rt = r.transpose();
        let i3 = Matrix3::identity();
        let (k1, k2) = (observer.k1(), observer.k2());
        let (k_xi_1, k_xi_2) = self.k_xi(observer, omega_o_rad_s);
        let mut dtau = SMatrix::<f64, 3, 24>::zeros();
        dtau.fixed_view_mut::<3, 3>(0, nh).copy_from(&(-pd.kd));
        dtau.fixed_view_mut::<3, 3>(0, eh).copy_from(&(-rt * pd.kp));
        dtau.fixed_view_mut::<3, 3>(0, b).copy_from(&(-rt));
        dtau.fixed_view_mut::<3, 3>(0, z).copy_from(&(-Matrix3::from_diagonal(&self.ki)));
        // ∂ỹ_w/∂X: +I at η, −I at η̂_w and ξ₂.
        let mut dy = SMatrix::<f64, 3, 24>::zeros();
        dy.fixed_view_mut::<3, 3>(0, eta).copy_from(&i3);
        dy.fixed_view_mut::<3, 3>(0, eh).copy_from(&(-i3));
        dy.fixed_view_mut::<3, 3>(0, x2).copy_from(&(-i3));
        let mut a = SMatrix::<f64, 24, 24>::zeros();
        let mut plant = vessel.m_inv * dtau;
        plant.fixed_view_mut::<3, 3>(0, nu).copy_from(&(-vessel.m_inv * vessel.d));
        a.fixed_view_mut::<3, 24>(nu, 0).copy_from(&plant);
        a.fixed_view_mut::<3, 3>(eta, nu).copy_from(&r);
        let mut obs = vessel.m_inv * (dtau + rt * k1 * dy);
        let mut blk = obs.fixed_view_mut::<3, 3>(0, nh);
        blk += -vessel.m_inv * vessel.d;
        let mut blk = obs.fixed_view_mut::<3, 3>(0, b);
        blk += vessel.m_inv * rt;
        a.fixed_view_mut::<3, 24>(nh, 0).copy_from(&obs);
        let mut row = k2 * dy;
        let mut blk = row.fixed_view_mut::<3, 3>(0, nh);
        blk += r;
        a.fixed_view_mut::<3, 24>(eh, 0).copy_from(&row);
        let mut row = Matrix3::from_diagonal(&k_xi_1) * dy;
        let mut blk = row.fixed_view_mut::<3, 3>(0, x2);
        blk += i3;
        a.fixed_view_mut::<3, 24>(x1, 0).copy_from(&row);
        let mut row = dy * k_xi_2;
        row.fixed_view_mut::<3, 3>(0, x1).copy_from(&(-i3 * (omega_o_rad_s * omega_o_rad_s)));
        let mut blk = row.fixed_view_mut::<3, 3>(0, x2);
        blk += -i3 * (2.0 * self.lambda * omega_o_rad_s);
        a.fixed_view_mut::<3, 24>(x2, 0).copy_from(&row);
        let mut row = Matrix3::from_diagonal(&self.k3) * dy;
        let mut blk = row.fixed_view_mut::<3, 3>(0, b);
        blk += -i3 / self.bias_time_s;
        a.fixed_view_mut::<3, 24>(b, 0).copy_from(&row);
        a.fixed_view_mut::<3, 3>(z, eta).copy_from(&rt);
        (a, dtau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ScenarioConfig;
    use crate::closed_loop::{ClosedLoop, Held, PAPER_STATES, State};
    use crate::corrector::{CorrectorCoeffs, CorrectorMode};
    use crate::waves::WaveSegment;

    /// The index in the closed loop's 36 states of state `i` of the linearisation's 24: ν and η
    /// are the loop's first six, the rest the wave filter's block.
    fn loop_index(i: usize) -> usize {
        if i < 6 { i } else { PAPER_STATES + i - 6 }
    }

    #[test]
    fn the_linearisation_is_the_jacobian_of_the_nonlinear_rhs() {
        let mut m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
        m.amplitude = Vector3::zeros();
        let eta_star = Vector3::new(10.0, 20.0, 30f64.to_radians());
        let omega_o = 0.455;
        let held = Held {
            segment: WaveSegment { omega_rad_s: omega_o, phase_rad: 0.0 },
            irregular: None,
            delta: Vector3::zeros(),
            eta_star,
            mode: CorrectorMode::WaveFilter,
            k_delta: m.k_delta(eta_star.z),
            coeffs: CorrectorCoeffs { beta: SMatrix::zeros(), mu: Matrix3::zeros(), omega_rad_s: omega_o },
            thrust: None,
        };
        let mut x0 = State::zeros();
        x0.fixed_rows_mut::<3>(3).copy_from(&eta_star);
        x0.fixed_rows_mut::<3>(9).copy_from(&eta_star);
        x0.fixed_rows_mut::<STATES>(PAPER_STATES).copy_from(&WaveFilter::at_rest(&eta_star));
        let (f0, out) = m.rhs(&held, 0.0, &x0);
        assert!(f0.norm() < 1e-9 && out.tau.norm() < 1e-9, "the set-point is an equilibrium: {f0}");
        let (a, dtau) = m.wave_filter.linearise(&m.vessel, &m.observer, &m.pd, omega_o, eta_star.z);
        for j in 0..24 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x0, x0);
            xp[loop_index(j)] += h;
            xm[loop_index(j)] -= h;
            let ((fp, op), (fm, om)) = (m.rhs(&held, 0.0, &xp), m.rhs(&held, 0.0, &xm));
            let col = SVector::<f64, 24>::from_fn(|i, _| (fp[loop_index(i)] - fm[loop_index(i)]) / (2.0 * h));
            let scale = a.column(j).norm().max(1e-12);
            let e = (a.column(j) - col).norm() / scale;
            assert!(e < 1e-6, "column {j} differs by {e:e}");
            let dt = (op.tau - om.tau) / (2.0 * h);
            let e = (dtau.column(j) - dt).norm() / dtau.column(j).norm().max(1e-12);
            assert!(e < 1e-6 || dt.norm() == 0.0, "∂τ/∂X column {j} differs by {e:e}");
        }
    }

    #[test]
    fn the_wave_filter_is_stable_at_the_set_point() {
        let m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
        for (omega_o, psi_deg) in [(0.3, 30.0), (0.455, 30.0), (0.7, 15.0)] {
            let (mut a, _) =
                m.wave_filter.linearise(&m.vessel, &m.observer, &m.pd, omega_o, f64::to_radians(psi_deg));
            nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a);
            let eig = a.complex_eigenvalues();
            assert!(eig.iter().all(|z| z.re < 0.0), "ω_o = {omega_o}, ψ = {psi_deg}°: {eig}");
        }
    }
}
