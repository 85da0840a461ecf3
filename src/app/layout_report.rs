//! The app's side of the layout report ([`crate::frame_report::layout`]): one [`LayoutReport`]
//! a frame, built in egui's own store of the frame's context (its temporary data, under one
//! id), so that a widget records its rectangle through the `Context` it draws with ([`record`])
//! and nothing is written into a global from inside the UI. The frame starts it ([`begin`]) and
//! publishes it once at its end ([`publish`]), where `dpLab.layout()` and the tests read it
//! ([`last_report`]). Rectangles are in points ([`xywh`]).

use egui::{Context, Id, Rect};

pub use crate::frame_report::layout::LayoutReport;
pub use crate::frame_report::published::last_report;

/// The frame's report in the context's temporary data.
fn id() -> Id {
    Id::unique("dp_lab_layout_report")
}

/// Records into this frame's layout report (a widget that is measured).
pub fn record(ctx: &Context, f: impl FnOnce(&mut LayoutReport)) {
    ctx.data_mut(|d| f(d.get_temp_mut_or_default::<LayoutReport>(id())));
}

/// Starts a frame's report: what the frame draws again is cleared, and what is reported when it
/// was last drawn (the ω slider, the map, the toolbar, the drawer's handle) is kept.
pub fn begin(ctx: &Context, layout: &'static str, window: [f32; 2]) {
    record(ctx, |r| {
        r.layout = layout;
        r.window = window;
        r.numbers.clear();
        r.controls.clear();
        r.sliders.clear();
        r.locked.clear();
        r.lesson_strip = None;
        r.lesson_step = None;
        r.lesson_grade = None;
        r.lesson_widgets.clear();
        r.drawer = None;
        r.watched_plot = None;
        r.side = None;
    });
}

/// Publishes the frame's report, at its end.
pub fn publish(ctx: &Context) {
    let report = ctx.data(|d| d.get_temp::<LayoutReport>(id())).unwrap_or_default();
    crate::frame_report::published::publish_layout(report);
}

/// A rectangle as `[x, y, width, height]`.
pub fn xywh(r: Rect) -> [f32; 4] {
    [r.min.x, r.min.y, r.width(), r.height()]
}
