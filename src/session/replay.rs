//! A share link's `t=` replayed in the page's compute workers ([`crate::catch_up`]): the session
//! holds the link's run at t = 0, paused, while a worker steps it to t; the snapshot restored,
//! the run is paused at t as a replay in the frames leaves it, then the link's `compare=` and
//! `speed=` are taken. Any other run (a preset, an import, another link, a restart) or an edit of
//! the waiting run drops the replay, which cancels its job.

use super::Session;
use crate::catch_up::{CatchUp, CatchUpSlot, Polled};
use crate::sim::{Edit, ScenarioConfig};

/// The replay and what the link does after it.
#[derive(Debug, Clone, Default)]
pub(super) struct Replay {
    job: CatchUpSlot,
    /// The link's configuration: an edit of the waiting run drops the replay.
    of: Option<ScenarioConfig>,
    compare: Option<Edit>,
    speed: Option<f64>,
}

impl Session {
    /// The link's replay to its `t=` in the workers, while it runs.
    pub fn replaying(&self) -> Option<&CatchUp> {
        self.replay.job.0.as_ref()
    }

    /// Starts the replay of `steps` steps of the run now (the link's, at t = 0) in the workers;
    /// `false` (nothing started) without them or for a short replay.
    pub(super) fn replay_in_workers(
        &mut self,
        steps: usize,
        compare: Option<Edit>,
        speed: Option<f64>,
    ) -> bool {
        let cap = self.sim.history().capacity();
        let Some(job) = CatchUp::start(self.sim.config(), cap, steps as u64) else { return false };
        self.replay =
            Replay { job: CatchUpSlot(Some(job)), of: Some(self.sim.config().clone()), compare, speed };
        true
    }

    /// A speed chosen while the link's run is replayed (Run pressed, a speed picked, `dpLab.speed`)
    /// is the one taken when it lands, instead of the link's `speed=`.
    pub(super) fn replay_takes_speed(&mut self, speed: f64) {
        if self.replay.job.0.is_some() {
            self.replay.speed = Some(speed);
        }
    }

    /// Takes over what arrived from the workers: a link's replayed run, a compared run caught
    /// up. `true` while the link's replay runs (the run waits for it).
    pub(super) fn poll_workers(&mut self) -> bool {
        if self.poll_replay() {
            return true;
        }
        if let Some(c) = self.compare.as_mut()
            && c.catching_up().is_some()
        {
            c.follow(&self.sim);
        }
        false
    }

    /// Takes over the replayed run when it has arrived (if the workers failed, it is replayed in
    /// this frame as without them); `true` while it has not.
    fn poll_replay(&mut self) -> bool {
        let Some(job) = self.replay.job.0.as_mut() else { return false };
        if self.replay.of.as_ref() != Some(self.sim.config()) {
            // The student changed the waiting run: it is theirs from t = 0.
            self.replay = Replay::default();
            return false;
        }
        let target = job.target_steps();
        let polled = job.poll();
        if matches!(polled, Polled::Running) {
            return true;
        }
        let then = std::mem::take(&mut self.replay);
        match polled {
            Polled::Ready(sim) => self.sim = *sim,
            _ => {
                if let Polled::Failed(why) = polled {
                    log::warn!("the link's t= is replayed in the frames: {why}");
                }
                self.steps(target as usize);
            }
        }
        // A failure made at t (a click at t, then Copy link at t) is a row due at t: shown now.
        self.sim.hold_failures_now();
        if let Some(d) = then.compare
            && let Err(e) = self.start_compare(d)
        {
            self.notice = format!("The link's compare= was not used: {e}");
        }
        match then.speed {
            Some(s) => self.speed_to(s),
            None => self.speed = 0.0,
        }
        false
    }
}
