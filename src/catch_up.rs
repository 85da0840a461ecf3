//! A run brought from t = 0 to a time in the page's compute workers ([`crate::compute_pool`]),
//! for Compare's compared run and a share link's `t=`: the worker steps the scenario (the core at
//! opt-level 3, the page's frames untouched) and sends back the run's snapshot, which the page
//! restores ([`Simulation::restore`]): the same run, bit for bit, as stepping it in the frames.
//! Natively, and where workers cannot start, there is none and the caller steps in its frames.

use crate::compute_pool::{self, JobState, PoolJob};
use crate::sim::{ScenarioConfig, Simulation};

/// Fewer steps than this are taken at once in the frame that asks (a few milliseconds in the
/// page): a worker's round trip would only make the student wait longer.
pub const WORKER_MIN_STEPS: u64 = 4000;

/// A run of one configuration being stepped in a worker.
#[derive(Debug)]
pub struct CatchUp {
    job: PoolJob,
    config: ScenarioConfig,
    capacity: usize,
    target: u64,
    steps: u64,
}

/// A catch-up polled.
#[derive(Debug)]
pub enum Polled {
    /// Still stepping.
    Running,
    /// The run, restored at its target (or at its divergence before it).
    Ready(Box<Simulation>),
    /// The worker could not do it (the reason, for the log): step in the frames instead.
    Failed(String),
}

impl CatchUp {
    /// `config` run from t = 0 for `steps` steps, keeping `capacity` samples, on a worker; `None`
    /// without a pool, for fewer than [`WORKER_MIN_STEPS`], or for a scenario whose TOML does not
    /// read back to itself (a seed above 2⁶³).
    pub fn start(config: &ScenarioConfig, capacity: usize, steps: u64) -> Option<Self> {
        if steps < WORKER_MIN_STEPS || !compute_pool::available() {
            return None;
        }
        let toml = config.to_toml();
        if ScenarioConfig::from_toml(&toml).as_ref() != Ok(config) {
            return None;
        }
        let job = compute_pool::start_catch_up(&toml, capacity, steps)?;
        Some(Self { job, config: config.clone(), capacity, target: steps, steps: 0 })
    }

    /// Where it is: the snapshot restored once it has arrived.
    pub fn poll(&mut self) -> Polled {
        let Some(s) = self.job.catch_up() else {
            return Polled::Failed("the compute pool no longer knows the job".into());
        };
        self.steps = s.steps.min(self.target);
        match s.state {
            JobState::Running => Polled::Running,
            JobState::Done => {
                let Some(bytes) = self.job.take_snapshot() else {
                    return Polled::Failed("the worker's snapshot was already taken".into());
                };
                match Simulation::restore(self.config.clone(), &bytes) {
                    Ok(sim) if sim.history().capacity() == self.capacity => Polled::Ready(Box::new(sim)),
                    Ok(_) => Polled::Failed("the worker's run keeps another history length".into()),
                    Err(e) => Polled::Failed(e.to_string()),
                }
            }
            JobState::Cancelled => Polled::Failed("the job was cancelled".into()),
            JobState::Failed => Polled::Failed(s.error),
        }
    }

    /// The fraction of its steps done, in [0, 1].
    pub fn fraction(&self) -> f64 {
        self.steps as f64 / self.target.max(1) as f64
    }

    /// The steps it was asked for.
    pub fn target_steps(&self) -> u64 {
        self.target
    }

    /// The steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// A catch-up held by a value that is cloned (a session's copy, the undo of Reset all): the copy
/// has none, and catches up in its frames if it is ever used, so that a job is cancelled exactly
/// when its holder drops it.
#[derive(Debug, Default)]
pub struct CatchUpSlot(pub Option<CatchUp>);

impl Clone for CatchUpSlot {
    fn clone(&self) -> Self {
        Self(None)
    }
}
