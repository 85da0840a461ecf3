//! The closed loop of spec §8: the 18 continuous states `X = (ν, η, ν̂, η̂, x_f)` and, in
//! `wave_filter` mode, the 18 of the wave-filtering observer after them (states 18–35,
//! [`super::wave_filter`]), the parameters derived from a configuration, the nonlinear right-hand
//! side and one classical RK4 step with the inputs held over it (spec §14 step 5). The paper's
//! modes integrate the paper's 18 states alone ([`rhs`](ClosedLoop::rhs), [`rk4_step`]);
//! `wave_filter` integrates all 36 ([`rhs_filtered`](ClosedLoop::rhs_filtered),
//! [`rk4_step_filtered`]). RK4 acts element by element, so the paper's states take the same
//! operations either way.
//!
//! ```text
//! M ν' = −D ν + τ + d0,  η' = R(ψ) ν                                            (1)–(2)
//! observer (5) on y = η + η_w,  τ = τ_dp(ν̂, η̂, η*) + τ_f,  x_f' = α x_f + β ỹ  (7)–(8)
//! ```

use crate::key::Key;
use nalgebra::{Matrix3, SVector, Vector3};

use super::controller::{PdGains, astatic_gain};
use super::corrector::{self, CorrectorCoeffs, CorrectorMode, CorrectorStructure};
use super::error::ConfigError;
use super::frames::Rotation;
use super::jonswap::IrregularSea;
use super::observer::ObserverGains;
use super::scenario::ScenarioConfig;
use super::thrusters::{Thrusters, Thrusts};
use super::tuning::WaveToThrust;
use super::vessel::Vessel;
use super::wave_filter::{self, Drive, FilterState, WaveFilter};
use super::waves::{WaveSegment, wave_motion};

/// The paper's states `(ν, η, ν̂, η̂, x_f)` come first.
pub const PAPER_STATES: usize = 18;

/// The paper's 18 continuous states `(ν, η, ν̂, η̂, x_f)`.
pub type State = SVector<f64, PAPER_STATES>;

/// The number of states `wave_filter` mode integrates: the paper's, then the wave filter's.
pub const FILTERED_STATES: usize = PAPER_STATES + wave_filter::STATES;

/// The 36 states of `wave_filter` mode: the paper's `(ν, η, ν̂, η̂, x_f)`, then the wave filter's
/// `(ν̂_w, η̂_w, ξ₁, ξ₂, b̂, z)`.
pub type FilteredState = SVector<f64, FILTERED_STATES>;

/// Names of the 36 states, as in the CSV header (the corrector's and the wave filter's states have
/// no CSV column).
pub const STATE_NAMES: [&str; FILTERED_STATES] = [
    "nu_u_mps",
    "nu_v_mps",
    "nu_r_radps",
    "eta_x_m",
    "eta_y_m",
    "eta_psi_rad",
    "nu_hat_u_mps",
    "nu_hat_v_mps",
    "nu_hat_r_radps",
    "eta_hat_x_m",
    "eta_hat_y_m",
    "eta_hat_psi_rad",
    "x_f_1",
    "x_f_2",
    "x_f_3",
    "x_f_4",
    "x_f_5",
    "x_f_6",
    "wf_nu_hat_u_mps",
    "wf_nu_hat_v_mps",
    "wf_nu_hat_r_radps",
    "wf_eta_hat_x_m",
    "wf_eta_hat_y_m",
    "wf_eta_hat_psi_rad",
    "wf_xi_1_x_m",
    "wf_xi_1_y_m",
    "wf_xi_1_psi_rad",
    "wf_xi_2_x_m",
    "wf_xi_2_y_m",
    "wf_xi_2_psi_rad",
    "wf_bias_x_n",
    "wf_bias_y_n",
    "wf_bias_psi_nm",
    "wf_integral_x_ms",
    "wf_integral_y_ms",
    "wf_integral_psi_rads",
];

/// What is held over one step (spec §14 steps 1–2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held<'a> {
    /// The wave segment (for an irregular sea: its peak ω_p and that frequency's phase).
    pub segment: WaveSegment,
    /// The irregular sea, or `None` for the paper's sinusoid.
    pub irregular: Option<&'a IrregularSea>,
    /// The noise sample δ.
    pub delta: Vector3<f64>,
    /// η* (ψ in rad).
    pub eta_star: Vector3<f64>,
    /// The corrector mode.
    pub mode: CorrectorMode,
    /// K_Δ(ψ*), borrowed: a step's four evaluations read it where it is kept.
    pub k_delta: &'a Matrix3<f64>,
    /// β, μ, borrowed as K_Δ.
    pub coeffs: &'a CorrectorCoeffs,
    /// The lagged thrusts held over the step (`limited` with a time constant), else `None`: the
    /// thrusts follow τ within the step.
    pub thrust: Option<Thrusts>,
    /// A live switch to `wave_filter` being eased in, else `None`.
    pub blend: Option<Blend>,
}

/// The first periods after a live switch to `wave_filter` ([`BLEND_PERIODS`](crate::simulation::BLEND_PERIODS)):
/// the old law keeps running and `τ = (1 − s) τ_old + s τ_wf`, s held over each step. Cut within
/// one step, the old law's wave-frequency thrust (2.8 MN in paper1's astatic surge) would leave
/// the vessel with the velocity it gave it (1.1 m/s), a drift the filter's PID then pulls back:
/// the low-frequency τ of the first wave period after an astatic switch was 3.5 times the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blend {
    /// The law being eased out (its states are the paper's, integrated in every mode).
    pub from: CorrectorMode,
    /// s, the wave filter's share of τ over this step, in (0, 1).
    pub weight: f64,
}

/// Outputs of the loop at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// η_w incl. noise.
    pub eta_w: Vector3<f64>,
    /// y.
    pub y: Vector3<f64>,
    /// ỹ.
    pub y_tilde: Vector3<f64>,
    /// τ_f.
    pub tau_f: Vector3<f64>,
    /// τ, as commanded by the law (7).
    pub tau: Vector3<f64>,
    /// The thrusts u1…u6 \[N\]: the allocated demand (`ideal`) or the achieved, clipped thrust
    /// (`limited`).
    pub u: Thrusts,
    /// The thrusters' command: the allocation of τ, clipped in `limited` (the lag's input).
    pub demand: Thrusts,
}

/// The parameters of the closed loop, in SI units (ψ in rad), derived from a configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop {
    /// Vessel model (1).
    pub vessel: Vessel,
    /// Observer gains (5).
    pub observer: ObserverGains,
    /// PD gains (7).
    pub pd: PdGains,
    /// α, γ (33).
    pub structure: CorrectorStructure,
    /// Constant load d0.
    pub load: Vector3<f64>,
    /// Wave amplitudes (m, m, rad).
    pub amplitude: Vector3<f64>,
    /// The thrusters: allocation, and in `limited` the τ the vessel actually receives.
    pub thrusters: Thrusters,
    /// The wave-filtering observer's own parameters (λ, T_b, K3, Ki).
    pub wave_filter: WaveFilter,
}

impl ClosedLoop {
    /// From a validated configuration.
    pub fn from_config(c: &ScenarioConfig) -> Result<Self, ConfigError> {
        // Every field read here is compared in `same_parameters`.
        let m = Matrix3::from_fn(|i, j| c.vessel.mass[i][j]);
        let d = Matrix3::from_fn(|i, j| c.vessel.damping[i][j]);
        let vessel = Vessel::new(m, d)
            .ok_or_else(|| ConfigError::invalid(Key::VesselMass, "must be invertible", c.vessel.mass))?;
        let a = c.wave.amplitude;
        Ok(Self {
            vessel,
            observer: ObserverGains::from_diagonals(c.observer.k1, c.observer.k2),
            pd: PdGains {
                kd: Matrix3::from_fn(|i, j| c.controller.kd[i][j]),
                kp: Matrix3::from_fn(|i, j| c.controller.kp[i][j]),
            },
            structure: CorrectorStructure::new(c.corrector.alpha, c.corrector.gamma),
            load: Vector3::from(c.load.d0),
            amplitude: Vector3::new(a[0], a[1], a[2].to_radians()),
            thrusters: Thrusters::from_config(&c.thrusters)?,
            wave_filter: WaveFilter {
                lambda: c.observer.lambda,
                bias_time_s: c.observer.bias_time_s,
                k3: Vector3::from(c.observer.k3),
                ki: Vector3::from(c.controller.ki),
                fixed_omega_o_rad_s: (c.corrector.wave_filter_omega_rad_s > 0.0)
                    .then_some(c.corrector.wave_filter_omega_rad_s),
            },
        })
    }

    /// Whether `a` and `b` give the same closed loop: the parameters [`ClosedLoop::from_config`]
    /// reads are equal (then a change of the other keys keeps the loop, and its thrusters' state).
    pub fn same_parameters(a: &ScenarioConfig, b: &ScenarioConfig) -> bool {
        a.vessel.mass == b.vessel.mass
            && a.vessel.damping == b.vessel.damping
            && a.observer.k1 == b.observer.k1
            && a.observer.k2 == b.observer.k2
            && a.observer.lambda == b.observer.lambda
            && a.observer.bias_time_s == b.observer.bias_time_s
            && a.observer.k3 == b.observer.k3
            && a.controller.kd == b.controller.kd
            && a.controller.kp == b.controller.kp
            && a.controller.ki == b.controller.ki
            && a.corrector.alpha == b.corrector.alpha
            && a.corrector.gamma == b.corrector.gamma
            && a.corrector.wave_filter_omega_rad_s == b.corrector.wave_filter_omega_rad_s
            && a.load.d0 == b.load.d0
            && a.wave.amplitude == b.wave.amplitude
            && a.thrusters == b.thrusters
    }

    /// The nonlinear right-hand side of spec §8 and its outputs at time t, in the paper's modes
    /// (in `wave_filter` mode without the filter's states τ is τ_dp alone: see
    /// [`ClosedLoop::rhs_filtered`]).
    pub fn rhs(&self, held: &Held<'_>, t_s: f64, x: &State) -> (State, Outputs) {
        self.evaluate::<true>(held, &self.wave_at(held, t_s), x)
    }

    /// [`ClosedLoop::rhs`] for a given η_w (the noise included), which the step may already have.
    pub(crate) fn rhs_with_wave(&self, held: &Held<'_>, eta_w: &Vector3<f64>, x: &State) -> (State, Outputs) {
        self.evaluate::<true>(held, eta_w, x)
    }

    /// [`ClosedLoop::rhs_filtered`] for a given η_w.
    pub(crate) fn rhs_filtered_with_wave(
        &self,
        held: &Held<'_>,
        eta_w: &Vector3<f64>,
        x: &FilteredState,
    ) -> (FilteredState, Outputs) {
        self.evaluate_filtered::<true>(held, eta_w, x)
    }

    /// The right-hand side of the 36 states of `wave_filter` mode and its outputs at time t.
    pub fn rhs_filtered(&self, held: &Held<'_>, t_s: f64, x: &FilteredState) -> (FilteredState, Outputs) {
        self.evaluate_filtered::<true>(held, &self.wave_at(held, t_s), x)
    }

    /// η_w at time t, the noise sample included.
    fn wave_at(&self, held: &Held<'_>, t_s: f64) -> Vector3<f64> {
        wave_motion(&self.amplitude, &held.segment, held.irregular, t_s) + held.delta
    }

    /// The paper's right-hand side for a given η_w. Without `OUTPUTS` (the RK4 stages after the
    /// first, whose outputs are not logged) the `ideal` thrusters' allocation, which does not
    /// change the derivative, is skipped and `u`, `demand` are zero; the derivative is the same bits.
    ///
    /// This and the small functions of a stage are inlined natively and in the compute module
    /// (feature `inline-stages`; their calls and copies were a tenth of a step's instructions),
    /// not in the page's module, whose size is budgeted.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    fn evaluate<const OUTPUTS: bool>(
        &self,
        held: &Held<'_>,
        eta_w: &Vector3<f64>,
        x: &State,
    ) -> (State, Outputs) {
        let now = self.instant::<OUTPUTS>(held, eta_w, x, None);
        (self.paper_derivative(held, x, &now), now.outputs)
    }

    /// As [`ClosedLoop::evaluate`] with the wave filter's states, whose τ_wf is the thrust.
    fn evaluate_filtered<const OUTPUTS: bool>(
        &self,
        held: &Held<'_>,
        eta_w: &Vector3<f64>,
        x: &FilteredState,
    ) -> (FilteredState, Outputs) {
        let (paper, filter) = split_filtered(x);
        let now = self.instant::<OUTPUTS>(held, eta_w, &paper, Some(&filter));
        let drive = Drive {
            r_y: &now.r_y,
            omega_o_rad_s: self.wave_filter.omega_o(held.coeffs.omega_rad_s),
            tau_applied: now.tau_applied,
            y: now.outputs.y,
            eta_star: held.eta_star,
        };
        let paper_dot = self.paper_derivative(held, &paper, &now);
        let filter_dot = self.wave_filter.derivative(&self.vessel, &self.observer, &drive, &filter);
        let dx = join_filtered(&paper_dot, &filter_dot);
        (dx, now.outputs)
    }

    /// The measurement, the law's τ (τ_wf in `wave_filter` mode when the filter's states are
    /// given, else `τ_dp + τ_f`) and what the thrusters give the vessel, at one instant.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    fn instant<const OUTPUTS: bool>(
        &self,
        held: &Held<'_>,
        eta_w: &Vector3<f64>,
        x: &State,
        filter: Option<&FilterState>,
    ) -> Instant {
        let nu_hat = x.fixed_rows::<3>(6).into_owned();
        let eta_hat = x.fixed_rows::<3>(9).into_owned();
        let x_f = x.fixed_rows::<6>(12).into_owned();
        let eta_w = *eta_w;
        let y = x.fixed_rows::<3>(3) + eta_w;
        let y_tilde = y - eta_hat;
        let r_y = Rotation::new(y.z);
        let tau_dp = self.pd.tau_dp(&nu_hat, &eta_hat, &held.eta_star, &r_y);
        let tau_f = corrector::output(held.mode, &self.structure, held.coeffs, held.k_delta, &x_f, &y_tilde);
        let (tau, tau_f) = match filter {
            Some(f) if held.mode == CorrectorMode::WaveFilter => {
                let tau_wf = self.wave_filter.thrust(&self.pd, &r_y, &held.eta_star, f);
                match &held.blend {
                    None => (tau_wf, tau_f),
                    Some(b) => self.blended(b, held, (&tau_dp, &tau_wf), &x_f, &y_tilde),
                }
            }
            _ => (tau_dp + tau_f, tau_f),
        };
        // The vessel and the observer get what the thrusters give: τ itself in `ideal`, T u with
        // each thrust clipped in `limited` (the same τ for both, so it still cancels in spec §2).
        // The command is needed for the logged outputs, and for the τ of `limited` thrusters
        // that follow it within the step; otherwise (RK4 stages 2–4) it is skipped.
        // With a failed thruster `ideal` too gives T u (the rest may not produce τ).
        let passes_tau = self.thrusters.passes_tau();
        let follows_command = held.thrust.is_none() && !passes_tau;
        let demand = if OUTPUTS || follows_command { self.demand(&tau) } else { Thrusts::zeros() };
        let (u, tau_applied) = match held.thrust {
            Some(u) => (u, self.thrusters.tau_of(&u)),
            None if passes_tau => (demand, tau),
            None => (demand, self.thrusters.tau_of(&demand)),
        };
        Instant { r_y, tau_applied, outputs: Outputs { eta_w, y, y_tilde, tau_f, tau, u, demand } }
    }

    /// `(τ, τ_f)` of a [`Blend`]: the old law's `τ_dp + τ_f` eased out, τ_wf in (out of line).
    #[inline(never)]
    fn blended(
        &self,
        b: &Blend,
        held: &Held<'_>,
        (tau_dp, tau_wf): (&Vector3<f64>, &Vector3<f64>),
        x_f: &SVector<f64, 6>,
        y_tilde: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let old = corrector::output(b.from, &self.structure, held.coeffs, held.k_delta, x_f, y_tilde);
        let s = b.weight;
        ((tau_dp + old) * (1.0 - s) + tau_wf * s, old * (1.0 - s))
    }

    /// The derivative of the paper's 18 states at an instant.
    #[cfg_attr(any(not(target_arch = "wasm32"), feature = "inline-stages"), inline(always))]
    fn paper_derivative(&self, held: &Held<'_>, x: &State, now: &Instant) -> State {
        let nu = x.fixed_rows::<3>(0).into_owned();
        let nu_hat = x.fixed_rows::<3>(6).into_owned();
        let x_f = x.fixed_rows::<6>(12).into_owned();
        let (tau_applied, y_tilde) = (&now.tau_applied, &now.outputs.y_tilde);
        let mut dx = State::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&self.vessel.acceleration(&nu, tau_applied, &self.load));
        dx.fixed_rows_mut::<3>(3).copy_from(&Vessel::kinematics(x[5], &nu));
        let (nu_hat_dot, eta_hat_dot) =
            self.observer.derivatives(&self.vessel, &nu_hat, &now.r_y, tau_applied, y_tilde);
        dx.fixed_rows_mut::<3>(6).copy_from(&nu_hat_dot);
        dx.fixed_rows_mut::<3>(9).copy_from(&eta_hat_dot);
        dx.fixed_rows_mut::<6>(12).copy_from(&corrector::state_derivative(
            &self.structure,
            held.coeffs,
            &x_f,
            y_tilde,
        ));
        dx
    }

    /// The thrusters' command for τ: its allocation, clipped in `limited`.
    fn demand(&self, tau: &Vector3<f64>) -> Thrusts {
        self.thrusters.achieve(&self.thrusters.allocate(tau))
    }

    /// K_Δ(ψ*) (14).
    pub fn k_delta(&self, psi_star_rad: f64) -> Matrix3<f64> {
        astatic_gain(&self.vessel, &self.observer, &self.pd, psi_star_rad)
    }

    /// The loop P(s) linearised at ψ_a.
    pub fn wave_to_thrust(&self, psi_a_rad: f64) -> WaveToThrust {
        WaveToThrust::new(&self.vessel, &self.observer, &self.pd, psi_a_rad)
    }
}

/// What the loop computes at one instant before the derivatives: R(y₃), the thrust the vessel
/// receives and the logged outputs.
struct Instant {
    r_y: Rotation,
    tau_applied: Vector3<f64>,
    outputs: Outputs,
}

/// The paper's and the wave filter's states of the 36, copied through arrays (nalgebra's
/// `fixed_rows::<18>(…).into_owned()` took 180 instructions, out of line, eight times a step).
pub(crate) fn split_filtered(x: &FilteredState) -> (State, FilterState) {
    let paper: [f64; PAPER_STATES] = std::array::from_fn(|i| x[i]);
    let filter: [f64; wave_filter::STATES] = std::array::from_fn(|i| x[PAPER_STATES + i]);
    (State::from(paper), FilterState::from(filter))
}

/// The 36 states from the paper's and the wave filter's (see [`split_filtered`]).
pub(crate) fn join_filtered(paper: &State, filter: &FilterState) -> FilteredState {
    let x: [f64; FILTERED_STATES] =
        std::array::from_fn(|i| if i < PAPER_STATES { paper[i] } else { filter[i - PAPER_STATES] });
    FilteredState::from(x)
}

/// One classical RK4 step of the paper's states, of length `dt` from `(t, x)` with the held
/// inputs; `k1` is the first stage, already evaluated for the step's logged outputs (spec §14
/// step 3).
pub fn rk4_step(model: &ClosedLoop, held: &Held<'_>, t_s: f64, dt_s: f64, x: &State, k1: &State) -> State {
    rk4_step_ahead(model, held, t_s, dt_s, x, k1).0
}

/// [`rk4_step`], with the wave motion (without noise) at `t + dt` that its last stage used.
pub(crate) fn rk4_step_ahead(
    model: &ClosedLoop,
    held: &Held<'_>,
    t_s: f64,
    dt_s: f64,
    x: &State,
    k1: &State,
) -> (State, Vector3<f64>) {
    rk4(model, held, t_s, dt_s, x, k1, |eta_w, x| model.evaluate::<false>(held, eta_w, x).0)
}

/// As [`rk4_step`] for the 36 states of `wave_filter` mode, with the wave motion (without noise)
/// at `t + dt` that its last stage used.
pub fn rk4_step_filtered(
    model: &ClosedLoop,
    held: &Held<'_>,
    t_s: f64,
    dt_s: f64,
    x: &FilteredState,
    k1: &FilteredState,
) -> (FilteredState, Vector3<f64>) {
    rk4(model, held, t_s, dt_s, x, k1, |eta_w, x| model.evaluate_filtered::<false>(held, eta_w, x).0)
}

/// Classical RK4 of `N` states with the derivative `f(η_w, x)`; also the wave motion at `t + dt`.
fn rk4<const N: usize>(
    model: &ClosedLoop,
    held: &Held<'_>,
    t_s: f64,
    dt_s: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    f: impl Fn(&Vector3<f64>, &SVector<f64, N>) -> SVector<f64, N>,
) -> (SVector<f64, N>, Vector3<f64>) {
    let h2 = 0.5 * dt_s;
    // Stages 2 and 3 are at the same time: one η_w for both (an irregular sea's sum of sines is
    // most of its step).
    let wave_mid = model.wave_at(held, t_s + h2);
    let k2 = f(&wave_mid, &(x + k1 * h2));
    let k3 = f(&wave_mid, &(x + k2 * h2));
    let motion_end = wave_motion(&model.amplitude, &held.segment, held.irregular, t_s + dt_s);
    let k4 = f(&(motion_end + held.delta), &(x + k3 * dt_s));
    (x + (k1 + (k2 + k3) * 2.0 + k4) * (dt_s / 6.0), motion_end)
}

#[cfg(test)]
mod tests {
    use super::ClosedLoop;
    use crate::scenario::ScenarioConfig;

    /// One edit of every key `from_config` reads, and of keys it does not: `same_parameters` says
    /// "same" exactly when the rebuilt loop is equal, so a kept loop is never a stale one.
    #[test]
    fn the_loop_is_kept_exactly_when_its_parameters_are_the_same() {
        let base = ScenarioConfig::paper1();
        let edits = [
            ("vessel.mass", "[[5.4e6, 0, 0], [0, 7.5e6, 0], [0, 0, 3.5e9]]"),
            ("vessel.damping", "[[6e4, 0, 0], [0, 2.3e5, 0], [0, 0, 3e8]]"),
            ("observer.k1", "0.2,0.2,0.02"),
            ("observer.k2", "1.2,1.2,1.2"),
            ("observer.lambda", "0.2"),
            ("observer.bias_time_s", "500"),
            ("observer.k3", "0.02,0.02,0.002"),
            ("controller.ki", "1,1,1"),
            ("load.d0", "1e5,0,0"),
            ("wave.amplitude", "2,1,1"),
            ("thrusters.model", "limited"),
            ("corrector.wave_filter_omega_rad_s", "0.5"),
            ("wave.noise", "0.3"),
            ("wave.omega", "0.3"),
            ("seed", "9"),
            ("corrector.mode", "dynamical"),
            ("t_end", "50"),
        ];
        let mut kept = 0;
        for (key, value) in edits {
            let next = base.with_set(key, value).unwrap_or_else(|e| panic!("{key}={value}: {e}"));
            let equal = ClosedLoop::from_config(&base).ok() == ClosedLoop::from_config(&next).ok();
            assert_eq!(ClosedLoop::same_parameters(&base, &next), equal, "{key}={value}");
            kept += usize::from(equal);
        }
        assert_eq!(kept, 5, "the keys the loop is not made of keep it");
    }
}
