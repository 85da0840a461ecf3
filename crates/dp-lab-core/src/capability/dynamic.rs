//! The dynamic capability rose: per direction θ, the largest constant load `d0 = F (cos θ, sin θ, 0)`
//! (body frame) that the closed loop of the scenario — its sea, corrector mode and estimator, with
//! `limited` thrusters and the scenario's failures — holds within a footprint
//! (`capability.footprint_m` of the set-point's position, `capability.footprint_deg` of its
//! heading) over the last third of a run of `capability.run_s`.
//!
//! **The run.** The load acts from t = 0, the set-point of t = 0 is held, and the run is
//! `capability.run_s` (900 s by default) instead of the scenario's t_end; its last third
//! [600, 900) s is judged. The length matters: under a constant load the paper's observer (its K1
//! is small) and the wave filter's integral action take several hundred seconds to settle, so a
//! 300 s run judged over [200, 300) measured how fast the load is taken up rather than whether it
//! is held: the dynamical corrector's rose ahead was 474 kN there and is 1 566 kN (98 % of the
//! thrusters' static 1 598 kN) over [600, 900) (docs/FINDINGS.md §13). A set-point change in the
//! run would be judged as drift, hence the one set-point. A run is stopped as soon as the judged
//! part leaves the footprint (or diverges).
//!
//! **The search.** Bisection on F in [0, 1.1 × the static capability of the same thrusters] (the
//! linear programme of [`super::lp_capability`], with the scenario's failed thrusters off): the
//! closed loop cannot balance more than the thrusters can produce, so above it the ship drifts.
//! It stops when the bracket is within 2 % of its top and reports the largest F held. Bisection
//! assumes that a held load stays held when it is reduced: true of the steady offset (the thrust
//! margin shrinks as F grows, and the offset with it grows), not exactly of the transients and
//! the saturation by the waves, which are the same for every F; so near the edge the answer is
//! the edge to 2 %, not a proof that no larger F in the bracket is held.
//!
//! The runs are independent. [`DynamicCapability`] steps them one after another within a step
//! budget, so a single-threaded page can spread them over frames (drop it to cancel); a native
//! driver runs the [`DirectionSearch`]es in parallel.

use crate::error::ConfigError;
use crate::scenario::ScenarioConfig;
use crate::scenario::validate::bounds::LOAD_FORCE_N;
use crate::schedule::Schedule;
use crate::simulation::Simulation;
use crate::thrusters::{N_THRUSTERS, ThrusterModel, Thrusters};

use super::{direction, lp_capability, with_off};

/// The bracket's top as a multiple of the static capability.
pub const BRACKET: f64 = 1.1;
/// The bisection stops when the bracket is within this fraction of its top.
pub const TOLERANCE: f64 = 0.02;
/// Runs of one bisection: ⌈log₂(1/TOLERANCE)⌉ + 1 for a result near the top (fewer below).
pub const RUNS_PER_DIRECTION: u64 = 7;

/// The scenario of one run: `limited` thrusters, the load F d(θ) from t = 0, the set-point of
/// t = 0 held, `t_end = run_s`.
pub fn trial_config(base: &ScenarioConfig, theta_deg: f64, load_n: f64) -> ScenarioConfig {
    let mut c = base.clone();
    c.thrusters.model = ThrusterModel::Limited;
    c.setpoints = Schedule::constant(base.setpoint_at(0.0));
    let d = direction(theta_deg) * load_n.clamp(0.0, LOAD_FORCE_N);
    c.load.d0 = [d.x, d.y, 0.0];
    c.t_end = c.capability.run_s;
    c
}

/// The static capability that bounds the search in direction θ: the linear programme over the
/// thrusters left by `thrusters.failed`.
pub fn static_bound(c: &ScenarioConfig, theta_deg: f64) -> Result<f64, ConfigError> {
    let th = Thrusters::from_config(&c.thrusters)?;
    let off: [bool; N_THRUSTERS] = std::array::from_fn(|i| c.thrusters.failed.contains(&(i as u32 + 1)));
    Ok(lp_capability(&with_off(&th, &off), &direction(theta_deg)))
}

/// One run being judged.
#[derive(Debug, Clone)]
struct Trial {
    sim: Simulation,
    load_n: f64,
    steps: u64,
    judge_from_s: f64,
    footprint_m: f64,
    footprint_rad: f64,
}

impl Trial {
    fn new(base: &ScenarioConfig, theta_deg: f64, load_n: f64) -> Result<Self, ConfigError> {
        let c = trial_config(base, theta_deg, load_n);
        let (steps, judge_from_s) = (c.steps(), c.end_time() * 2.0 / 3.0);
        let (footprint_m, footprint_rad) =
            (c.capability.footprint_m, c.capability.footprint_deg.to_radians());
        Ok(Self {
            sim: Simulation::with_history(c, 1)?,
            load_n,
            steps,
            judge_from_s,
            footprint_m,
            footprint_rad,
        })
    }

    /// Up to `budget` steps; `Some(held)` once judged. Returns the steps taken too.
    fn advance(&mut self, budget: u64) -> (u64, Option<bool>) {
        let mut used = 0;
        while used < budget {
            if self.sim.step_index() >= self.steps {
                return (used, Some(true));
            }
            used += 1;
            let Ok(s) = self.sim.step() else { return (used, Some(false)) };
            if s.t < self.judge_from_s {
                continue;
            }
            let e = s.eta - s.eta_star;
            let heading = libm::remainder(e.z, std::f64::consts::TAU);
            if e.x.hypot(e.y) > self.footprint_m || heading.abs() > self.footprint_rad {
                return (used, Some(false));
            }
        }
        (used, None)
    }
}

/// The bisection in one direction.
#[derive(Debug, Clone)]
pub struct DirectionSearch {
    base: ScenarioConfig,
    /// The direction θ \[deg\].
    pub theta_deg: f64,
    /// The static capability bounding it \[N\].
    pub static_n: f64,
    lo: f64,
    hi: f64,
    trial: Option<Trial>,
    /// Runs finished.
    pub runs: u64,
}

impl DirectionSearch {
    /// The search in direction θ of the scenario `base` (checked by building its first run).
    pub fn new(base: &ScenarioConfig, theta_deg: f64) -> Result<Self, ConfigError> {
        let static_n = static_bound(base, theta_deg)?;
        Simulation::with_history(trial_config(base, theta_deg, 0.0), 1)?;
        let hi = (BRACKET * static_n).min(LOAD_FORCE_N);
        Ok(Self { base: base.clone(), theta_deg, static_n, lo: 0.0, hi, trial: None, runs: 0 })
    }

    /// Finished: the bracket is within [`TOLERANCE`] of its top.
    pub fn done(&self) -> bool {
        self.hi - self.lo <= TOLERANCE * self.hi
    }

    /// The largest load held \[N\], once [`DirectionSearch::done`].
    pub fn result_n(&self) -> Option<f64> {
        self.done().then_some(self.lo)
    }

    /// Runs up to `budget` steps; returns the steps taken.
    pub fn advance(&mut self, budget: u64) -> u64 {
        let mut used = 0;
        while used < budget && !self.done() {
            if self.trial.is_none() {
                let mid = 0.5 * (self.lo + self.hi);
                match Trial::new(&self.base, self.theta_deg, mid) {
                    Ok(t) => self.trial = Some(t),
                    Err(_) => {
                        self.hi = mid;
                        continue;
                    }
                }
            }
            let Some(trial) = self.trial.as_mut() else { break };
            let (n, verdict) = trial.advance(budget - used);
            used += n;
            if let Some(held) = verdict {
                let load = trial.load_n;
                if held {
                    self.lo = load
                } else {
                    self.hi = load
                }
                self.trial = None;
                self.runs += 1;
            }
        }
        used
    }
}

/// Progress of a [`DynamicCapability`] job.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobProgress {
    /// Directions finished.
    pub directions_done: usize,
    /// Directions in all.
    pub directions: usize,
    /// An estimate of the fraction done, in [0, 1].
    pub fraction: f64,
}

/// Every direction's search, stepped in turn within a budget (the page's way: a few thousand
/// steps a frame). Dropping it cancels it.
#[derive(Debug, Clone)]
pub struct DynamicCapability {
    searches: Vec<DirectionSearch>,
}

impl DynamicCapability {
    /// For the directions θ \[deg\] of the scenario `base`.
    pub fn new(base: &ScenarioConfig, theta_deg: &[f64]) -> Result<Self, ConfigError> {
        let searches = theta_deg.iter().map(|&t| DirectionSearch::new(base, t)).collect::<Result<_, _>>()?;
        Ok(Self { searches })
    }

    /// The searches, for a driver that runs them in parallel.
    pub fn into_searches(self) -> Vec<DirectionSearch> {
        self.searches
    }

    /// Takes up to `budget_steps` steps of the first unfinished searches.
    pub fn advance(&mut self, budget_steps: u64) -> JobProgress {
        let mut left = budget_steps;
        for s in self.searches.iter_mut().filter(|s| !s.done()) {
            if left == 0 {
                break;
            }
            left -= s.advance(left).min(left);
        }
        self.progress()
    }

    /// How far it is.
    pub fn progress(&self) -> JobProgress {
        let directions = self.searches.len();
        let directions_done = self.searches.iter().filter(|s| s.done()).count();
        let runs: u64 =
            self.searches.iter().map(|s| if s.done() { RUNS_PER_DIRECTION } else { s.runs }).sum();
        let fraction = (runs as f64 / (RUNS_PER_DIRECTION * directions.max(1) as u64) as f64).min(1.0);
        JobProgress {
            directions_done,
            directions,
            fraction: if directions_done == directions { 1.0 } else { fraction },
        }
    }

    /// The largest load held per direction \[N\] (`None` while that direction runs).
    pub fn results_n(&self) -> Vec<Option<f64>> {
        self.searches.iter().map(DirectionSearch::result_n).collect()
    }
}
