//! The app's frames as a restart after an internal error needs them, GUI-free: whether a frame is
//! running (in the page a frame that traps never ends, which is how a trap without a panic is
//! told apart), the test hook that makes the next frame panic, and the settings the last frame
//! ended with (what the restart starts from). The app writes them, natively and in the page;
//! `window.dpLab` and the app's fault banner read them. One copy of each, per thread (the app and
//! its page run on one).

use std::cell::{Cell, RefCell};

use crate::sim::ScenarioConfig;

use crate::session::Session;

/// The settings a frame ended with.
#[derive(Debug, Clone, PartialEq)]
pub struct LastValid {
    /// The scenario.
    pub config: ScenarioConfig,
    /// The session's speed as it was (0 when paused).
    pub speed: f64,
    /// The speed the run button runs at.
    pub run_speed: f64,
}

/// The frame mark: plain cells, so that a panic or a trap in any borrow leaves them readable.
struct Mark {
    /// A frame began and has not ended.
    in_frame: Cell<bool>,
    /// The next frame panics (the test hook).
    panic_next_frame: Cell<bool>,
    /// What [`remember`] kept last.
    last: RefCell<Option<LastValid>>,
}

thread_local! {
    static MARK: Mark = const {
        Mark { in_frame: Cell::new(false), panic_next_frame: Cell::new(false), last: RefCell::new(None) }
    };
}

/// Marks an app frame as running until the returned guard is dropped (a frame that traps never
/// drops it); panics if [`arm_frame_panic`] asked for it. Call it in the frame, with the session
/// borrowed, so that the panic is one inside a frame.
#[must_use = "the frame counts as running until the guard is dropped"]
pub fn frame_begin() -> FrameGuard {
    let panic = MARK.with(|m| {
        m.in_frame.set(true);
        m.panic_next_frame.replace(false)
    });
    if panic {
        panic!(
            "a deliberate test panic inside an app frame (dpLab.__test_panic('frame'), app::arm_test_panic)"
        );
    }
    FrameGuard(())
}

/// See [`frame_begin`].
#[derive(Debug)]
pub struct FrameGuard(());

impl Drop for FrameGuard {
    fn drop(&mut self) {
        let _ = MARK.try_with(|m| m.in_frame.set(false));
    }
}

/// An app frame began and has not ended (in the page, after a trap: that frame trapped).
pub fn frame_running() -> bool {
    MARK.try_with(|m| m.in_frame.get()).unwrap_or(false)
}

/// Test hook: the next app frame panics while it holds the session (`dpLab.__test_panic('frame')`,
/// the native recovery tests).
#[doc(hidden)]
pub fn arm_frame_panic() {
    MARK.with(|m| m.panic_next_frame.set(true));
}

/// After a restart: no frame is running and no test panic is pending.
pub fn clear() {
    MARK.with(|m| {
        m.in_frame.set(false);
        m.panic_next_frame.set(false);
    });
}

/// Keeps a copy of the session's configuration and speeds, outside any borrow. The app calls it
/// at the end of each frame; every `dpLab` call too.
pub fn remember(session: &Session) {
    let config = session.sim().config();
    let _ = MARK.try_with(|m| {
        if let Ok(mut l) = m.last.try_borrow_mut() {
            match l.as_mut() {
                Some(last) => {
                    if &last.config != config {
                        last.config.clone_from(config);
                    }
                    last.speed = session.speed();
                    last.run_speed = session.run_speed();
                }
                None => {
                    *l = Some(LastValid {
                        config: config.clone(),
                        speed: session.speed(),
                        run_speed: session.run_speed(),
                    });
                }
            }
        }
    });
}

/// What [`remember`] kept last, if a frame or a call has ended.
pub fn last_valid() -> Option<LastValid> {
    MARK.try_with(|m| m.last.try_borrow().ok().and_then(|l| l.clone())).ok().flatten()
}
