//! The text the last frame painted, for `dpLab.texts()`: every row of every galley with its
//! colour and where it is on the screen, so that the browser suite can measure each text's
//! contrast against the pixels behind it on a screenshot (WCAG 2.x, 4.5:1). A leaf like
//! [`super::layout`]: the app writes it, the browser API reads it.
//!
//! Collecting it walks every shape of a frame, so the app does it only once the page asked for
//! it ([`want`]): a page nobody measures pays nothing.

use std::cell::{Cell, RefCell};

/// One row of painted text.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TextRow {
    /// The row's text (its first 60 characters).
    pub text: String,
    /// Where it shows: the row's rectangle, clipped to its clip rectangle, in screen points
    /// (`[x, y, width, height]`; screenshot pixels are points × `pixels_per_point`).
    pub rect: [f32; 4],
    /// Its glyphs' colours as painted: premultiplied sRGBA after the shape's opacity, one for
    /// each section of another colour on the row.
    pub colors: Vec<[u8; 4]>,
    /// The largest font size of its galley \[points\].
    pub size: f32,
}

/// The text of one frame.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct TextReport {
    /// The frame's number since the page asked first (a new report has a new number).
    pub frame: u64,
    /// Physical pixels per point in that frame (the device's ratio × egui's zoom).
    pub pixels_per_point: f32,
    /// Every row of text painted, in paint order.
    pub rows: Vec<TextRow>,
}

thread_local! {
    static WANTED: Cell<bool> = const { Cell::new(false) };
    static REPORT: RefCell<TextReport> = RefCell::new(TextReport::default());
}

/// From now on every frame reports its text.
pub fn want() {
    let _ = WANTED.try_with(|w| w.set(true));
}

/// Whether a frame should report its text.
pub fn wanted() -> bool {
    WANTED.try_with(Cell::get).unwrap_or(false)
}

/// Stores a frame's text (numbered after the last one).
pub fn store(pixels_per_point: f32, rows: Vec<TextRow>) {
    let _ = REPORT.try_with(|r| {
        if let Ok(mut r) = r.try_borrow_mut() {
            r.frame += 1;
            r.pixels_per_point = pixels_per_point;
            r.rows = rows;
        }
    });
}

/// A copy of the last frame's text (tests).
pub fn last_texts() -> TextReport {
    REPORT.try_with(|r| r.try_borrow().map(|r| r.clone()).unwrap_or_default()).unwrap_or_default()
}

/// The last frame's text as JSON (`{"frame": 0, …}` before the first).
pub fn texts_json() -> String {
    REPORT
        .try_with(|r| r.try_borrow().ok().and_then(|r| serde_json::to_string(&*r).ok()))
        .ok()
        .flatten()
        .unwrap_or_else(|| "{}".into())
}
