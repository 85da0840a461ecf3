//! Progress of a long command: a bar on a terminal, and off a terminal (a log, a CI job, a pipe) a
//! line on stderr every few seconds, so that a long run is never silent.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use super::exit::say;

/// Seconds between two progress lines off a terminal (`DP_SIM_PROGRESS_SECONDS` overrides it:
/// `0` prints at every update, which the tests use to see the lines without waiting).
const LINE_EVERY: Duration = Duration::from_secs(5);

/// The progress of `total` units of work (steps).
pub(super) struct Progress {
    bar: indicatif::ProgressBar,
    line: Option<Lines>,
}

struct Lines {
    what: String,
    total: u64,
    every: Duration,
    last: Instant,
}

impl Progress {
    /// A bar on a terminal; else progress lines, for work worth reporting (more than
    /// `quiet_below` units) or when `DP_SIM_PROGRESS_SECONDS` asks for them.
    pub(super) fn new(what: &str, total: u64, quiet_below: u64) -> Self {
        let every = std::env::var("DP_SIM_PROGRESS_SECONDS").ok().and_then(|s| s.trim().parse::<f64>().ok());
        if std::io::stderr().is_terminal() {
            let bar = if total > quiet_below {
                indicatif::ProgressBar::new(total)
            } else {
                indicatif::ProgressBar::hidden()
            };
            return Self { bar, line: None };
        }
        let every = match every {
            Some(s) if s.is_finite() && s >= 0.0 => Some(Duration::from_secs_f64(s.min(3600.0))),
            _ => (total > quiet_below).then_some(LINE_EVERY),
        };
        let line = every.map(|every| Lines { what: what.to_string(), total, every, last: Instant::now() });
        Self { bar: indicatif::ProgressBar::hidden(), line }
    }

    /// The bar, to style it or give it a message.
    pub(super) fn bar(&self) -> &indicatif::ProgressBar {
        &self.bar
    }

    /// `done` units of `total` are done.
    pub(super) fn set(&mut self, done: u64) {
        self.bar.set_position(done);
        if let Some(l) = &mut self.line
            && l.last.elapsed() >= l.every
        {
            l.last = Instant::now();
            let pct = 100.0 * done as f64 / (l.total.max(1) as f64);
            say(&format!("progress: {} {done} of {} steps ({pct:.0} %)", l.what, l.total));
        }
    }

    /// Removes the bar.
    pub(super) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
