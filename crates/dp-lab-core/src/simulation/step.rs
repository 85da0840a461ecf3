//! One step of spec §14, as its five steps: hold the inputs, tune from ω̂, evaluate the outputs
//! at t_k, update the estimator with ỹ_k, integrate the paper's 18 states by RK4 (in
//! `wave_filter` mode with the wave filter's 18). Each step is a function
//! below, called in that order by [`Simulation::step`]; the floating-point operations are those
//! of the schedule, in its order.

use nalgebra::Vector3;

use crate::closed_loop::{
    FilteredState, Held, Outputs, PAPER_STATES, STATE_NAMES, State, rk4_step_ahead, rk4_step_filtered,
};
use crate::corrector::CorrectorMode;
use crate::error::SimError;
use crate::events::EventKind;
use crate::retune::{RetuneInputs, retune_target};
use crate::sample::Sample;
use crate::scenario::PsiA;
use crate::signals::first_out_of_bounds;
use crate::thrusters::Thrusts;
use crate::wave_filter::{FilterState, Handover, STATES as FILTER_STATES, WaveFilter};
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
                let mut x = FilteredState::zeros();
                x.fixed_rows_mut::<PAPER_STATES>(0).copy_from(&self.x);
                x.fixed_rows_mut::<FILTER_STATES>(PAPER_STATES).copy_from(f);
                let (k1, out) = self.model.rhs_filtered_with_wave(&held, &eta_w, &x);
                let (next, motion_end) = rk4_step_filtered(&self.model, &held, t, dt, &x, &k1);
                let filter: FilterState = next.fixed_rows::<FILTER_STATES>(PAPER_STATES).into_owned();
                (out, (next.fixed_rows::<PAPER_STATES>(0).into_owned(), Some(filter)), motion_end)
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
        self.advance(t, next, thrust, &out, sample)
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
            self.loop_ = self.model.wave_to_thrust(eta_star.z);
        }
        let mode = self.mode();
        if self.mode != Some(mode) {
            if self.mode.is_some() {
                self.push_event(EventKind::Mode(mode));
            }
            self.filter =
                (mode == CorrectorMode::WaveFilter).then(|| self.filter_at_switch(t, &segment, &delta));
            self.mode = Some(mode);
        }
        Inputs { segment, delta, eta_star, setpoint_changed, mode }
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
                self.loop_ = self.model.wave_to_thrust(y_psi);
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
        sample: Sample,
    ) -> Result<Sample, SimError> {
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
        Ok(sample)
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
