//! A simulation advanced in wall-clock time at a chosen speed: what the GUI and the browser API
//! drive. It never reads a clock: the caller passes the elapsed wall time of each frame, and the
//! session turns it into a whole number of fixed steps (the remainder is carried to the next frame).
//!
//! [`Session::state`] is the report shared by the GUI's readouts and `window.dpLab.state()`.

mod lesson_run;
mod replay;
mod report;
mod rose;

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::rc::Rc;

pub use lesson_run::{ANSWERS_CSV_HEADER, AnswerRecord, Grade, LessonRun};
pub use report::{CatchUpReport, CompareReport, StateReport};
pub use rose::{DynamicRose, FRAME_DIRECTIONS, WORKER_DIRECTIONS};

use crate::compare::Compare;
use crate::export::ExportKind;
use crate::sim::{ConfigError, CorrectorMode, Edit, Key, ScenarioConfig, Simulation};

/// Speeds offered to the user: simulated seconds per wall-clock second, from slow motion (0.25×,
/// for a classroom) up; `f64::INFINITY` means as fast as the per-frame step budget allows.
pub const SPEEDS: [f64; 6] = [0.0, 0.25, 1.0, 10.0, 100.0, f64::INFINITY];

/// The index of 1× in [`SPEEDS`], the default running speed.
pub const SPEED_1X: usize = 2;

/// Steps a single frame may take, whatever the speed: keeps a frame inside its budget
/// (about 2 µs a step, so 4000 steps ≈ 8 ms natively).
pub const MAX_STEPS_PER_FRAME: usize = 4000;

pub use crate::run_limits::{MAX_SPEED, ZOOM_RANGE};

/// Export requests a session holds until the app's next frame: more are refused, so that a
/// script that asks in a loop without an app cannot grow the queue.
pub const MAX_EXPORT_REQUESTS: usize = 16;

/// A session shared by the app and (on the web) the browser API `window.dpLab`.
pub type SharedSession = Rc<RefCell<Session>>;

/// Wave periods over which the wave-frequency thrust amplitude is fitted for the live readout.
pub const FIT_PERIODS: f64 = 4.0;

/// A simulation with a speed and a step accumulator.
#[derive(Debug, Clone)]
pub struct Session {
    sim: Simulation,
    speed: f64,
    /// The speed Run resumes at: the last positive speed of [`SPEEDS`] that was set (1× at
    /// first). The one record of the chosen speed: the GUI's toolbar and saved state read it.
    run_speed: f64,
    carry_steps: f64,
    /// See [`StateReport::notice`].
    notice: String,
    /// Exports asked for (by the browser API) that the app carries out at its next frame.
    exports: Vec<ExportKind>,
    /// The presentation zoom of the app's text and widgets (1 = normal), as links carry it.
    zoom: f32,
    /// The compared run, if Compare is on ([`crate::compare`]).
    compare: Option<Compare>,
    /// How many times the run was replaced ([`Session::run`]).
    run: u64,
    /// The keys a lesson's step locks or hides ([`Session::set_lesson_locks`]): no edit reaches
    /// them, whoever sends it (the controls, `dpLab.set`). A replaced run drops them.
    lesson_locks: BTreeSet<Key>,
    /// The dynamic capability rose of the scenario, if started ([`Session::start_rose`]).
    rose: rose::RoseSlot,
    /// That long computations run in the frames, for the app's notices (once).
    compute_notice: Option<String>,
    compute_notice_said: bool,
    /// Where a lesson's step pauses its run ([`LessonRun`]): (the run, the time \[s\]); running
    /// stops there once, and only in that run.
    pause_at: Option<(u64, f64)>,
    /// A link's replay to its `t=` in the page's workers, and what the link does after it.
    replay: replay::Replay,
}

impl Session {
    /// A session on a validated configuration, running at 1×.
    pub fn new(config: ScenarioConfig) -> Result<Self, ConfigError> {
        Ok(Self {
            sim: Simulation::new(config)?,
            speed: 1.0,
            run_speed: 1.0,
            carry_steps: 0.0,
            notice: String::new(),
            exports: Vec::new(),
            zoom: 1.0,
            compare: None,
            run: 0,
            lesson_locks: BTreeSet::new(),
            rose: rose::RoseSlot::default(),
            compute_notice: None,
            compute_notice_said: false,
            pause_at: None,
            replay: replay::Replay::default(),
        })
    }

    /// Which run this is: a count of the runs replaced by another set-up (a preset, a link, an
    /// import), not of restarts or edits, so that what was set up for a run (a guided
    /// experiment's guide) can tell that its run is gone, whoever replaced it.
    pub fn run(&self) -> u64 {
        self.run
    }

    /// The presentation zoom (1 = normal): egui's zoom factor, in links as `zoom=`.
    pub fn zoom(&self) -> f32 {
        self.zoom
    }

    /// Sets the presentation zoom; outside [`ZOOM_RANGE`] it is refused.
    pub fn set_zoom(&mut self, zoom: f32) -> Result<(), ConfigError> {
        if !ZOOM_RANGE.contains(&zoom) {
            return Err(ConfigError::invalid("zoom", "must be in [0.5, 3] (1 = normal)", f64::from(zoom)));
        }
        self.zoom = zoom;
        Ok(())
    }

    /// A session on a preset (`paper1`, `paper2`, `jonswap`).
    pub fn preset(name: &str) -> Result<Self, ConfigError> {
        Self::new(ScenarioConfig::preset(name)?)
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// The simulation, to apply changes.
    pub fn sim_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }

    /// Simulated seconds per wall second (0 = paused, ∞ = as fast as possible).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Sets the speed; negative or NaN is refused.
    pub fn set_speed(&mut self, speed: f64) -> Result<(), ConfigError> {
        if !crate::run_limits::speed_accepted(speed) {
            return Err(ConfigError::invalid(
                "speed",
                format!("must be ≥ 0 (0 pauses) and ≤ {MAX_SPEED:e}, or infinity (as fast as possible)"),
                speed,
            ));
        }
        self.speed_to(speed);
        self.replay_takes_speed(speed);
        self.carry_steps = 0.0;
        Ok(())
    }

    /// Sets a speed already checked, and remembers it as the running speed if it is one of
    /// [`SPEEDS`].
    fn speed_to(&mut self, speed: f64) {
        self.speed = speed;
        if speed > 0.0 && SPEEDS.contains(&speed) {
            self.run_speed = speed;
        }
    }

    /// The speed Run resumes at (a positive speed of [`SPEEDS`]).
    pub fn run_speed(&self) -> f64 {
        self.run_speed
    }

    /// Pauses, or runs at [`Self::run_speed`] if paused.
    pub fn toggle_run(&mut self) {
        let speed = if self.speed > 0.0 { 0.0 } else { self.run_speed };
        self.speed_to(speed);
        self.replay_takes_speed(speed);
        self.carry_steps = 0.0;
    }

    /// Advancing: speed > 0 and no divergence.
    pub fn running(&self) -> bool {
        self.speed > 0.0 && self.sim.error().is_none()
    }

    /// Advances by the steps that `wall_dt_s` of wall time is worth at the current speed, at most
    /// `max_steps`. Returns the steps taken. A divergence pauses the session (the error stays in
    /// [`Simulation::error`]).
    pub fn advance(&mut self, wall_dt_s: f64, max_steps: usize) -> usize {
        // A run arriving from the workers is taken over also while paused.
        if self.poll_workers() {
            return 0;
        }
        if !(self.running() && wall_dt_s.is_finite() && wall_dt_s > 0.0) {
            return 0;
        }
        let wanted = if self.speed.is_infinite() {
            max_steps as f64
        } else {
            self.carry_steps + self.speed * wall_dt_s / self.sim.config().dt
        };
        let mut n = (wanted.floor() as usize).min(max_steps);
        // Do not pile up work the frame budget could not do: a slow frame must not cause a burst.
        self.carry_steps = if n == max_steps { 0.0 } else { wanted - n as f64 };
        if let Some((run, p)) = self.pause_at
            && run == self.run
        {
            let left = ((p - self.sim.time()) / self.sim.config().dt).round();
            if left <= n as f64 {
                // A lesson's pause: stop on its sample, once (Run then goes on).
                n = left.max(0.0) as usize;
                self.pause_at = None;
                self.speed = 0.0;
                self.carry_steps = 0.0;
            }
        }
        self.steps(n)
    }

    /// Takes `n` steps now (also when paused); stops early at a divergence.
    pub fn steps(&mut self, n: usize) -> usize {
        if self.replaying().is_some() {
            return 0;
        }
        let mut taken = n;
        for i in 0..n {
            if self.sim.step().is_err() {
                self.speed = 0.0;
                taken = i;
                break;
            }
        }
        if let Some(c) = self.compare.as_mut() {
            c.follow(&self.sim);
        }
        taken
    }

    /// The compared run, if Compare is on.
    pub fn compare(&self) -> Option<&Compare> {
        self.compare.as_ref()
    }

    /// Starts Compare: a second run of this scenario and sea with `difference`, from t = 0 up to
    /// now ([`Compare::start`]). Refused (and Compare left as it was) if the difference does not
    /// validate.
    pub fn start_compare(&mut self, difference: Edit) -> Result<(), ConfigError> {
        self.compare = Some(Compare::start(&self.sim, difference)?);
        Ok(())
    }

    /// Stops Compare.
    pub fn stop_compare(&mut self) {
        self.compare = None;
    }

    /// Sets one dotted configuration key from text (the CLI vocabulary); a key the lesson's
    /// step locks is refused.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let parsed = Key::parse(key)?;
        if self.lesson_locks.contains(&parsed) {
            return Err(ConfigError::BadValue {
                key: parsed,
                value: crate::sim::error::clip(value.trim(), 60),
                reason: "the lesson's step locks it: leave the lesson to change it".into(),
            });
        }
        self.sim.set(key, value)
    }

    /// The keys a lesson's step locks or hides, which no edit may reach (empty outside a lesson).
    pub fn set_lesson_locks(&mut self, keys: impl IntoIterator<Item = Key>) {
        self.lesson_locks = keys.into_iter().collect();
    }

    /// Whether a lesson's step locks the key.
    pub fn is_locked(&self, key: Key) -> bool {
        self.lesson_locks.contains(&key)
    }

    /// Loads a preset and restarts on it; the speed is kept.
    pub fn load_preset(&mut self, name: &str) -> Result<(), ConfigError> {
        let cap = self.sim.history().capacity();
        self.sim = Simulation::with_history(ScenarioConfig::preset(name)?, cap)?;
        self.replay = replay::Replay::default();
        self.carry_steps = 0.0;
        self.compare = None;
        self.run += 1;
        self.lesson_locks.clear();
        Ok(())
    }

    /// Restarts at t = 0 with the current configuration.
    pub fn reset(&mut self) {
        self.replay = replay::Replay::default();
        self.sim.reset();
        self.carry_steps = 0.0;
        if let Some(c) = self.compare.as_mut() {
            c.restart(&self.sim);
        }
    }

    /// The active mode.
    pub fn mode(&self) -> CorrectorMode {
        self.sim.mode()
    }
}

// --- share links, imports and export requests ----------------------------------------------------

impl Session {
    /// Opens a share link ([`crate::link::open`]): a fresh run on its configuration (its preset
    /// with a notice when the link is bad), run to its `t=` and paused there, at its `speed=`.
    /// Returns the notice (empty for a good link), which [`Session::state`] also reports.
    pub fn open_link(&mut self, text: &str) -> String {
        let opened = crate::link::open(text);
        self.replay = replay::Replay::default();
        let cap = self.sim.history().capacity();
        match Simulation::with_history(opened.config, cap) {
            Ok(sim) => {
                self.sim = sim;
                self.run += 1;
                self.lesson_locks.clear();
            }
            // Validated by the link; a failure of the initial tuning keeps the current run.
            Err(e) => {
                self.notice = format!("The link was not used: {e}");
                return self.notice.clone();
            }
        }
        self.carry_steps = 0.0;
        self.notice = opened.notice;
        if let Some(t) = opened.t_s {
            // Bounded by the link (at most `link::MAX_START_STEPS`); `as` saturates.
            let n = (t / self.sim.config().dt).round() as usize;
            self.speed = 0.0;
            if !self.replay_in_workers(n, opened.compare.clone(), opened.speed) {
                self.steps(n);
                // A failure made at t (a click at t, then Copy link at t) is a row due at t: shown
                // now, not at the next step.
                self.sim.hold_failures_now();
            }
        }
        if let Some(z) = opened.zoom {
            self.zoom = z;
        }
        self.compare = None;
        if self.replaying().is_some() {
            // Compare and the speed follow the replay ([`Session::poll_replay`]).
            return self.notice.clone();
        }
        if let Some(d) = opened.compare
            && let Err(e) = self.start_compare(d)
        {
            self.notice = format!("The link's compare= was not used: {e}");
        }
        match opened.speed {
            Some(s) => self.speed_to(s),
            None if opened.t_s.is_some() => self.speed = 0.0,
            None => {}
        }
        self.notice.clone()
    }

    /// The fragment of the share link of this session ([`crate::link::fragment`]): its
    /// configuration, its speed when running at other than 1×, and the time if `with_time`.
    pub fn link(&self, with_time: bool) -> String {
        let speed = (self.speed > 0.0 && self.speed != 1.0).then_some(self.speed);
        let mut fragment =
            crate::link::fragment(self.sim.config(), with_time.then(|| self.sim.time()), speed);
        if self.zoom != 1.0 {
            fragment.push_str(&format!("&zoom={}", self.zoom));
        }
        fragment.push_str(&self.compare_param());
        fragment
    }

    /// `&compare=KEY:VALUE` of the compared run, or nothing without one.
    pub(crate) fn compare_param(&self) -> String {
        self.compare.as_ref().map_or_else(String::new, |c| {
            format!(
                "&compare={}:{}",
                c.difference().key().name(),
                crate::link::encode_value(&c.difference().value_text())
            )
        })
    }

    /// Imports a TOML scenario (a full file as exported, or a partial one laid over `paper1`, as
    /// `dp-sim run --config` reads it), validated; restarts at t = 0 on it, keeping the speed.
    /// On error (naming the key and line) nothing changes.
    pub fn import_toml(&mut self, text: &str) -> Result<(), ConfigError> {
        let config = ScenarioConfig::from_toml(text)?;
        self.sim = Simulation::with_history(config, self.sim.history().capacity())?;
        self.replay = replay::Replay::default();
        self.carry_steps = 0.0;
        self.run += 1;
        self.lesson_locks.clear();
        self.notice.clear();
        Ok(())
    }

    /// See [`StateReport::notice`].
    pub fn notice(&self) -> &str {
        &self.notice
    }

    /// Sets (or, with `""`, clears) the notice.
    pub fn set_notice(&mut self, notice: impl Into<String>) {
        self.notice = notice.into();
    }

    /// Asks for an export, which the app carries out at its next frame (the browser API's
    /// `dpLab.export`); refused when [`MAX_EXPORT_REQUESTS`] are already waiting.
    pub fn request_export(&mut self, kind: ExportKind) -> Result<(), String> {
        if self.exports.len() >= MAX_EXPORT_REQUESTS {
            return Err(format!(
                "error: export: {MAX_EXPORT_REQUESTS} exports are already waiting for the app's next frame"
            ));
        }
        self.exports.push(kind);
        Ok(())
    }

    /// The exports asked for since the last call, oldest first.
    pub fn take_export_requests(&mut self) -> Vec<ExportKind> {
        std::mem::take(&mut self.exports)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_time_becomes_whole_steps_with_carry() {
        let mut s = Session::preset("paper1").expect("preset");
        // 1× at dt = 0.05: 0.03 s of wall time is 0.6 step; two frames make one step.
        assert_eq!(s.advance(0.03, 100), 0);
        assert_eq!(s.advance(0.03, 100), 1);
        s.set_speed(100.0).expect("speed");
        assert_eq!(s.advance(0.1, 1000), 200);
        assert_eq!(s.advance(0.1, 50), 50, "capped by the frame budget");
        s.set_speed(0.0).expect("pause");
        assert_eq!(s.advance(1.0, 1000), 0);
        assert!(!s.state().running);
        assert!(s.set_speed(-1.0).is_err());
    }

    #[test]
    fn a_link_opens_its_scenario_paused_at_its_time() {
        let mut s = Session::preset("paper1").expect("preset");
        let notice = s.open_link("#preset=paper2&wave.noise=0.3&t=2.5");
        assert_eq!(notice, "");
        assert_eq!((s.sim().config().name.as_str(), s.sim().config().wave.noise), ("paper2", 0.3));
        assert_eq!((s.sim().step_index(), s.speed()), (50, 0.0));
        assert_eq!(s.link(false), "preset=paper2&wave.noise=0.3");
        assert_eq!(s.link(true), "preset=paper2&wave.noise=0.3&t=2.5");
        s.open_link("preset=paper1&speed=10");
        assert_eq!(
            (s.sim().step_index(), s.speed(), s.link(false).as_str()),
            (0, 10.0, "preset=paper1&speed=10")
        );
        let notice = s.open_link("preset=paper2&wave.noise=-1");
        assert!(notice.contains("wave.noise"), "{notice}");
        assert_eq!(s.state().notice, notice);
        assert_eq!(s.sim().config(), &ScenarioConfig::paper2());
    }

    #[test]
    fn run_resumes_at_the_last_speed_chosen_from_the_list() {
        let mut s = Session::preset("paper1").expect("preset");
        assert_eq!(s.run_speed(), 1.0);
        s.set_speed(10.0).expect("10×");
        s.toggle_run();
        assert_eq!((s.speed(), s.run_speed()), (0.0, 10.0), "paused, 10× kept");
        // A speed off the list (the browser API's) runs, but Run resumes at the listed one.
        s.set_speed(5.0).expect("5×");
        s.set_speed(0.0).expect("pause");
        s.toggle_run();
        assert_eq!(s.speed(), 10.0);
        s.open_link("preset=paper1&speed=100");
        assert_eq!((s.speed(), s.run_speed()), (100.0, 100.0), "a link's speed is chosen too");
    }

    #[test]
    fn export_requests_wait_in_order_and_are_bounded() {
        let mut s = Session::preset("paper1").expect("preset");
        s.request_export(ExportKind::Toml).expect("first");
        s.request_export(ExportKind::CsvAll).expect("second");
        assert_eq!(s.take_export_requests(), vec![ExportKind::Toml, ExportKind::CsvAll]);
        assert!(s.take_export_requests().is_empty(), "taken once");
        for _ in 0..MAX_EXPORT_REQUESTS {
            s.request_export(ExportKind::Png).expect("within the bound");
        }
        let e = s.request_export(ExportKind::Png).expect_err("over the bound");
        assert!(e.contains("export"), "{e}");
    }
}
