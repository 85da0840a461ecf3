//! The stepper: the closed loop of spec §8 advanced in fixed time by the schedule of spec §14.
//!
//! [`Simulation`] owns the 18 continuous states (and in `wave_filter` mode the filter's 18), the
//! estimator, the waves and the tuned corrector.
//! Every parameter can be changed between two steps with typed [`Edit`]s ([`Simulation::edit`];
//! text through [`Simulation::set`]); an invalid change is refused with
//! the field and the rule, and the run keeps its last valid setting. A step allocates nothing (the
//! history and the event rings are pre-sized).
//!
//! This file builds and reconfigures the run; `step.rs` is the schedule of spec §14 (one function
//! per step), `queries.rs` what the run shows between two steps.

use nalgebra::{Matrix3, Vector3};

use crate::closed_loop::{ClosedLoop, STATE_NAMES, State};
use crate::corrector::{CorrectorCoeffs, CorrectorMode};
use crate::edit::{self, Edit, Key};
use crate::error::{ConfigError, SimError, TuningError};
use crate::estimator::{EstimatorSettings, FrequencyEstimator};
use crate::events::{EventKind, EventLog};
use crate::history::History;
use crate::scenario::{ModeSetting, RetunePolicy, ScenarioConfig, multiple_of};
use crate::schedule::Schedule;
use crate::thrusters::Thrusts;
use crate::tuning::{WaveToThrust, tune_at};
use crate::wave_filter::{FilterState, LowFrequency};
use crate::waves::{Noise, Waves};

mod failures;
mod queries;
mod snapshot;
mod snapshot_parts;
#[cfg(test)]
mod snapshot_tests;
mod step;
pub use step::BLEND_PERIODS;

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
    /// The wave filter's states while `wave_filter` mode is active (integrated with `x`), else
    /// `None`: a switch to it starts them afresh.
    filter: Option<FilterState>,
    /// The low-frequency parts of τ, τ_f, ỹ and ν̂ that a switch to the wave filter starts from.
    low_frequency: LowFrequency,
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
    wave_to_thrust: WaveToThrust,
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
    /// Rows of `thrusters.failures` applied so far; `failures_dirty`: the failure configuration
    /// changed, rebuild the states from it at the next step (see `failures.rs`).
    failure_rows_done: usize,
    failures_dirty: bool,
    /// The sinusoid's motion at the end of the last step (its last RK4 stage), for the next step.
    wave_ahead: Option<step::WaveAhead>,
    /// A live switch to `wave_filter` being eased in.
    easing: Option<step::Easing>,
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
        let settings = estimator_settings(&config);
        let estimator = FrequencyEstimator::new(settings);
        let sp0 = setpoint_at(&config, 0.0);
        let k_delta = model.k_delta(sp0.z);
        let wave_to_thrust = model.wave_to_thrust(sp0.z);
        let w0 = match config.corrector.mode {
            ModeSetting::Fixed => config.corrector.fixed_omega,
            _ if config.corrector.retune == RetunePolicy::Fixed => *config.wave.schedule.first(),
            _ => estimator.omega_hat_rad_s(),
        };
        let coeffs = tune_at(&wave_to_thrust, &model.structure, &k_delta, w0)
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
            filter: None,
            low_frequency: LowFrequency::new(config.dt),
            step: 0,
            base_t: 0.0,
            base_step: 0,
            estimator,
            eta_star: None,
            mode: None,
            k_delta,
            wave_to_thrust,
            coeffs,
            force_retune: false,
            stats: Stats { retunes: 1, ..Stats::default() },
            history: History::new(capacity),
            events: EventLog::default(),
            error: None,
            thrust_lag: None,
            last_demand: None,
            failure_rows_done: 0,
            failures_dirty: true,
            wave_ahead: None,
            easing: None,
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
        self.apply_valid(config)
    }

    /// [`Simulation::apply`] of a configuration already validated (by [`edit::apply_all`]): the
    /// closed loop is rebuilt only when a parameter it is made of changed (a noise or ω edit
    /// keeps it).
    fn apply_valid(&mut self, config: ScenarioConfig) -> Result<(), ConfigError> {
        if !ClosedLoop::same_parameters(&self.config, &config) {
            let mut model = ClosedLoop::from_config(&config)?;
            self.carry_failures(&mut model, &config);
            self.model = model;
        }
        let settings = estimator_settings(&config);
        let hold = multiple_of(config.wave.noise_hold, config.dt).unwrap_or(1);
        if config.dt != self.config.dt {
            self.base_t = self.time();
            self.base_step = self.step;
            self.low_frequency.set_dt(config.dt);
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
        self.apply_valid(next)?;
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
        match tune_at(&self.wave_to_thrust, &self.model.structure, &self.k_delta, omega_rad_s) {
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

    /// Puts a run that has not stepped on station: the vessel, the observer's estimate η̂ (5)
    /// and the wave filter's η̂_w at the set-point η*(0), at rest (ν = ν̂ = ν̂_w = 0), every
    /// other state zero. Zero is what a loop that has held η* with no load would have: the
    /// corrector's x_f (8) and the estimator's delay lines see ỹ = 0, the wave model's ξ no
    /// wave yet, the bias b̂ and the integral z no load. Replaces spec §13's start at the origin
    /// for a trial that judges holding, not reaching, the set-point. `false` (nothing changed)
    /// once the run has stepped.
    pub fn start_on_station(&mut self) -> bool {
        if self.step != 0 {
            return false;
        }
        let eta_star = setpoint_at(&self.config, 0.0);
        // The paper's states only: the wave filter's, made at the first step of its mode, start
        // at rest on the observer's estimate set here.
        for first in ["eta_x_m", "eta_hat_x_m"] {
            if let Some(i) = STATE_NAMES.iter().position(|n| *n == first).filter(|i| i + 3 <= self.x.len()) {
                self.x.fixed_rows_mut::<3>(i).copy_from(&eta_star);
            }
        }
        true
    }

    /// Holds the constant load d0 \[N, N, N·m\] from the next step on, with no event and no
    /// re-tuning: d0 enters neither K_Δ (14) nor the tuning (18)–(33), only the vessel (1). A
    /// load that builds up step by step (the capability trial's ramp, held over each step as the
    /// other inputs are, spec §14) without a rebuild per step. The caller keeps it within the
    /// bounds of `load.d0`.
    pub(crate) fn hold_load(&mut self, d0: Vector3<f64>) {
        self.model.load = d0;
        self.config.load.d0 = d0.into();
    }

    /// Restarts the frequency estimator at ω̂(0).
    pub fn reset_estimator(&mut self) {
        self.estimator.reset();
        self.events.push(self.time(), EventKind::EstimatorReset);
    }

    fn push_event(&mut self, kind: EventKind) {
        self.events.push(self.time(), kind);
    }
}

/// η* active at time t (ψ converted to rad).
pub fn setpoint_at(c: &ScenarioConfig, t_s: f64) -> Vector3<f64> {
    let [x, y, psi_deg] = c.setpoint_at(t_s);
    Vector3::new(x, y, psi_deg.to_radians())
}

/// The estimator's settings from a validated configuration ([`ScenarioConfig::validate`] holds
/// h to a multiple of dt and the washout's corner to (0, ω̲]: the rules are said there only).
pub fn estimator_settings(c: &ScenarioConfig) -> EstimatorSettings {
    let e = &c.estimator;
    let n = multiple_of(e.h, c.dt).unwrap_or(1);
    EstimatorSettings {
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
        washout_rad_s: e.washout_rad_s,
    }
}
