//! The stepper: the closed loop of spec §8 advanced in fixed time by the schedule of spec §14.
//!
//! [`Simulation`] owns the 18 continuous states, the estimator, the waves and the tuned corrector.
//! Every parameter can be changed between two steps with typed [`Edit`]s ([`Simulation::edit`];
//! text through [`Simulation::set`]); an invalid change is refused with
//! the field and the rule, and the run keeps its last valid setting. A step allocates nothing (the
//! history and the event rings are pre-sized).

use nalgebra::{Matrix3, Vector3};

use super::closed_loop::{ClosedLoop, Held, STATE_NAMES, State, rk4_step};
use super::corrector::{CorrectorCoeffs, CorrectorMode};
use super::edit::{self, Edit, Key};
use super::error::{ConfigError, SimError, TuningError};
use super::estimator::{EstimatorSettings, FrequencyEstimator};
use super::events::{Event, EventKind, EventLog};
use super::fit::{BandStd, WaveFit};
use super::history::History;
use super::retune::{RetuneInputs, retune_target};
use super::sample::Sample;
use super::scenario::{ModeSetting, PsiA, RetunePolicy, ScenarioConfig, multiple_of};
use super::schedule::Schedule;
use super::signals::first_out_of_bounds;
use super::thrusters::Thrusts;
use super::tuning::{WaveToThrust, tune_at};
use super::waves::{Noise, Waves, wave_motion};

/// Counters of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Successful tunings (β, μ recomputed), the initial one included.
    pub retunes: u64,
    /// Failed tunings (the last good one kept).
    pub tuning_failures: u64,
    /// The last tuning error, cleared by the next success.
    pub last_tuning_error: Option<TuningError>,
}

/// The wave-frequency thrust amplitude of the last few wave periods, or why there is none yet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WaveThrust {
    /// Fitted over a window with no event inside it \[N, N, N·m\].
    Fitted(Vector3<f64>),
    /// An event (a mode switch, a new set-point or sea, an edit) happened less than the window
    /// ago: its transient is not the wave's response, so the fit waits until `ready_at_s`.
    Settling {
        /// When a whole window will have passed since the event \[s\].
        ready_at_s: f64,
    },
}

/// A running closed loop.
#[derive(Debug, Clone)]
pub struct Simulation {
    config: ScenarioConfig,
    model: ClosedLoop,
    modes: Schedule<CorrectorMode>,
    x: State,
    step: u64,
    /// `t_k = base_t + (k − base_step)·dt`: time stays exact on the grid after a change of dt.
    base_t: f64,
    base_step: u64,
    waves: Waves,
    noise: Noise,
    estimator: FrequencyEstimator,
    eta_star: Option<Vector3<f64>>,
    mode: Option<CorrectorMode>,
    k_delta: Matrix3<f64>,
    loop_: WaveToThrust,
    coeffs: CorrectorCoeffs,
    force_retune: bool,
    stats: Stats,
    history: History,
    events: EventLog,
    error: Option<SimError>,
    /// The lagged thrusts of the last step (`limited` with a time constant), and the thrusters'
    /// command of the last step (the lag's input).
    thrust_lag: Option<Thrusts>,
    last_demand: Option<Thrusts>,
}

/// Default history length: 65 536 samples (54 min at dt = 0.05 s, about 23 MB).
pub const DEFAULT_HISTORY: usize = 1 << 16;

impl Simulation {
    /// A run at t = 0 with the initial state of spec §13 and the default history length.
    pub fn new(config: ScenarioConfig) -> Result<Self, ConfigError> {
        Self::with_history(config, DEFAULT_HISTORY)
    }

    /// As [`Simulation::new`], keeping at most `capacity` samples of history. This is the complete
    /// check of a configuration: validation, then the model and the initial tuning.
    pub fn with_history(config: ScenarioConfig, capacity: usize) -> Result<Self, ConfigError> {
        config.validate()?;
        let model = ClosedLoop::from_config(&config)?;
        let settings = estimator_settings(&config)?;
        let estimator = FrequencyEstimator::new(settings);
        let sp0 = setpoint_at(&config, 0.0);
        let k_delta = model.k_delta(sp0.z);
        let loop_ = model.wave_to_thrust(sp0.z);
        let w0 = match config.corrector.mode {
            ModeSetting::Fixed => config.corrector.fixed_omega,
            _ if config.corrector.retune == RetunePolicy::Fixed => *config.wave.schedule.first(),
            _ => estimator.omega_hat_rad_s(),
        };
        let coeffs = tune_at(&loop_, &model.structure, &k_delta, w0)
            .map_err(|e| ConfigError::invalid("corrector", format!("initial tuning failed: {e}"), w0))?;
        let hold = multiple_of(config.wave.noise_hold, config.dt).unwrap_or(1);
        Ok(Self {
            waves: Waves::new(
                config.wave.schedule.clone(),
                config.wave.phase_continuous,
                config.irregular_sea(),
            ),
            noise: Noise::new(config.seed, hold),
            modes: config.corrector.mode.schedule(config.corrector.switch_time),
            x: State::zeros(),
            step: 0,
            base_t: 0.0,
            base_step: 0,
            estimator,
            eta_star: None,
            mode: None,
            k_delta,
            loop_,
            coeffs,
            force_retune: false,
            stats: Stats { retunes: 1, ..Stats::default() },
            history: History::new(capacity),
            events: EventLog::default(),
            error: None,
            thrust_lag: None,
            last_demand: None,
            model,
            config,
        })
    }

    /// Back to t = 0 with the current configuration.
    pub fn reset(&mut self) {
        let capacity = self.history.capacity();
        // The configuration was valid when it was accepted, so rebuilding cannot fail; keep the
        // current run if it somehow does.
        if let Ok(fresh) = Self::with_history(self.config.clone(), capacity) {
            *self = fresh;
        }
    }

    /// The configuration in use.
    pub fn config(&self) -> &ScenarioConfig {
        &self.config
    }

    /// The closed-loop parameters in use.
    pub fn model(&self) -> &ClosedLoop {
        &self.model
    }

    /// Replaces the configuration between two steps, keeping the state, time and history.
    /// On error nothing changes.
    pub fn apply(&mut self, config: ScenarioConfig) -> Result<(), ConfigError> {
        config.validate()?;
        let model = ClosedLoop::from_config(&config)?;
        let settings = estimator_settings(&config)?;
        let hold = multiple_of(config.wave.noise_hold, config.dt).unwrap_or(1);
        if config.dt != self.config.dt {
            self.base_t = self.time();
            self.base_step = self.step;
        }
        if config.seed != self.config.seed {
            self.noise = Noise::new(config.seed, hold);
        } else {
            self.noise.hold_steps = hold;
        }
        self.waves.set_schedule(
            config.wave.schedule.clone(),
            config.wave.phase_continuous,
            config.irregular_sea(),
        );
        self.estimator.reconfigure(settings);
        self.modes = config.corrector.mode.schedule(config.corrector.switch_time);
        self.model = model;
        self.config = config;
        // Gains, structure or set-points may have changed: recompute K_Δ and the tuning next step.
        self.eta_star = None;
        self.force_retune = true;
        Ok(())
    }

    /// Applies one typed edit between two steps (one event on the plots).
    pub fn edit(&mut self, edit: Edit) -> Result<(), ConfigError> {
        self.edit_with(edit, false)
    }

    /// As [`Simulation::edit`] for an edit that continues the previous one of the same key (a
    /// slider being dragged): it replaces that event instead of adding one.
    pub fn edit_continuing(&mut self, edit: Edit) -> Result<(), ConfigError> {
        self.edit_with(edit, true)
    }

    fn edit_with(&mut self, edit: Edit, continuing: bool) -> Result<(), ConfigError> {
        let next = edit::apply_all(&self.config, std::slice::from_ref(&edit))?;
        self.apply(next)?;
        self.events.push_edit(self.time(), edit, continuing);
        Ok(())
    }

    /// Sets one dotted key from text (the CLI's `--set` vocabulary) between two steps.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        self.edit(Edit::parse(key, value)?)
    }

    /// The value of one dotted key as TOML text, for the present time (`wave.omega` is the
    /// frequency the schedule runs now, `setpoint` the set-point active now).
    pub fn get(&self, key: &str) -> Result<String, ConfigError> {
        let t = self.time();
        Ok(match Key::parse(key)? {
            Key::WaveOmega => edit::get_value(self.config.omega_at(t)),
            Key::Setpoint => edit::get_value(self.config.setpoint_at(t)),
            k => edit::get(&self.config, k),
        })
    }

    /// Switches the corrector to one mode from now on (replaces a `switch` schedule).
    pub fn set_mode(&mut self, mode: CorrectorMode) -> Result<(), ConfigError> {
        self.edit(Edit::CorrectorMode(mode.into()))
    }

    /// Holds one set-point from now on (x, y \[m\], ψ \[deg\]); replaces the set-point schedule.
    pub fn set_setpoint(&mut self, x_m: f64, y_m: f64, psi_deg: f64) -> Result<(), ConfigError> {
        self.edit(Edit::Setpoint([x_m, y_m, psi_deg]))
    }

    /// Tunes the corrector to `omega_rad_s` now, at the current set-point heading. On failure the
    /// last good tuning stays, the failure is counted and reported; the policy re-tunes as usual
    /// from the next step on.
    pub fn retune_now(&mut self, omega_rad_s: f64) -> Result<(), TuningError> {
        self.tune(omega_rad_s)
    }

    fn tune(&mut self, omega_rad_s: f64) -> Result<(), TuningError> {
        match tune_at(&self.loop_, &self.model.structure, &self.k_delta, omega_rad_s) {
            Ok(coeffs) => {
                self.coeffs = coeffs;
                self.stats.retunes += 1;
                self.stats.last_tuning_error = None;
                Ok(())
            }
            Err(e) => {
                self.stats.tuning_failures += 1;
                if self.stats.last_tuning_error.is_none() {
                    self.push_event(EventKind::TuningFailed);
                }
                self.stats.last_tuning_error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Restarts the frequency estimator at ω̂(0).
    pub fn reset_estimator(&mut self) {
        self.estimator.reset();
        self.events.push(self.time(), EventKind::EstimatorReset);
    }

    /// t_k of the next step \[s\].
    pub fn time(&self) -> f64 {
        self.base_t + (self.step - self.base_step) as f64 * self.config.dt
    }

    /// Steps taken.
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// The continuous state at [`Simulation::time`].
    pub fn state(&self) -> &State {
        &self.x
    }

    /// The estimator.
    pub fn estimator(&self) -> &FrequencyEstimator {
        &self.estimator
    }

    /// The current ω̂ \[rad/s\].
    pub fn omega_hat(&self) -> f64 {
        self.estimator.omega_hat_rad_s()
    }

    /// The tuned corrector coefficients.
    pub fn coeffs(&self) -> &CorrectorCoeffs {
        &self.coeffs
    }

    /// K_Δ(ψ*) in use.
    pub fn k_delta(&self) -> &Matrix3<f64> {
        &self.k_delta
    }

    /// The loop P(s) used by the tuning.
    pub fn wave_to_thrust(&self) -> &WaveToThrust {
        &self.loop_
    }

    /// The mode the next step will use.
    pub fn mode(&self) -> CorrectorMode {
        *self.modes.at(self.time())
    }

    /// Counters.
    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// The history of logged samples.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Recent events, oldest first.
    pub fn events(&self) -> impl Iterator<Item = &Event> {
        self.events.iter()
    }

    /// The error that stopped the run, if any.
    pub fn error(&self) -> Option<&SimError> {
        self.error.as_ref()
    }

    /// The sample of the last step.
    pub fn last_sample(&self) -> Option<&Sample> {
        // The history always keeps at least the newest sample (capacity ≥ 1).
        self.history.latest()
    }

    /// Fitted wave-frequency amplitude of τ over the samples with `t ≥ t_from` (see [`WaveFit`]).
    pub fn wave_thrust_amplitude_since(&self, t_from: f64) -> Option<Vector3<f64>> {
        let mut fit = WaveFit::new(t_from);
        for s in self.history.since(t_from) {
            fit.add(s.t, s.wave_phase, &s.tau);
        }
        fit.amplitude()
    }

    /// The wave-band thrust over the samples with `t ≥ t_from`: the standard deviation of τ about
    /// its least-squares mean and trend (see [`BandStd`]), the measure of an irregular sea.
    pub fn wave_band_std_since(&self, t_from: f64) -> Option<Vector3<f64>> {
        let mut band = BandStd::new(t_from);
        for s in self.history.since(t_from) {
            band.add(s.t, &s.tau);
        }
        band.std()
    }

    /// The wave-frequency amplitude of τ over the last `periods` periods of the active wave, fitted
    /// only over samples after the newest event: a window that straddles an event would fit the
    /// event's transient, not the wave's response. `None` before the first step.
    pub fn wave_thrust(&self, periods: f64) -> Option<WaveThrust> {
        let last = self.history.latest()?;
        Some(match self.wave_window(periods)? {
            Err(settling) => settling,
            Ok(from) => match self.wave_thrust_amplitude_since(from) {
                Some(a) => WaveThrust::Fitted(a),
                None => WaveThrust::Settling { ready_at_s: last.t + self.config.dt },
            },
        })
    }

    /// The wave-band thrust (standard deviation about mean and trend) over the same window as
    /// [`Simulation::wave_thrust`]; `None` while that one is settling.
    pub fn wave_band(&self, periods: f64) -> Option<Vector3<f64>> {
        self.wave_window(periods)?.ok().and_then(|from| self.wave_band_std_since(from))
    }

    /// The start of the live fit window (the last `periods` periods of the active wave), or
    /// `Settling` when that window would reach back past the newest event.
    fn wave_window(&self, periods: f64) -> Option<Result<f64, WaveThrust>> {
        let last = self.history.latest()?;
        let first_t = self.history.get(0).map_or(last.t, |s| s.t);
        let window = periods * std::f64::consts::TAU / last.w_true;
        // The window is the `n` newest samples, `n·dt ≈ window`.
        let from = last.t + self.config.dt - window;
        let settled_since = self.events.last_time().map_or(first_t, |t| t.max(first_t));
        let tolerance = 1e-9 * window.max(1.0);
        if from < settled_since - tolerance {
            return Some(Err(WaveThrust::Settling { ready_at_s: settled_since + window - self.config.dt }));
        }
        Some(Ok(from - tolerance))
    }

    fn push_event(&mut self, kind: EventKind) {
        self.events.push(self.time(), kind);
    }

    /// One step of spec §14. After a divergence every call returns the same error.
    pub fn step(&mut self) -> Result<Sample, SimError> {
        if let Some(e) = &self.error {
            return Err(e.clone());
        }
        let t = self.time();
        let dt = self.config.dt;

        // 1. Inputs held over [t_k, t_k+1).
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
            self.mode = Some(mode);
        }

        // 2. Tune from ω̂ before this step's estimator update.
        let omega_hat = self.estimator.omega_hat_rad_s();
        let inputs = RetuneInputs {
            mode,
            omega_hat_rad_s: omega_hat,
            omega_true_rad_s: segment.omega_rad_s,
            tuned_rad_s: self.coeffs.omega_rad_s,
            changed: setpoint_changed || std::mem::take(&mut self.force_retune),
        };
        if let Some(w) = retune_target(&self.config.corrector, &inputs) {
            if self.config.corrector.psi_a == PsiA::Measured {
                let y_psi = self.x[5]
                    + wave_motion(&self.model.amplitude, &segment, self.waves.irregular(), t).z
                    + delta.z;
                self.loop_ = self.model.wave_to_thrust(y_psi);
            }
            // A failure keeps the last good tuning; it is counted and reported by `tune`.
            let _ = self.tune(w);
        }

        let thrust = self.lagged_thrust(dt);
        let held = Held {
            segment,
            irregular: self.waves.irregular(),
            delta,
            eta_star,
            mode,
            k_delta: self.k_delta,
            coeffs: self.coeffs,
            thrust,
        };

        // 3. Outputs at t_k (the first RK4 stage evaluates exactly these).
        let (k1, out) = self.model.rhs(&held, t, &self.x);
        let x = &self.x;
        let sample = Sample {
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
            eta_star,
            w_true: segment.omega_rad_s,
            omega_hat,
            w_tuned: self.coeffs.omega_rad_s,
            mode,
            wave_phase: segment.phase_at(t),
            u: out.u,
        };
        if let Some((signal, value)) = first_out_of_bounds(&sample) {
            let e = if value.is_finite() {
                SimError::OutOfBounds {
                    t,
                    step: self.step,
                    quantity: signal.name,
                    value,
                    bound: signal.bound,
                }
            } else {
                SimError::NonFinite { t, step: self.step, quantity: signal.name }
            };
            return Err(self.fail(e));
        }

        // 4. Estimator update with ỹ_k.
        self.estimator.update(&out.y_tilde);

        // 5. Classical RK4 of the 18 states with the held inputs.
        let next = rk4_step(&self.model, &held, t, dt, &self.x, &k1);
        if let Some(i) = next.iter().position(|v| !v.is_finite()) {
            let e = SimError::NonFinite { t: t + dt, step: self.step, quantity: STATE_NAMES[i] };
            return Err(self.fail(e));
        }
        self.x = next;
        self.thrust_lag = thrust;
        self.last_demand = Some(out.demand);
        self.step += 1;
        self.history.push(sample);
        Ok(sample)
    }

    /// The thrusts of this step through the first-order lag (see [`super::thrusters`]), or `None`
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

    /// Steps until the end of a headless run ([`ScenarioConfig::steps`]), calling `each` with every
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

/// η* active at time t (ψ converted to rad).
pub fn setpoint_at(c: &ScenarioConfig, t_s: f64) -> Vector3<f64> {
    let [x, y, psi_deg] = c.setpoint_at(t_s);
    Vector3::new(x, y, psi_deg.to_radians())
}

/// The estimator's settings from a validated configuration.
pub fn estimator_settings(c: &ScenarioConfig) -> Result<EstimatorSettings, ConfigError> {
    let e = &c.estimator;
    let n = multiple_of(e.h, c.dt)
        .ok_or_else(|| ConfigError::invalid("estimator.h", "must be a multiple of dt", e.h))?;
    Ok(EstimatorSettings {
        delay_steps: n as usize,
        dt_s: c.dt,
        gain: e.gain,
        w_lo_rad_s: e.w_lo,
        w_hi_rad_s: e.w_hi,
        w_init_rad_s: e.w_init,
        normalized: e.normalized,
        tp_s: e.tp,
        eps: e.eps,
        prefilter: e.prefilter,
        prefilter_zeta: e.prefilter_zeta,
        channels: e.channels,
    })
}
