//! The text a frame painted, for `dpLab.texts()`: every row of every galley with its colour and
//! where it is on the screen, so that the browser suite can measure each text's contrast against
//! the pixels behind it on a screenshot (WCAG 2.x, 4.5:1). Plain data like [`super::layout`]:
//! the app collects it at a frame's end and publishes it ([`super::published`]).
//!
//! Collecting it walks every shape of a frame, so the app does it only once the page asked for
//! it ([`super::published::want_texts`]): a page nobody measures pays nothing.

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
