//! What the app's frames do in the page (wasm32): the start-up marks the browser suite times, a
//! paused app looking at the session a few times a second, the frame statistics kept always, the
//! dynamic rose's budget a frame. The window's side is `native.rs`, with the same names; the
//! app's module picks one (`#[path]`), so no other file of the app asks for the target.

use std::time::Duration;

/// A paused app repaints this often: the browser API may change the session between frames.
pub const PAUSED_REPAINT: Option<Duration> = Some(Duration::from_millis(250));

/// The page keeps its frame statistics always (`dpLab.frameStats()`).
pub const FRAME_STATS_ALWAYS: bool = true;

/// Steps of the dynamic rose's search per frame in the page: about 3 ms (the core's speed in the
/// page is a third of native), so that a frame's `ui()` stays within 4 ms.
pub const ROSE_STEPS_PER_FRAME: u64 = 400;

/// `performance.mark("dp-lab-first-paint")` once per page, in the first pass of egui's second
/// frame: the first was painted at the end of its animation frame, and the browser has read its
/// canvas back for the compositor before it runs the next one, so this is when the first frame
/// was handed to the screen, tessellation and software WebGL included. (Not the second call of
/// `ui()`: egui may run a frame's UI twice, a sizing pass, as it does in the first frame.)
pub fn frame_begins(ctx: &egui::Context) {
    static ONCE: std::sync::Once = std::sync::Once::new();
    if ctx.cumulative_frame_nr() >= 1 {
        ONCE.call_once(|| {
            if let Some(p) = web_sys::window().and_then(|w| w.performance()) {
                let _ = p.mark("dp-lab-first-paint");
            }
        });
    }
}

/// `performance.mark("dp-lab-first-frame")` once per page, at the end of the first frame's `ui()`
/// (eframe paints it right after, in the same animation frame): the browser check reads its time
/// since navigation as `first_frame_s`. The loading spinner goes here too, in the same animation
/// frame as the first painted one: removed when the runner had merely started, it left a blank
/// page for up to a second.
pub fn frame_ended() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let window = web_sys::window();
        if let Some(p) = window.as_ref().and_then(|w| w.performance()) {
            let _ = p.mark("dp-lab-first-frame");
        }
        if let Some(loading) =
            window.and_then(|w| w.document()).and_then(|d| d.get_element_by_id("loading_text"))
        {
            loading.remove();
        }
    });
}
