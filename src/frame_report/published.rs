//! What the app's frames publish, one value per thread (the app and its page run on one): the
//! layout and the text of the last frame, and the page's last frame-stats line. A frame builds
//! its report apart (the layout in egui's context, the text from its shapes, the stats in
//! [`super::stats::FrameStats`]) and hands each here once, at its end; `window.dpLab` and the
//! native tests read them. Nothing here is written from inside a widget.

use std::cell::RefCell;

use super::layout::LayoutReport;
use super::texts::{TextReport, TextRow};

/// The last frame's published reports.
#[derive(Debug, Default)]
struct Published {
    layout: LayoutReport,
    /// The page asked for the text (`dpLab.texts()`): from then on every frame collects it.
    texts_wanted: bool,
    texts: TextReport,
    /// The page's last frame-stats line ("" before the first).
    stats_line: String,
}

thread_local! {
    static PUBLISHED: RefCell<Published> = RefCell::new(Published::default());
}

/// Runs `f` on the published reports (nothing if they are borrowed or the thread is ending).
fn with<R>(f: impl FnOnce(&mut Published) -> R) -> Option<R> {
    PUBLISHED.try_with(|p| p.try_borrow_mut().ok().map(|mut p| f(&mut p))).ok().flatten()
}

/// Publishes a frame's layout report (at the frame's end).
pub fn publish_layout(report: LayoutReport) {
    with(|p| p.layout = report);
}

/// A copy of the last published layout report (tests).
pub fn last_report() -> LayoutReport {
    with(|p| p.layout.clone()).unwrap_or_default()
}

/// The last published layout report as JSON (`dpLab.layout()`).
pub fn report_json() -> String {
    with(|p| serde_json::to_string(&p.layout).ok()).flatten().unwrap_or_else(|| "{}".into())
}

/// From now on every frame reports its text.
pub fn want_texts() {
    with(|p| p.texts_wanted = true);
}

/// Whether a frame should collect and publish its text.
pub fn texts_wanted() -> bool {
    with(|p| p.texts_wanted).unwrap_or(false)
}

/// Publishes a frame's text (numbered after the last one).
pub fn publish_texts(pixels_per_point: f32, rows: Vec<TextRow>) {
    with(|p| {
        p.texts.frame += 1;
        p.texts.pixels_per_point = pixels_per_point;
        p.texts.rows = rows;
    });
}

/// A copy of the last frame's text (tests).
pub fn last_texts() -> TextReport {
    with(|p| p.texts.clone()).unwrap_or_default()
}

/// The last frame's text as JSON (`{"frame": 0, …}` before the first).
pub fn texts_json() -> String {
    with(|p| serde_json::to_string(&p.texts).ok()).flatten().unwrap_or_else(|| "{}".into())
}

/// Publishes the page's frame-stats line (when a window of frames ends).
pub fn publish_stats_line(line: String) {
    with(|p| p.stats_line = line);
}

/// The last line of the page's frame statistics ("" before the first 2 s of frames).
pub fn stats_line() -> String {
    with(|p| p.stats_line.clone()).unwrap_or_default()
}
