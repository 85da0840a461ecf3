//! Two answers to the same sea, side by side: a second run of the session's scenario with one
//! setting changed (by default the corrector mode: the paper's dynamical corrector against the
//! wave-filtering observer it started from, Fossen & Strand 1999).
//!
//! The compared run starts from t = 0 with the session's settings and the one difference, the
//! same seed and so the same sea, and is run up to the session's time when Compare is switched
//! on; from then on it follows every step and every change of the settings (a new set-point, a
//! new sea, an edit), the difference excepted. Edits made before Compare was switched on are
//! therefore in it from t = 0, as in a share link. Plain data: the GUI draws it, the browser API
//! reports it, the CLI's `compare` measures its arms with the same [`RunMeasures`].

use nalgebra::Vector3;

use crate::catch_up::{CatchUp, CatchUpSlot, Polled};
use crate::sim::events::EventKind;
use crate::sim::thrusters::window::ThrusterWindow;
use crate::sim::{ConfigError, Edit, ScenarioConfig, Simulation};

/// The most steps a compared run is run ahead by at its start (the history ring's length at
/// dt = 0.05 s is 3 277 s): a cost of at most a few tens of milliseconds.
pub const MAX_CATCH_UP_STEPS: usize = 1 << 17;

/// The compared run.
#[derive(Debug, Clone)]
pub struct Compare {
    sim: Simulation,
    difference: Edit,
    /// The session's configuration the compared run was last brought in line with.
    synced: ScenarioConfig,
    /// The run from t = 0 to the session's time at the start, in the page's workers: until its
    /// snapshot arrives `sim` is the run at t = 0 and does not step.
    catching_up: CatchUpSlot,
}

impl Compare {
    /// A compared run of `main`'s scenario with `difference`, run up to `main`'s time: in the
    /// page's workers when it has them and the run is long ([`CatchUp`]: [`Compare::catching_up`]
    /// says how far; [`Compare::follow`] takes it over), else at once (at most
    /// [`MAX_CATCH_UP_STEPS`]). Refused if the difference does not validate.
    pub fn start(main: &Simulation, difference: Edit) -> Result<Self, ConfigError> {
        let config = with_difference(main.config(), &difference);
        config.validate()?;
        let capacity = main.history().capacity();
        let mut sim = Simulation::with_history(config, capacity)?;
        // A worker takes every step to now (it has no frame to keep short); the frames at most
        // MAX_CATCH_UP_STEPS now, and as many a frame after.
        let ahead = (main.time() / main.config().dt).round() as u64;
        let catching_up = CatchUp::start(sim.config(), capacity, ahead);
        if catching_up.is_none() {
            for _ in 0..(ahead as usize).min(MAX_CATCH_UP_STEPS) {
                if sim.step().is_err() {
                    break;
                }
            }
        }
        Ok(Self { sim, difference, synced: main.config().clone(), catching_up: CatchUpSlot(catching_up) })
    }

    /// The run from t = 0 being stepped in the page's workers, until its snapshot has arrived.
    pub fn catching_up(&self) -> Option<&CatchUp> {
        self.catching_up.0.as_ref()
    }

    /// Takes over the workers' run when it has arrived (restored from its snapshot); `true` while
    /// it has not. If they failed, the run is stepped in the frames from t = 0 instead.
    fn poll_catch_up(&mut self) -> bool {
        let Some(job) = self.catching_up.0.as_mut() else { return false };
        match job.poll() {
            Polled::Running => return true,
            Polled::Ready(sim) => self.sim = *sim,
            Polled::Failed(why) => log::warn!("the compared run is caught up in the frames: {why}"),
        }
        self.catching_up.0 = None;
        false
    }

    /// Brings the compared run to `main`'s time, after taking over any change of `main`'s
    /// settings (the difference kept). A change the compared run refuses leaves it as it was.
    /// While it is being caught up in the workers nothing else happens: the time the session ran
    /// on meanwhile, and a change of its settings, are taken over when the snapshot arrives.
    pub fn follow(&mut self, main: &Simulation) {
        if self.poll_catch_up() {
            return;
        }
        if main.config() != &self.synced {
            let config = with_difference(main.config(), &self.difference);
            if let Err(e) = self.sim.apply(config) {
                log::info!("the compared run keeps its settings: {e}");
            }
            self.synced = main.config().clone();
        }
        let dt = self.sim.config().dt;
        let mut budget = MAX_CATCH_UP_STEPS;
        while self.sim.time() < main.time() - 0.5 * dt && budget > 0 && self.sim.error().is_none() {
            if self.sim.step().is_err() {
                break;
            }
            budget -= 1;
        }
    }

    /// Starts the compared run over (the session restarted).
    pub fn restart(&mut self, main: &Simulation) {
        if let Ok(fresh) = Self::start(main, self.difference.clone()) {
            *self = fresh;
        }
    }

    /// The compared run.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The one setting it differs by.
    pub fn difference(&self) -> &Edit {
        &self.difference
    }

    /// The difference in words: `corrector.mode = wave_filter`.
    pub fn label(&self) -> String {
        format!("{} = {}", self.difference.key().name(), self.difference.value_text())
    }
}

/// `c` with `difference` applied.
fn with_difference(c: &ScenarioConfig, difference: &Edit) -> ScenarioConfig {
    let mut out = c.clone();
    difference.apply_to(&mut out);
    out
}

/// The mean and the spread of η − η* over a window, by running sums about the first sample (so
/// that positions of kilometres do not cost the spread its digits).
#[derive(Debug, Clone, Default)]
pub struct ErrorStats {
    n: f64,
    first: Option<Vector3<f64>>,
    sum: Vector3<f64>,
    sum_sq: Vector3<f64>,
}

impl ErrorStats {
    /// Takes in one error η − η*.
    pub fn add(&mut self, e: &Vector3<f64>) {
        let first = *self.first.get_or_insert(*e);
        let d = e - first;
        self.n += 1.0;
        self.sum += d;
        self.sum_sq += d.component_mul(&d);
    }

    /// The mean and the RMS about it (`None` before a sample).
    pub fn mean_and_rms(&self) -> Option<([f64; 3], [f64; 3])> {
        let first = self.first?;
        let m = self.sum / self.n;
        let var = (self.sum_sq / self.n - m.component_mul(&m)).map(|v| v.max(0.0).sqrt());
        Some(((first + m).into(), var.into()))
    }
}

/// What the comparison table shows of one run, over a window of its history.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunMeasures {
    /// The wave-band thrust: std of τ about its mean and trend \[N, N, N·m\].
    pub wave_band_std: Option<[f64; 3]>,
    /// The mean of η − η* \[m, m, rad\].
    pub error_mean: [f64; 3],
    /// The RMS of η − η* about its mean: the low-frequency position error \[m, m, rad\].
    pub error_rms: [f64; 3],
    /// The largest |η − η*| since the last event (set-point, sea, mode) \[m, m, rad\]; of two runs
    /// compared, since the newest event of either ([`measures_pair`]), so both read one window.
    pub largest_after_last_event: [f64; 3],
    /// The thrusters' wear Σ|Δu| per second, all six \[N/s\].
    pub wear_n_per_s: f64,
    /// The thrusters' mean power, all six \[kW\].
    pub power_kw: f64,
}

/// The measures of `sim` over its history since `from_s` (`None` before two samples there).
pub fn measures(sim: &Simulation, from_s: f64) -> Option<RunMeasures> {
    measures_with(sim, from_s, last_event_s(sim), &mut LargestSince::default())
}

/// The measures of a run and its compared run over the same windows: both since `from_s`, and
/// the largest error of both since the newest event of either. The compared run has its own
/// events (a run in `wave_filter` from t = 0 has no mode switch at 200 s): read since its own,
/// it would count its start-up from t = 0 (the set-point's 10 m / 20 m / 30° away) as drift.
pub fn measures_pair(
    this: &Simulation,
    other: &Simulation,
    from_s: f64,
    largest: &mut [LargestSince; 2],
) -> (Option<RunMeasures>, Option<RunMeasures>) {
    let event_s = last_event_s(this).max(last_event_s(other));
    let [a, b] = largest;
    (measures_with(this, from_s, event_s, a), measures_with(other, from_s, event_s, b))
}

/// The largest |η − η*| since a run's last event, carried from one measurement to the next so
/// that each reads only the samples that came since (the whole history is 65 536 samples: read
/// again twice a second it was most of a frame's cost with Compare on).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LargestSince {
    /// The last event it is since \[s\], and the newest sample read (its t and η: a run replaced
    /// by another, a restart or a link, no longer has that sample); `None`: nothing read yet.
    read: Option<(f64, f64, Vector3<f64>)>,
    largest: Vector3<f64>,
}

impl LargestSince {
    /// Reads the samples of `sim` not read yet (all since `event_s` if the event changed or the
    /// history no longer holds what was read, as after a restart).
    fn update(&mut self, sim: &Simulation, event_s: f64) -> Vector3<f64> {
        let history = sim.history();
        let same_run = |upto: f64, eta: &Vector3<f64>| {
            history.since(upto).next().is_some_and(|s| s.t == upto && s.eta == *eta)
        };
        let from = match self.read {
            Some((event, upto, eta)) if event == event_s && same_run(upto, &eta) => {
                // Samples at t > upto are new; the one at upto was read (max is idempotent anyway).
                upto
            }
            _ => {
                self.largest = Vector3::zeros();
                event_s
            }
        };
        for s in history.since(from) {
            let e = s.eta - s.eta_star;
            self.largest = self.largest.zip_map(&e, |m: f64, v: f64| m.max(v.abs()));
        }
        self.read = history.latest().map(|s| (event_s, s.t, s.eta));
        self.largest
    }
}

/// [`measures`], the largest error read since `event_s` and carried in `largest`.
pub fn measures_with(
    sim: &Simulation,
    from_s: f64,
    event_s: f64,
    largest: &mut LargestSince,
) -> Option<RunMeasures> {
    let history = sim.history();
    let latest = history.latest()?;
    let mut error = ErrorStats::default();
    let mut thrusters = ThrusterWindow::new(&sim.model().thrusters, from_s, f64::INFINITY, sim.config().dt);
    let mut n = 0usize;
    for s in history.since(from_s) {
        error.add(&(s.eta - s.eta_star));
        thrusters.add(s);
        n += 1;
    }
    let largest = largest.update(sim, event_s);
    if n < 2 {
        return None;
    }
    let (error_mean, error_rms) = error.mean_and_rms()?;
    let t = thrusters.measures();
    Some(RunMeasures {
        wave_band_std: sim.wave_band_std_since(from_s).map(Into::into),
        error_mean,
        error_rms,
        largest_after_last_event: largest.into(),
        wear_n_per_s: t.wear_n_per_s.iter().sum(),
        power_kw: t.power_kw.iter().sum(),
    })
    .filter(|_| latest.t >= from_s)
}

/// The time of the run's last event that changes what the loop holds: a mode switch, a new sea
/// frequency or set-point (0 if none).
pub fn last_event_s(sim: &Simulation) -> f64 {
    sim.events()
        .filter(|e| matches!(e.kind, EventKind::Mode(_) | EventKind::Omega(_) | EventKind::Setpoint(_)))
        .map(|e| e.t)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::CorrectorMode;
    use crate::sim::scenario::ModeSetting;

    fn paper1_at(t_s: f64) -> Simulation {
        let mut sim = Simulation::new(ScenarioConfig::paper1()).expect("paper1");
        while sim.time() < t_s {
            sim.step().expect("step");
        }
        sim
    }

    #[test]
    fn the_compared_run_is_the_same_sea_with_one_difference_and_follows_the_session() {
        let mut main = paper1_at(300.0);
        let mut c = Compare::start(&main, Edit::CorrectorMode(ModeSetting::WaveFilter)).expect("valid");
        assert_eq!(c.sim().time(), main.time(), "run up to the session's time");
        assert_eq!(c.sim().mode(), CorrectorMode::WaveFilter);
        assert_eq!(c.label(), "corrector.mode = wave_filter");
        let (a, b) = (main.last_sample().expect("a sample"), c.sim().last_sample().expect("a sample"));
        assert_eq!(a.eta_w, b.eta_w, "the same sea");
        // A new set-point on the session reaches the compared run; the difference stays.
        main.set_setpoint(15.0, 25.0, 30.0).expect("a set-point");
        for _ in 0..20 {
            main.step().expect("step");
        }
        c.follow(&main);
        assert_eq!(c.sim().time(), main.time());
        assert_eq!(c.sim().config().setpoints, main.config().setpoints);
        assert_eq!(c.sim().mode(), CorrectorMode::WaveFilter);
    }

    #[test]
    fn both_runs_read_their_largest_error_since_the_same_event() {
        // The session switches at 200 s; the compared run, wave_filter from t = 0, has no switch.
        let main = paper1_at(450.0);
        let c = Compare::start(&main, Edit::CorrectorMode(ModeSetting::WaveFilter)).expect("valid");
        assert_eq!((last_event_s(&main), last_event_s(c.sim())), (200.0, 0.0));
        let mut largest = <[LargestSince; 2]>::default();
        let (a, b) = measures_pair(&main, c.sim(), 400.0, &mut largest);
        let (a, b) = (a.expect("this run"), b.expect("the compared run"));
        // Since t = 0 the compared run's start-up, 10 m / 20 m / 30° from the set-point, counted.
        let own = measures(c.sim(), 400.0).expect("its own events");
        assert!(own.largest_after_last_event[1] > 10.0, "{own:?}");
        let largest_since = |sim: &Simulation, from: f64| {
            sim.history().since(from).fold([0.0f64; 3], |m, s| {
                let e = s.eta - s.eta_star;
                [m[0].max(e.x.abs()), m[1].max(e.y.abs()), m[2].max(e.z.abs())]
            })
        };
        assert_eq!(a.largest_after_last_event, largest_since(&main, 200.0));
        assert_eq!(b.largest_after_last_event, largest_since(c.sim(), 200.0));
        assert!(b.largest_after_last_event.iter().take(2).all(|m| *m < 5.0), "{b:?}");
    }

    #[test]
    fn the_measures_of_a_settled_run_are_finite_and_small() {
        let sim = paper1_at(480.0);
        let m = measures(&sim, 400.0).expect("measures");
        // Carried from one measurement to the next, the largest error is the one read at once.
        let mut fresh = Simulation::new(sim.config().clone()).expect("valid");
        let mut carried = LargestSince::default();
        let mut carried_m = None;
        while fresh.time() < sim.time() {
            for _ in 0..397 {
                if fresh.time() < sim.time() {
                    fresh.step().expect("no divergence");
                }
            }
            carried_m = measures_with(&fresh, 400.0, last_event_s(&fresh), &mut carried);
        }
        assert_eq!(carried_m.as_ref().map(|c| c.largest_after_last_event), Some(m.largest_after_last_event));
        assert!(m.error_rms.iter().all(|v| v.is_finite() && *v < 1.0), "{m:?}");
        // The dynamical corrector leaves about 1 kN of the 1.5 MN astatic wave thrust (FINDINGS 2).
        assert!(m.wave_band_std.is_some_and(|s| s[0] < 1e4), "the dynamical corrector: {m:?}");
        assert!(m.power_kw > 0.0 && m.wear_n_per_s >= 0.0);
    }
}
