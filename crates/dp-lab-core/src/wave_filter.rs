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
//! The 18 states `(ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z)` are the closed loop's states 18–35, integrated only
//! while the mode is `wave_filter` (from t = 0, or in a compared run set to it): the paper's modes
//! integrate the paper's 18 states alone. A live switch to the filter starts it from the running
//! observer ([`WaveFilter::at_switch`]), so that τ keeps its low-frequency part:
//!
//! ```text
//! ν̂_w = ν̂ − ν̂̄,  η̂_w = η̂ + ỹ̄,  ξ = 0             (x̄: the low-frequency part of x)
//! b̂ = −R(y₃) τ̄                                      (the load the thrust holds, as the model sees it)
//! Ki z = τ̄ − τ̄_f + Kd ν̂̄ − Rᵀ(y₃) Kp ỹ̄               (τ_dp's low-frequency part at that estimate)
//! ```
//!
//! Under a load the paper's observer (5), which has no bias state, settles on a constant ν̂̄ = D⁻¹τ̄
//! and a constant ỹ̄ (its η̂ beside the measurement): the filter starts on the estimate without
//! them, at rest on the low-frequency measurement, where its model balances (ν̂_w' = 0).
//!
//! so the PID's low-frequency output `τ_dp(ν̂_w, η̂_w) − Rᵀ b̂ − Ki z` is the active law's τ̄, and
//! the switch changes only τ's wave part, from the old law's to the filter's. τ̄, τ̄_f, ỹ̄ and ν̂̄
//! are [`LowFrequency`]: every step's values through two first-order lags of [`LOW_PASS_TIME_S`].
//! In a DOF with Ki = 0 the bias carries all of it.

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

/// The time constant of each of [`LowFrequency`]'s two lags \[s\]: the pair passes
/// 1/(1 + (ωT)²) of a wave, 1/187 at paper1's 0.455 rad/s (about 4e3 N of its astatic law's
/// 7e5 N wave thrust) and 1/37 at the estimator's lowest 0.2 rad/s, and lags a change by 2T.
pub const LOW_PASS_TIME_S: f64 = 30.0;

/// What the loop gives the wave filter at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    /// R(y₃).
    pub r_y: &'a Rotation,
    /// ω_o \[rad/s\].
    pub omega_o_rad_s: f64,
    /// The thrust the vessel receives (the model input of ν̂_w).
    pub tau_applied: Vector3<f64>,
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

/// What a live switch to the filter starts from, at the step's t_k.
#[derive(Debug, Clone, Copy)]
pub struct Handover<'a> {
    /// The running observer's ν̂.
    pub nu_hat: &'a Vector3<f64>,
    /// The running observer's η̂ (ψ in rad).
    pub eta_hat: &'a Vector3<f64>,
    /// The measured heading y₃ \[rad\].
    pub y_psi_rad: f64,
    /// The low-frequency parts of the active law's τ, τ_f and of ỹ, ν̂.
    pub low: &'a LowFrequency,
}

/// The low-frequency parts of the active law's τ and τ_f and of ỹ and ν̂, from which a switch to
/// the filter starts: each step's values through two first-order lags of [`LOW_PASS_TIME_S`]
/// (backward Euler, `x += a (u − x)`, `a = dt/(T + dt)`: stable at any dt). Three multiply-adds
/// per value and step, in every mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowFrequency {
    pub(crate) gain: f64,
    /// τ, τ_f, ỹ, ν̂ after the first lag, then after the second.
    pub(crate) first: [Vector3<f64>; 4],
    pub(crate) second: [Vector3<f64>; 4],
}

impl LowFrequency {
    /// At rest (zero) for steps of `dt_s`.
    pub fn new(dt_s: f64) -> Self {
        let zero = [Vector3::zeros(); 4];
        Self { gain: dt_s / (LOW_PASS_TIME_S + dt_s), first: zero, second: zero }
    }

    /// Keeps the values, for steps of `dt_s` from now on.
    pub fn set_dt(&mut self, dt_s: f64) {
        self.gain = dt_s / (LOW_PASS_TIME_S + dt_s);
    }

    /// One step with the law's τ, τ_f, the innovation ỹ and the observer's ν̂ at t_k.
    pub fn update(
        &mut self,
        tau: &Vector3<f64>,
        tau_f: &Vector3<f64>,
        y_tilde: &Vector3<f64>,
        nu_hat: &Vector3<f64>,
    ) {
        let a = self.gain;
        for (i, u) in [tau, tau_f, y_tilde, nu_hat].into_iter().enumerate() {
            self.first[i] += (u - self.first[i]) * a;
            self.second[i] += (self.first[i] - self.second[i]) * a;
        }
    }

    /// τ̄ \[N, N, N·m\].
    pub fn tau(&self) -> Vector3<f64> {
        self.second[0]
    }

    /// τ̄_f \[N, N, N·m\].
    pub fn tau_f(&self) -> Vector3<f64> {
        self.second[1]
    }

    /// ỹ̄ \[m, m, rad\].
    pub fn y_tilde(&self) -> Vector3<f64> {
        self.second[2]
    }

    /// ν̂̄ \[m/s, m/s, rad/s\].
    pub fn nu_hat(&self) -> Vector3<f64> {
        self.second[3]
    }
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

    /// The state at a live switch to the filter (see the module's text): the running observer's
    /// estimate on the low-frequency measurement, no wave, and the bias and integral that give the
    /// active law's low-frequency τ.
    pub fn at_switch(&self, pd: &PdGains, h: &Handover<'_>) -> FilterState {
        let r_y = Rotation::new(h.y_psi_rad);
        let (tau, tau_f, y_tilde, nu_bar) = (h.low.tau(), h.low.tau_f(), h.low.y_tilde(), h.low.nu_hat());
        let (nu_hat, eta_hat) = (h.nu_hat - nu_bar, h.eta_hat + y_tilde);
        // τ_dp is affine in (ν̂, η̂): its low-frequency part at (ν̂_w, η̂_w).
        let tau_dp = tau - tau_f + pd.kd * nu_bar - r_y.body_from_ned(&(pd.kp * y_tilde));
        let with_integral = |i: usize| self.ki[i] > 0.0;
        let carried = Vector3::from_fn(|i, _| if with_integral(i) { tau[i] } else { tau[i] - tau_dp[i] });
        let integral = Vector3::from_fn(|i, _| match with_integral(i) {
            true => (tau_dp[i] + carried[i] - tau[i]) / self.ki[i],
            false => 0.0,
        });
        let mut s = FilterState::zeros();
        s.fixed_rows_mut::<3>(NU_HAT).copy_from(&nu_hat);
        s.fixed_rows_mut::<3>(ETA_HAT).copy_from(&eta_hat);
        s.fixed_rows_mut::<3>(BIAS).copy_from(&r_y.ned_from_body(&-carried));
        s.fixed_rows_mut::<3>(INTEGRAL).copy_from(&integral);
        s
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
        let mut d = FilterState::zeros();
        let mut put = |i: usize, v: Vector3<f64>| d.fixed_rows_mut::<3>(i).copy_from(&v);
        put(NU_HAT, vessel.m_inv * (drive.tau_applied - vessel.d * x.nu_hat + force));
        put(ETA_HAT, r_y.ned_from_body(&x.nu_hat) + observer.k2_diagonal().component_mul(&y_tilde));
        put(XI_1, x.xi_2 + k_xi_1.component_mul(&y_tilde));
        put(XI_2, -x.xi_1 * w2 - x.xi_2 * damping + y_tilde * k_xi_2);
        put(BIAS, -x.bias / self.bias_time_s + self.k3.component_mul(&y_tilde));
        put(INTEGRAL, r_y.body_from_ned(&(y - drive.eta_star)));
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
    use crate::closed_loop::{ClosedLoop, FilteredState, Held, PAPER_STATES};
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
        let k_delta = m.k_delta(eta_star.z);
        let coeffs = CorrectorCoeffs { beta: SMatrix::zeros(), mu: Matrix3::zeros(), omega_rad_s: omega_o };
        let held = Held {
            segment: WaveSegment { omega_rad_s: omega_o, phase_rad: 0.0 },
            irregular: None,
            delta: Vector3::zeros(),
            eta_star,
            mode: CorrectorMode::WaveFilter,
            k_delta: &k_delta,
            coeffs: &coeffs,
            thrust: None,
            blend: None,
        };
        let mut x0 = FilteredState::zeros();
        x0.fixed_rows_mut::<3>(3).copy_from(&eta_star);
        x0.fixed_rows_mut::<3>(9).copy_from(&eta_star);
        x0.fixed_rows_mut::<STATES>(PAPER_STATES).copy_from(&WaveFilter::at_rest(&eta_star));
        let (f0, out) = m.rhs_filtered(&held, 0.0, &x0);
        assert!(f0.norm() < 1e-9 && out.tau.norm() < 1e-9, "the set-point is an equilibrium: {f0}");
        let (a, dtau) = m.wave_filter.linearise(&m.vessel, &m.observer, &m.pd, omega_o, eta_star.z);
        for j in 0..24 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x0, x0);
            xp[loop_index(j)] += h;
            xm[loop_index(j)] -= h;
            let ((fp, op), (fm, om)) = (m.rhs_filtered(&held, 0.0, &xp), m.rhs_filtered(&held, 0.0, &xm));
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
    fn a_switch_starts_the_pid_at_the_active_laws_low_frequency_thrust() {
        let m = ClosedLoop::from_config(&ScenarioConfig::paper1()).expect("model");
        let eta_star = Vector3::new(10.0, 20.0, 30f64.to_radians());
        let (nu_hat, eta_hat) = (Vector3::new(0.1, -0.05, 1e-3), Vector3::new(10.4, 19.7, 0.53));
        let y_psi = 0.54;
        let r_y = Rotation::new(y_psi);
        // The active law at its low-frequency values: τ̄ = τ_dp(ν̂, η̂) + τ̄_f, with ỹ̄ ≠ 0 (a load's
        // constant innovation).
        let (tau_f, y_tilde) = (Vector3::new(-2e5, 3e4, 4e6), Vector3::new(0.3, -0.2, 0.01));
        let tau = m.pd.tau_dp(&nu_hat, &eta_hat, &eta_star, &r_y) + tau_f;
        let mut low = LowFrequency::new(0.05);
        for _ in 0..40_000 {
            low.update(&tau, &tau_f, &y_tilde, &nu_hat);
        }
        assert!(
            (low.tau() - tau).norm() < 1e-6 * tau.norm(),
            "low-frequency τ {} against τ {tau}",
            low.tau()
        );
        for ki in [m.wave_filter.ki, Vector3::new(8.53e3, 0.0, 9.83e5), Vector3::zeros()] {
            let filter = WaveFilter { ki, ..m.wave_filter };
            let h = Handover { nu_hat: &nu_hat, eta_hat: &eta_hat, y_psi_rad: y_psi, low: &low };
            let s = filter.at_switch(&m.pd, &h);
            let x = Blocks::of(&s);
            assert_eq!(
                (x.nu_hat, x.xi_1, x.xi_2),
                (nu_hat - low.nu_hat(), Vector3::zeros(), Vector3::zeros())
            );
            assert!((x.eta_hat - (eta_hat + low.y_tilde())).norm() < 1e-12, "η̂_w on the low-frequency y");
            let e = filter.thrust(&m.pd, &r_y, &eta_star, &s) - tau;
            assert!(e.norm() < 1e-9 * tau.norm(), "Ki = {ki}: τ_wf − low-frequency τ = {e}");
            // Where there is an integrator the bias holds τ̄, the model's load: −Rᵀ b̂ = τ̄.
            let carried = -r_y.body_from_ned(&x.bias);
            for i in 0..3 {
                let want = if ki[i] > 0.0 { tau[i] } else { carried[i] };
                assert!((carried[i] - want).abs() <= 1e-9 * tau.norm(), "DOF {i}: {carried}");
                assert!(ki[i] > 0.0 || x.integral[i] == 0.0, "no integrator, no integral");
            }
        }
    }

    #[test]
    fn the_low_pass_keeps_the_mean_and_takes_out_the_wave() {
        let (dt, omega) = (0.05, 0.455);
        let (amplitude, mean) = (Vector3::new(7e5, 6e5, 3e7), Vector3::new(-1e5, 2e5, 5e6));
        let mut low = LowFrequency::new(dt);
        // Each part's largest error after the start, relative to the wave's amplitude.
        let mut worst = [0f64; 3];
        for k in 0..40_000 {
            let t = k as f64 * dt;
            let wave = amplitude * libm::sin(omega * t);
            // ỹ: the same signal in units of the amplitude.
            let y = (mean + wave).component_div(&amplitude);
            low.update(&(mean + wave), &wave, &y, &y);
            if t > 1000.0 {
                let errors = [
                    (low.tau() - mean).component_div(&amplitude),
                    low.tau_f().component_div(&amplitude),
                    low.y_tilde() - mean.component_div(&amplitude),
                ];
                for (w, e) in worst.iter_mut().zip(errors) {
                    *w = w.max(e.amax());
                }
            }
        }
        // Two lags of 30 s pass 1/(1 + (ωT)²) = 1/187 of the wave, and keep the mean.
        for w in worst {
            assert!(w < 1.0 / 150.0 && w > 1.0 / 250.0, "{worst:?}");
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
