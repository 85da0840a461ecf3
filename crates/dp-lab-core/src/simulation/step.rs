//! One step of spec §14, as its five steps: hold the inputs, tune from ω̂, evaluate the outputs
//! at t_k, update the estimator with ỹ_k, integrate the paper's 18 states by RK4 (in
//! `wave_filter` mode with the wave filter's 18). Each step is a function
//! below, called in that order by [`Simulation::step`]; the floating-point operations are those
//! of the schedule, in its order.

use nalgebra::Vector3;

use crate::closed_loop::{
    Blend, Held, Outputs, STATE_NAMES, State, join_filtered, rk4_step_ahead, rk4_step_filtered,
    split_filtered,
};
use crate::corrector::CorrectorMode;
use crate::error::SimError;
use crate::events::EventKind;
use crate::retune::{RetuneInputs, retune_target};
use crate::sample::Sample;
use crate::scenario::PsiA;
use crate::signals::first_out_of_bounds;
use crate::thrusters::Thrusts;
use crate::wave_filter::{FilterState, Handover, WaveFilter};
use crate::waves::{WaveSegment, wave_motion};

use super::{Simulation, setpoint_at};

/// The sinusoid's wave motion (without noise) that the last RK4 stage of a step evaluated at
/// `t + dt`. It is the next step's at t_k when t_k has the same bits (`base_t + k·dt` is not
/// always `t_{k−1} + dt`: two thirds of paper1's steps) and the segment and amplitudes are the
/// same: one sine of three a step. An irregular sea is not kept (its realisation may be rebuilt
/// for the same peak).
#[derive(Debug, Clone, Copy)]
pub(super) struct WaveAhead {
    t_s: f64,
    segment: WaveSegment,
    amplitude: Vector3<f64>,
    motion: Vector3<f64>,
}

/// The inputs held over [t_k, t_k+1) (spec §14 step 1).
#[derive(Debug, Clone, Copy)]
struct Inputs {
    segment: WaveSegment,
    /// The measurement noise δ.
    delta: Vector3<f64>,
    eta_star: Vector3<f64>,
    setpoint_changed: bool,
    mode: CorrectorMode,
    blend: Option<Blend>,
}

/// How long a live switch to `wave_filter` eases the old law out, in periods of the filter's ω_o.
/// Measured on paper1 under a load of (2e5 N, −1.5e5 N, 8e6 N·m) switched from astatic at 300 s
/// (tests/native/wave_filter.rs), the low-frequency τ of each wave period after the switch: cut
/// in one step, 3.5 times the surge load in the first period; eased over one period of ω_o, a
/// third of the load away from it at worst; over two, 0.16; over three, 0.07 (the old law holds
/// the vessel that much longer, and the sea's ω is not known better than ω_o).
pub const BLEND_PERIODS: f64 = 2.0;

/// A live switch to `wave_filter` being eased in ([`Blend`]): from the law `from`, over `steps`
/// steps ([`BLEND_PERIODS`] of the filter's ω_o; 0 until step 2 has tuned it) from step `first`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Easing {
    pub(super) from: CorrectorMode,
    pub(super) first: u64,
    pub(super) steps: u64,
}

impl Easing {
    /// The blend of step `k`, or `None` once the filter has all of τ. s rises as a raised cosine
    /// from 0 to 1 (no kink in τ at either end), held over each step at its middle.
    fn at(&self, k: u64) -> Option<Blend> {
        let done = k.checked_sub(self.first)?;
        (done < self.steps).then(|| {
            let r = (done as f64 + 0.5) / self.steps as f64;
            Blend { from: self.from, weight: 0.5 * (1.0 - libm::cos(std::f64::consts::PI * r)) }
        })
    }
}

impl Simulation {
    /// One step of spec §14. After a divergence every call returns the same error.
    pub fn step(&mut self) -> Result<Sample, SimError> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        let t = self.time();
        let dt = self.config.dt;
        // 1. Inputs held over [t_k, t_k+1).
        let inputs = self.hold_inputs(t);
        self.hold_failures(t);
        // 2. Tune from ω̂ before this step's estimator update.
        let omega_hat = self.tune_from_estimate(&inputs, t);
        let inputs = Inputs { blend: self.blend_now(), ..inputs };
        let thrust = self.lagged_thrust(dt);
        let held = Held {
            segment: inputs.segment,
            irregular: self.waves.irregular(),
            delta: inputs.delta,
            eta_star: inputs.eta_star,
            mode: inputs.mode,
            k_delta: &self.k_delta,
            coeffs: &self.coeffs,
            thrust,
            blend: inputs.blend,
        };
        // 3. Outputs at t_k (the first RK4 stage evaluates exactly these), and 5. the classical
        // RK4 of the states with the held inputs. RK4 reads neither the estimator nor the log, so
        // it runs here, beside the first stage it continues, and its result is dropped if the
        // outputs are out of bounds: the states, the estimator and the log are then as they were.
        let eta_w = self.wave_motion_at(t, &inputs.segment) + inputs.delta;
        let (out, next, motion_end) = match &self.filter {
            None => {
                let (k1, out) = self.model.rhs_with_wave(&held, &eta_w, &self.x);
                let (next, motion_end) = rk4_step_ahead(&self.model, &held, t, dt, &self.x, &k1);
                (out, (next, None), motion_end)
            }
            Some(f) => {
                let x = join_filtered(&self.x, f);
                let (k1, out) = self.model.rhs_filtered_with_wave(&held, &eta_w, &x);
                let (next, motion_end) = rk4_step_filtered(&self.model, &held, t, dt, &x, &k1);
                let (next, filter) = split_filtered(&next);
                (out, (next, Some(filter)), motion_end)
            }
        };
        self.wave_ahead = self.waves.irregular().is_none().then_some(WaveAhead {
            t_s: t + dt,
            segment: inputs.segment,
            amplitude: self.model.amplitude,
            motion: motion_end,
        });
        let sample = self.sample_at(t, &inputs, omega_hat, &out);
        if let Some(e) = self.out_of_bounds(&sample) {
            return Err(self.fail(e));
        }
        // 4. Estimator update with ỹ_k.
        self.estimator.update(&out.y_tilde);
        // The sample is built in the return value and copied once, into the history.
        self.advance(t, next, thrust, &out, &sample)?;
        Ok(sample)
    }

    /// The wave motion without noise at t_k for the held segment: the last step's end when it is
    /// the same bits ([`WaveAhead`]), else evaluated.
    fn wave_motion_at(&self, t: f64, segment: &WaveSegment) -> Vector3<f64> {
        let irregular = self.waves.irregular();
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        match &self.wave_ahead {
            Some(a)
                if irregular.is_none()
                    && same(a.t_s, t)
                    && same(a.segment.omega_rad_s, segment.omega_rad_s)
                    && same(a.segment.phase_rad, segment.phase_rad)
                    && a.amplitude.iter().zip(self.model.amplitude.iter()).all(|(x, y)| same(*x, *y)) =>
            {
                a.motion
            }
            _ => wave_motion(&self.model.amplitude, segment, irregular, t),
        }
    }

    /// Step 1: the wave segment and noise of this step, η* (with K_Δ(ψ*) and P(s) when it
    /// changes) and the corrector mode; a change of ω, η* or mode is an event.
    fn hold_inputs(&mut self, t: f64) -> Inputs {
        let (segment, omega_changed) = self.waves.hold(t);
        if omega_changed {
            self.push_event(EventKind::Omega(segment.omega_rad_s));
        }
        self.noise.hold(self.step);
        let delta = self.noise.sample(self.config.wave.noise, &self.model.amplitude);
        let eta_star = setpoint_at(&self.config, t);
        let setpoint_changed = self.eta_star != Some(eta_star);
        if setpoint_changed {
            if self.eta_star.is_some_and(|old| old != eta_star) {
                self.push_event(EventKind::Setpoint(eta_star));
            }
            self.eta_star = Some(eta_star);
            self.k_delta = self.model.k_delta(eta_star.z);
            self.wave_to_thrust = self.model.wave_to_thrust(eta_star.z);
        }
        let mode = self.mode();
        if self.mode != Some(mode) {
            if self.mode.is_some() {
                self.push_event(EventKind::Mode(mode));
            }
            self.filter =
                (mode == CorrectorMode::WaveFilter).then(|| self.filter_at_switch(t, &segment, &delta));
            // A live switch to the filter eases the old law out (`wave_filter` only: the paper's
            // laws share the observer and switch as the paper does).
            self.easing = self
                .mode
                .filter(|m| mode == CorrectorMode::WaveFilter && *m != CorrectorMode::WaveFilter)
                .map(|from| Easing { from, first: self.step, steps: 0 });
            self.mode = Some(mode);
        }
        Inputs { segment, delta, eta_star, setpoint_changed, mode, blend: None }
    }

    /// The blend of this step ([`Easing`]), after step 2's tuning: a new easing lasts
    /// [`BLEND_PERIODS`] of the filter's ω_o as just tuned (the estimate ω̂ under the policy, not
    /// the tuning the astatic law left).
    fn blend_now(&mut self) -> Option<Blend> {
        let easing = self.easing.as_mut()?;
        if easing.steps == 0 {
            let omega_o = self.model.wave_filter.omega_o(self.coeffs.omega_rad_s);
            let steps = (BLEND_PERIODS * std::f64::consts::TAU / omega_o / self.config.dt).round();
            easing.steps = if steps.is_finite() { steps.clamp(1.0, 1e9) as u64 } else { 1 };
        }
        let blend = easing.at(self.step);
        if blend.is_none() {
            self.easing = None;
            return None;
        }
        blend
    }

    /// The wave filter's states as it takes over at t_k: at rest on the observer's estimate at
    /// the start of a run, else from the running observer and the active law's low-frequency
    /// parts ([`WaveFilter::at_switch`]).
    fn filter_at_switch(&self, t: f64, segment: &WaveSegment, delta: &Vector3<f64>) -> FilterState {
        let nu_hat = self.x.fixed_rows::<3>(6).into_owned();
        let eta_hat = self.x.fixed_rows::<3>(9).into_owned();
        if self.mode.is_none() {
            return WaveFilter::at_rest(&eta_hat);
        }
        let y_psi =
            self.x[5] + wave_motion(&self.model.amplitude, segment, self.waves.irregular(), t).z + delta.z;
        let handover =
            Handover { nu_hat: &nu_hat, eta_hat: &eta_hat, y_psi_rad: y_psi, low: &self.low_frequency };
        self.model.wave_filter.at_switch(&self.model.pd, &handover)
    }

    /// Step 2: re-tunes the corrector if the policy of spec §10 says so, from ω̂ before this
    /// step's estimator update (with ψ_a measured, P(s) at the measured heading); returns that ω̂.
    fn tune_from_estimate(&mut self, inputs: &Inputs, t: f64) -> f64 {
        let omega_hat = self.estimator.omega_hat_rad_s();
        let retune = RetuneInputs {
            mode: inputs.mode,
            omega_hat_rad_s: omega_hat,
            omega_true_rad_s: inputs.segment.omega_rad_s,
            tuned_rad_s: self.coeffs.omega_rad_s,
            changed: inputs.setpoint_changed || std::mem::take(&mut self.force_retune),
        };
        if let Some(w) = retune_target(&self.config.corrector, &retune) {
            if self.config.corrector.psi_a == PsiA::Measured {
                let y_psi = self.x[5]
                    + wave_motion(&self.model.amplitude, &inputs.segment, self.waves.irregular(), t).z
                    + inputs.delta.z;
                self.wave_to_thrust = self.model.wave_to_thrust(y_psi);
            }
            // A failure keeps the last good tuning; it is counted and reported by `tune`.
            let _ = self.tune(w);
        }
        omega_hat
    }

    /// Step 3: the logged outputs at t_k.
    fn sample_at(&self, t: f64, inputs: &Inputs, omega_hat: f64, out: &Outputs) -> Sample {
        let x = &self.x;
        Sample {
            t,
            nu: x.fixed_rows::<3>(0).into_owned(),
            eta: x.fixed_rows::<3>(3).into_owned(),
            nu_hat: x.fixed_rows::<3>(6).into_owned(),
            eta_hat: x.fixed_rows::<3>(9).into_owned(),
            tau: out.tau,
            tau_f: out.tau_f,
            y: out.y,
            y_tilde: out.y_tilde,
            eta_w: out.eta_w,
            eta_star: inputs.eta_star,
            w_true: inputs.segment.omega_rad_s,
            omega_hat,
            w_tuned: self.coeffs.omega_rad_s,
            mode: inputs.mode,
            wave_phase: inputs.segment.phase_at(t),
            u: out.u,
        }
    }

    /// Step 3's guard: the first logged signal beyond its bound (spec §15) or not finite.
    fn out_of_bounds(&self, sample: &Sample) -> Option<SimError> {
        let (signal, value) = first_out_of_bounds(sample)?;
        let (t, step) = (sample.t, self.step);
        Some(if value.is_finite() {
            SimError::OutOfBounds { t, step, quantity: signal.name, value, bound: signal.bound }
        } else {
            SimError::NonFinite { t, step, quantity: signal.name }
        })
    }

    /// Step 5's end: takes the integrated state if it is finite, keeps the thrusts for the lag,
    /// and logs the sample.
    fn advance(
        &mut self,
        t: f64,
        (next, filter): (State, Option<FilterState>),
        thrust: Option<Thrusts>,
        out: &Outputs,
        sample: &Sample,
    ) -> Result<(), SimError> {
        // x · 0 is ±0 for a finite x and NaN otherwise: one branch-free sum says whether every
        // state is finite; only when one is not is the first one looked for.
        let finite = |v: &[f64]| v.iter().fold(0.0, |acc, x| acc + x * 0.0) == 0.0;
        let all_finite = finite(next.as_slice()) && filter.as_ref().is_none_or(|f| finite(f.as_slice()));
        let bad = if all_finite {
            None
        } else {
            next.iter().chain(filter.iter().flatten()).position(|v| !v.is_finite())
        };
        if let Some(i) = bad {
            let e = SimError::NonFinite { t: t + self.config.dt, step: self.step, quantity: STATE_NAMES[i] };
            return Err(self.fail(e));
        }
        self.low_frequency.update(&out.tau, &out.tau_f, &out.y_tilde, &sample.nu_hat);
        self.x = next;
        self.filter = filter;
        self.thrust_lag = thrust;
        self.last_demand = Some(out.demand);
        self.step += 1;
        self.history.push(sample);
        Ok(())
    }

    /// The thrusts of this step through the first-order lag (see [`crate::thrusters`]), or `None`
    /// without one: the last step's command c through `u + (1 − e^{−dt/T})(c − u)`; idle at t = 0,
    /// and, if the lag was switched on during the run, starting from the thrust being given.
    fn lagged_thrust(&self, dt: f64) -> Option<Thrusts> {
        let a = self.model.thrusters.lag_gain(dt)?;
        Some(match (self.thrust_lag, self.last_demand) {
            (Some(u), Some(c)) => u + (c - u) * a,
            (None, Some(c)) => c,
            (_, None) => Thrusts::zeros(),
        })
    }

    fn fail(&mut self, e: SimError) -> SimError {
        self.error = Some(e.clone());
        e
    }

    /// Steps until the end of a headless run ([`ScenarioConfig::steps`](crate::scenario::ScenarioConfig::steps)), calling `each` with every
    /// sample.
    pub fn run(&mut self, mut each: impl FnMut(&Sample)) -> Result<(), SimError> {
        let n = self.config.steps();
        while self.step < n {
            let s = self.step()?;
            each(&s);
        }
        Ok(())
    }
}
