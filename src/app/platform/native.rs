//! What the app's frames do in the native window; the page's side is `web.rs`, with the same
//! names (the start-up marks and the polling of a paused app are the page's alone).

use std::time::Duration;

/// A paused window repaints on input alone: nothing else changes its session.
pub const PAUSED_REPAINT: Option<Duration> = None;

/// The window's frame statistics are on request (`DP_LAB_FRAME_STATS=1`).
pub const FRAME_STATS_ALWAYS: bool = false;

/// Steps of the dynamic rose's search per frame: about 2.5 ms natively, so that a frame's `ui()`
/// stays within 4 ms.
pub const ROSE_STEPS_PER_FRAME: u64 = 1200;

/// At the start of every frame's `ui()`: nothing in the window (the page marks its first paint).
pub fn frame_begins(_ctx: &egui::Context) {}

/// At the end of every frame's `ui()`: nothing in the window (the page marks its first frame).
pub fn frame_ended() {}
