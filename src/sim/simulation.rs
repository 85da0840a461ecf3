//! The closed loop of spec §8 stepped in fixed time by the schedule of spec §14.
//!
//! [`Simulation`] owns the 18 continuous states `X = (ν, η, ν̂, η̂, x_f)`, the estimator, the waves
//! and the tuned corrector. Every parameter can be changed between two steps through
//! [`Simulation::apply`] (a whole validated configuration) or [`Simulation::set`] (one dotted key);
//! an invalid change is rejected with the field and the rule, and the run keeps its last valid
//! setting. A step allocates nothing (the history is a pre-sized ring).

use std::collections::VecDeque;

use nalgebra::{Matrix3, SVector, Vector3};

use super::controller::{PdGains, astatic_gain};
use super::corrector::{self, CorrectorCoeffs, CorrectorMode, CorrectorStructure};
use super::error::{ConfigError, SimError, TuningError};
use super::estimator::{EstimatorSettings, FrequencyEstimator};
use super::fit::WaveFit;
use super::history::History;
use super::observer::ObserverGains;
use super::scenario::{ModeSetting, PsiA, RetunePolicy, ScenarioConfig, multiple_of};
use super::tuning::{WaveToThrust, tune_at};
use super::vessel::Vessel;
use super::waves::{Noise, WaveSegment, Waves, sinusoid};

/// The 18 continuous states `(ν, η, ν̂, η̂, x_f)`.
pub type State = SVector<f64, 18>;

/// Names of the 18 states, as in the CSV header (the corrector states have no CSV column).
pub const STATE_NAMES: [&str; 18] = [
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
];

/// One logged step: the outputs at `t_k` of spec §14 step 3 (and the CSV row of spec §15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// t_k \[s\].
    pub t: f64,
    /// η = (x m, y m, ψ rad).
    pub eta: Vector3<f64>,
    /// η̂.
    pub eta_hat: Vector3<f64>,
    /// ν = (u m/s, v m/s, r rad/s).
    pub nu: Vector3<f64>,
    /// ν̂.
    pub nu_hat: Vector3<f64>,
    /// τ = τ_dp + τ_f \[N, N, N·m\].
    pub tau: Vector3<f64>,
    /// τ_f, the corrector's part.
    pub tau_f: Vector3<f64>,
    /// y = η + η_w.
    pub y: Vector3<f64>,
    /// ỹ = y − η̂.
    pub y_tilde: Vector3<f64>,
    /// η_w: wave plus noise added to the measurement.
    pub eta_w: Vector3<f64>,
    /// η* (ψ in rad).
    pub eta_star: Vector3<f64>,
    /// ω of the active wave segment \[rad/s\].
    pub w_true: f64,
    /// ω̂ used for tuning in this step \[rad/s\].
    pub omega_hat: f64,
    /// The frequency the corrector is tuned to \[rad/s\].
    pub w_tuned: f64,
    /// The active corrector mode.
    pub mode: CorrectorMode,
    /// Phase θ of the wave sinusoid at t_k \[rad\] (for the wave-thrust fit).
    pub wave_phase: f64,
}

/// What is held over one step (spec §14 steps 1–2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held {
    /// The wave segment.
    pub segment: WaveSegment,
    /// The noise sample δ.
    pub delta: Vector3<f64>,
    /// η* (ψ in rad).
    pub eta_star: Vector3<f64>,
    /// The corrector mode.
    pub mode: CorrectorMode,
    /// K_Δ(ψ*).
    pub k_delta: Matrix3<f64>,
    /// β, μ.
    pub coeffs: CorrectorCoeffs,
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
    /// τ.
    pub tau: Vector3<f64>,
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
}

impl ClosedLoop {
    /// From a validated configuration.
    pub fn from_config(c: &ScenarioConfig) -> Result<Self, ConfigError> {
        let m = Matrix3::from_fn(|i, j| c.vessel.mass[i][j]);
        let d = Matrix3::from_fn(|i, j| c.vessel.damping[i][j]);
        let vessel = Vessel::new(m, d)
            .ok_or_else(|| ConfigError::invalid("vessel.mass", "must be invertible", c.vessel.mass))?;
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
        })
    }

    /// The nonlinear right-hand side of spec §8 and its outputs at time t.
    pub fn rhs(&self, held: &Held, t_s: f64, x: &State) -> (State, Outputs) {
        let nu = x.fixed_rows::<3>(0).into_owned();
        let eta = x.fixed_rows::<3>(3).into_owned();
        let nu_hat = x.fixed_rows::<3>(6).into_owned();
        let eta_hat = x.fixed_rows::<3>(9).into_owned();
        let x_f = x.fixed_rows::<6>(12).into_owned();

        let eta_w = sinusoid(&self.amplitude, &held.segment, t_s) + held.delta;
        let y = eta + eta_w;
        let y_tilde = y - eta_hat;
        let tau_dp = self.pd.tau_dp(&nu_hat, &eta_hat, &held.eta_star, y.z);
        let tau_f =
            corrector::output(held.mode, &self.structure, &held.coeffs, &held.k_delta, &x_f, &y_tilde);
        let tau = tau_dp + tau_f;

        let mut dx = State::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&self.vessel.acceleration(&nu, &tau, &self.load));
        dx.fixed_rows_mut::<3>(3).copy_from(&Vessel::kinematics(eta.z, &nu));
        let (nu_hat_dot, eta_hat_dot) = self.observer.derivatives(&self.vessel, &nu_hat, y.z, &tau, &y_tilde);
        dx.fixed_rows_mut::<3>(6).copy_from(&nu_hat_dot);
        dx.fixed_rows_mut::<3>(9).copy_from(&eta_hat_dot);
        dx.fixed_rows_mut::<6>(12).copy_from(&corrector::state_derivative(
            &self.structure,
            &held.coeffs,
            &x_f,
            &y_tilde,
        ));
        (dx, Outputs { eta_w, y, y_tilde, tau_f, tau })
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

/// Something that changed during a run, for markers on the plots.
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// The active corrector mode changed.
    Mode(CorrectorMode),
    /// The wave frequency changed \[rad/s\].
    Omega(f64),
    /// The set-point changed (x m, y m, ψ rad).
    Setpoint(Vector3<f64>),
    /// A configuration key was changed by the user.
    Config(String),
    /// The tuning failed; the last good one is kept.
    TuningFailed(String),
    /// The frequency estimate was reset.
    EstimatorReset,
}

/// An [`EventKind`] at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Simulated time \[s\].
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
}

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

/// Events kept for markers.
const EVENT_CAPACITY: usize = 256;

/// A running closed loop.
#[derive(Debug, Clone)]
pub struct Simulation {
    config: ScenarioConfig,
    model: ClosedLoop,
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
    events: VecDeque<Event>,
    error: Option<SimError>,
    last: Option<Sample>,
}

/// Default history length: 65 536 samples (54 min at dt = 0.05 s, about 23 MB).
pub const DEFAULT_HISTORY: usize = 1 << 16;

impl Simulation {
    /// A run at t = 0 with the initial state of spec §13 and the default history length.
    pub fn new(config: ScenarioConfig) -> Result<Self, ConfigError> {
        Self::with_history(config, DEFAULT_HISTORY)
    }

    /// As [`Simulation::new`], keeping at most `capacity` samples of history.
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
            _ if config.corrector.retune == RetunePolicy::Fixed => config.wave.schedule[0][1],
            _ => estimator.omega_hat_rad_s(),
        };
        let coeffs = tune_at(&loop_, &model.structure, &k_delta, w0)
            .map_err(|e| ConfigError::invalid("corrector", format!("initial tuning failed: {e}"), w0))?;
        let hold = multiple_of(config.wave.noise_hold, config.dt).unwrap_or(1);
        Ok(Self {
            waves: Waves::new(schedule(&config), config.wave.phase_continuous),
            noise: Noise::new(config.seed, hold),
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
            events: VecDeque::with_capacity(EVENT_CAPACITY),
            error: None,
            last: None,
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
        self.waves.set_schedule(schedule(&config), config.wave.phase_continuous);
        self.estimator.reconfigure(settings);
        self.model = model;
        self.config = config;
        // Gains, structure or set-points may have changed: recompute K_Δ and the tuning next step.
        self.eta_star = None;
        self.force_retune = true;
        Ok(())
    }

    /// Sets one dotted key (the CLI's `--set` vocabulary) between two steps.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let next = self.config.with_set(key, value)?;
        self.apply(next)?;
        self.push_event(EventKind::Config(format!("{key}={value}")));
        Ok(())
    }

    /// Switches the corrector to one mode from now on (replaces a `switch` schedule).
    pub fn set_mode(&mut self, mode: CorrectorMode) -> Result<(), ConfigError> {
        let mut c = self.config.clone();
        c.corrector.mode = mode.into();
        self.apply(c)
    }

    /// Holds one set-point from now on (x, y \[m\], ψ \[deg\]); replaces the set-point schedule.
    pub fn set_setpoint(&mut self, x_m: f64, y_m: f64, psi_deg: f64) -> Result<(), ConfigError> {
        let mut c = self.config.clone();
        c.setpoints = vec![[0.0, x_m, y_m, psi_deg]];
        self.apply(c)
    }

    /// Restarts the frequency estimator at ω̂(0).
    pub fn reset_estimator(&mut self) {
        self.estimator.reset();
        self.push_event(EventKind::EstimatorReset);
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
        self.config.corrector.mode.at(self.time(), self.config.corrector.switch_time)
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
        self.last.as_ref()
    }

    /// Fitted wave-frequency amplitude of τ over the samples with `t ≥ t_from` (see [`WaveFit`]).
    pub fn wave_thrust_amplitude_since(&self, t_from: f64) -> Option<Vector3<f64>> {
        let mut fit = WaveFit::new(t_from);
        for s in self.history.since(t_from) {
            fit.add(s.t, s.wave_phase, &s.tau);
        }
        fit.amplitude()
    }

    /// Fitted wave-frequency amplitude of τ over the last `periods` periods of the active wave.
    pub fn wave_thrust_amplitude(&self, periods: f64) -> Option<Vector3<f64>> {
        let last = self.last.as_ref()?;
        let window = periods * std::f64::consts::TAU / last.w_true;
        self.wave_thrust_amplitude_since(last.t - window)
    }

    fn push_event(&mut self, kind: EventKind) {
        if self.events.len() == EVENT_CAPACITY {
            self.events.pop_front();
        }
        self.events.push_back(Event { t: self.time(), kind });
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
        let changed = setpoint_changed || std::mem::take(&mut self.force_retune);
        let c = &self.config.corrector;
        let target = match (mode, c.retune) {
            (CorrectorMode::Fixed, _) => {
                (changed || self.coeffs.omega_rad_s != c.fixed_omega).then_some(c.fixed_omega)
            }
            (_, RetunePolicy::EveryStep) => Some(omega_hat),
            (_, RetunePolicy::Threshold) => (changed
                || (omega_hat - self.coeffs.omega_rad_s).abs() > c.retune_threshold)
                .then_some(omega_hat),
            (_, RetunePolicy::Fixed) => {
                (changed || self.coeffs.omega_rad_s != segment.omega_rad_s).then_some(segment.omega_rad_s)
            }
        };
        if let Some(w) = target {
            if c.psi_a == PsiA::Measured {
                let y_psi = self.x[5] + sinusoid(&self.model.amplitude, &segment, t).z + delta.z;
                self.loop_ = self.model.wave_to_thrust(y_psi);
            }
            match tune_at(&self.loop_, &self.model.structure, &self.k_delta, w) {
                Ok(coeffs) => {
                    self.coeffs = coeffs;
                    self.stats.retunes += 1;
                    self.stats.last_tuning_error = None;
                }
                Err(e) => {
                    self.stats.tuning_failures += 1;
                    if self.stats.last_tuning_error.is_none() {
                        self.push_event(EventKind::TuningFailed(e.to_string()));
                    }
                    self.stats.last_tuning_error = Some(e);
                }
            }
        }

        let held = Held { segment, delta, eta_star, mode, k_delta: self.k_delta, coeffs: self.coeffs };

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
        };
        if let Some(q) = non_finite_output(&sample) {
            return Err(self.fail(t, q));
        }

        // 4. Estimator update with ỹ_k.
        self.estimator.update(&out.y_tilde);

        // 5. Classical RK4 of the 18 states with the held inputs.
        let h2 = 0.5 * dt;
        let (k2, _) = self.model.rhs(&held, t + h2, &(self.x + k1 * h2));
        let (k3, _) = self.model.rhs(&held, t + h2, &(self.x + k2 * h2));
        let (k4, _) = self.model.rhs(&held, t + dt, &(self.x + k3 * dt));
        let next = self.x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        if let Some(i) = next.iter().position(|v| !v.is_finite()) {
            return Err(self.fail(t + dt, STATE_NAMES[i]));
        }
        self.x = next;
        self.step += 1;
        self.history.push(sample);
        self.last = Some(sample);
        Ok(sample)
    }

    fn fail(&mut self, t: f64, quantity: &'static str) -> SimError {
        let e = SimError::NonFinite { t, step: self.step, quantity };
        self.error = Some(e.clone());
        e
    }

    /// Steps until `time() ≥ t_end` of the configuration, calling `each` with every sample.
    pub fn run(&mut self, mut each: impl FnMut(&Sample)) -> Result<(), SimError> {
        let n = self.config.steps();
        while self.step < n {
            let s = self.step()?;
            each(&s);
        }
        Ok(())
    }
}

fn non_finite_output(s: &Sample) -> Option<&'static str> {
    let named: [(&'static str, &Vector3<f64>); 3] =
        [("tau_X_N", &s.tau), ("tau_f_X_N", &s.tau_f), ("y_x_m", &s.y)];
    for (name, v) in named {
        if v.iter().any(|x| !x.is_finite()) {
            return Some(name);
        }
    }
    (!s.omega_hat.is_finite()).then_some("omega_hat")
}

fn schedule(c: &ScenarioConfig) -> Vec<(f64, f64)> {
    c.wave.schedule.iter().map(|r| (r[0], r[1])).collect()
}

/// η* active at time t (ψ converted to rad).
pub fn setpoint_at(c: &ScenarioConfig, t_s: f64) -> Vector3<f64> {
    let mut row = c.setpoints[0];
    for r in &c.setpoints {
        if r[0] <= t_s {
            row = *r;
        } else {
            break;
        }
    }
    Vector3::new(row[1], row[2], row[3].to_radians())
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
