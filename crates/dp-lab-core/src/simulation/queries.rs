//! What a running [`Simulation`] shows: time, state, tuning, history, events, and the
//! wave-frequency thrust fitted over the newest whole wave periods (spec §14's outputs, read
//! between two steps).

use nalgebra::{Matrix3, Vector3};

use crate::closed_loop::State;
use crate::corrector::{CorrectorCoeffs, CorrectorMode};
use crate::error::SimError;
use crate::estimator::FrequencyEstimator;
use crate::events::Event;
use crate::fit::{BandStd, WaveFit};
use crate::history::History;
use crate::sample::Sample;
use crate::tuning::WaveToThrust;

use super::{Simulation, Stats, WaveThrust};

impl Simulation {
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
        &self.wave_to_thrust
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
}
