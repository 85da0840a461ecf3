//! Interrupts during `dp-sim run`: SIGINT (Ctrl-C), SIGTERM and SIGHUP are caught (the
//! `signal-hook` crate) while the outputs are being written, so that the run stops at the next
//! step, removes its hidden temporary files, leaves the targets as they were and exits with the
//! conventional status 128 + the signal's number (130, 143, 129).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The signals caught: their number, and their name for the message.
#[cfg(unix)]
const SIGNALS: [(i32, &str); 3] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
    (signal_hook::consts::SIGHUP, "SIGHUP"),
];
#[cfg(not(unix))]
const SIGNALS: [(i32, &str); 2] =
    [(signal_hook::consts::SIGINT, "SIGINT"), (signal_hook::consts::SIGTERM, "SIGTERM")];

/// Catches the signals from [`Interrupt::catch`] to the end of the process: signal-hook cannot
/// give a signal its default action back, so the run looks at [`Interrupt::caught`] until it ends.
pub(super) struct Interrupt {
    caught: Arc<AtomicUsize>,
}

impl Interrupt {
    /// Starts catching. A signal that cannot be caught keeps its default (the process ends, and
    /// the temporary files stay): that is said, not fatal.
    pub(super) fn catch() -> Self {
        let caught = Arc::new(AtomicUsize::new(0));
        for (sig, name) in SIGNALS {
            let Ok(number) = usize::try_from(sig) else { continue };
            if let Err(e) = signal_hook::flag::register_usize(sig, Arc::clone(&caught), number) {
                super::say(&format!("note: cannot catch {name} ({e})"));
            }
        }
        Self { caught }
    }

    /// The signal caught so far, if any: its number and name.
    pub(super) fn caught(&self) -> Option<(i32, &'static str)> {
        let n = self.caught.load(Ordering::Relaxed);
        SIGNALS.iter().copied().find(|&(sig, _)| usize::try_from(sig).is_ok_and(|s| s == n))
    }
}
