//! What `dpLab.state()` and the tests read of a session: one plain report of the run now (and of
//! the compared run), serialised as JSON by the browser API.

use std::collections::BTreeMap;

use serde::Serialize;

use super::{FIT_PERIODS, Session};
use crate::sim::signals::SIGNALS;
use crate::sim::{SimError, WaveThrust};

/// The state report of spec'd browser API (`dpLab.state()`), also used by the GUI readouts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateReport {
    /// Simulated time \[s\].
    pub t: f64,
    /// Advancing (speed > 0 and no error).
    pub running: bool,
    /// The divergence message, if the run stopped.
    pub error: Option<String>,
    /// Active corrector mode: `astatic` | `dynamical` | `off` | `fixed` | `wave_filter`.
    pub mode: &'static str,
    /// True wave frequency \[rad/s\].
    pub omega: f64,
    /// Estimated frequency ω̂ \[rad/s\].
    pub omega_hat: f64,
    /// Frequency the corrector is tuned to \[rad/s\].
    pub w_tuned: f64,
    /// η = \[x m, y m, ψ rad\].
    pub eta: [f64; 3],
    /// η* = \[x m, y m, ψ rad\].
    pub eta_star: [f64; 3],
    /// τ = \[X N, Y N, N N·m\].
    pub tau: [f64; 3],
    /// Fitted wave-frequency thrust amplitude over the last few wave periods \[N, N, N·m\];
    /// `null` while settling after an event (see `wave_thrust_ready_at`).
    pub wave_thrust_amp: Option<[f64; 3]>,
    /// While the fit waits for a whole window after the newest event: when it will be ready \[s\].
    pub wave_thrust_ready_at: Option<f64>,
    /// Wave-band thrust over the same window: the standard deviation of τ about its mean and
    /// trend \[N, N, N·m\] (the measure of an irregular sea); `null` while settling.
    pub wave_band_std: Option<[f64; 3]>,
    /// `regular` (the paper's sinusoid) or `jonswap` (irregular sea around ω).
    pub spectrum: &'static str,
    /// Simulation speed (simulated s per wall s; `null` = as fast as possible).
    pub speed: Option<f64>,
    /// Name of the scenario.
    pub scenario: String,
    /// Tunings done.
    pub retunes: u64,
    /// The last tuning error, if the last tuning failed.
    pub tuning_error: Option<String>,
    /// Failed tunings so far.
    pub tuning_failures: u64,
    /// The last logged sample, every signal of the CSV by its column name (empty before a step).
    pub sample: BTreeMap<&'static str, f64>,
    /// Empty, or a message for the user about how the session was opened (a share link that was
    /// refused: it names the bad key and why).
    pub notice: String,
    /// The compared run, if Compare is on.
    pub compare: Option<CompareReport>,
    /// While a link's `t=` is replayed in the page's workers (the run waits at t = 0, paused):
    /// how far; `null` otherwise.
    pub replaying: Option<CatchUpReport>,
}

/// What `dpLab.state()` reports of the compared run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareReport {
    /// The one setting it differs by: `corrector.mode = wave_filter`.
    pub difference: String,
    /// Its simulated time \[s\] (the session's).
    pub t: f64,
    /// Its active corrector mode.
    pub mode: &'static str,
    /// Its ω̂ \[rad/s\].
    pub omega_hat: f64,
    /// Its τ now \[N, N, N·m\].
    pub tau: [f64; 3],
    /// Its wave-band thrust over the last wave periods \[N, N, N·m\].
    pub wave_band_std: Option<[f64; 3]>,
    /// While it is being run from t = 0 to the session's time in the page's workers (its `t` is
    /// 0 meanwhile): how far; `null` once it runs beside the session.
    pub catching_up: Option<CatchUpReport>,
}

/// A run being brought from t = 0 to a time in the page's workers ([`crate::catch_up`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CatchUpReport {
    /// The fraction done, in [0, 1].
    pub fraction: f64,
    /// The steps taken so far.
    pub steps: u64,
    /// The steps it was asked for (to the time it started at).
    pub target_steps: u64,
    /// That time \[s\].
    pub target_t: f64,
}

impl CatchUpReport {
    /// The report of `c`, whose steps are `dt_s` long.
    pub fn of(c: &crate::catch_up::CatchUp, dt_s: f64) -> Self {
        Self {
            fraction: c.fraction(),
            steps: c.steps(),
            target_steps: c.target_steps(),
            target_t: c.target_steps() as f64 * dt_s,
        }
    }
}

impl Session {
    /// The state report.
    pub fn state(&self) -> StateReport {
        let sim = &self.sim;
        let last = sim.last_sample();
        let eta = sim.state().fixed_rows::<3>(3);
        let fit = sim.wave_thrust(FIT_PERIODS);
        StateReport {
            t: sim.time(),
            running: self.running(),
            error: sim.error().map(SimError::to_string),
            mode: last.map_or(sim.mode(), |s| s.mode).name(),
            omega: last.map_or_else(|| sim.config().omega_at(sim.time()), |s| s.w_true),
            omega_hat: sim.omega_hat(),
            w_tuned: sim.coeffs().omega_rad_s,
            eta: [eta[0], eta[1], eta[2]],
            eta_star: last.map_or([0.0; 3], |s| s.eta_star.into()),
            tau: last.map_or([0.0; 3], |s| s.tau.into()),
            wave_thrust_amp: match fit {
                Some(WaveThrust::Fitted(a)) => Some(a.into()),
                _ => None,
            },
            wave_thrust_ready_at: match fit {
                Some(WaveThrust::Settling { ready_at_s }) => Some(ready_at_s),
                _ => None,
            },
            wave_band_std: sim.wave_band(FIT_PERIODS).map(Into::into),
            spectrum: sim.config().wave.spectrum.name(),
            speed: self.speed.is_finite().then_some(self.speed),
            scenario: sim.config().name.clone(),
            retunes: sim.stats().retunes,
            tuning_error: sim.stats().last_tuning_error.as_ref().map(ToString::to_string),
            tuning_failures: sim.stats().tuning_failures,
            sample: last
                .map_or_else(BTreeMap::new, |s| SIGNALS.iter().map(|g| (g.name, (g.read)(s))).collect()),
            notice: self.notice.clone(),
            compare: self.compare.as_ref().map(|c| CompareReport {
                difference: c.label(),
                t: c.sim().time(),
                mode: c.sim().mode().name(),
                omega_hat: c.sim().omega_hat(),
                tau: c.sim().last_sample().map_or([0.0; 3], |s| s.tau.into()),
                wave_band_std: c.sim().wave_band(FIT_PERIODS).map(Into::into),
                catching_up: c.catching_up().map(|j| CatchUpReport::of(j, c.sim().config().dt)),
            }),
            replaying: self.replaying().map(|j| CatchUpReport::of(j, sim.config().dt)),
        }
    }

    /// The state report as JSON text.
    pub fn state_json(&self) -> String {
        serde_json::to_string(&self.state()).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }
}
