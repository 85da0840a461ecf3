//! What a frame laid out, for `dpLab.layout()` (the browser check taps the Run button, drags the
//! ω slider, taps the map): plain data. The app builds one per frame in egui's context
//! (`app::layout_report`) and publishes it at the frame's end ([`super::published`]), where the
//! browser API and the native tests read it.

/// What a frame laid out, for `dpLab.layout()` (the browser check taps the Run button).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct LayoutReport {
    /// `wide`, `landscape` or `portrait`.
    pub layout: &'static str,
    /// The window \[points\].
    pub window: [f32; 2],
    /// The Run/Pause button: x, y, width, height \[points\].
    pub run_button: [f32; 4],
    /// The wide layout's toolbar, its items' extent (one row: as tall as its tallest item).
    pub toolbar: Option<[f32; 4]>,
    /// The plots' area: x, y, width, height \[points\].
    pub plots: [f32; 4],
    /// The wave-frequency slider's rail (without its number box) when it was last drawn (the
    /// touch-drag check).
    pub omega_slider: [f32; 4],
    /// The vessel map when it was last drawn (the touch-tap check).
    pub map: [f32; 4],
    /// The six thrusters' centres on the vessel map when it was last drawn \[points\] (a click
    /// there fails or restores one).
    pub map_thrusters: Vec<[f32; 2]>,
    /// The drawer's tabs in the compact layouts: accessible name and rectangle.
    pub tabs: Vec<(String, [f32; 4])>,
    /// The drawer's handle (the grip on its resizable edge) in the compact layouts.
    pub drawer_handle: Option<[f32; 4]>,
    /// The toasts (notices, Undo reset) when any is shown.
    pub toasts: Option<[f32; 4]>,
    /// The part of the open experiment's plot on the screen (clipped to what its scroll area
    /// shows), when a guide is open and the time plots are drawn.
    pub watched_plot: Option<[f32; 4]>,
    /// The right-hand column of the wide layout.
    pub side: Option<[f32; 4]>,
    /// The help line at the bottom of the window.
    pub help: [f32; 4],
    /// The number fields drawn in the last frame: accessible name and rectangle (the touch
    /// checks swipe over one).
    pub numbers: Vec<(String, [f32; 4])>,
    /// The keyed controls drawn in the last frame: dotted key and the label the screen shows
    /// for it (the check that every key a lesson names has a control).
    pub controls: Vec<(&'static str, String)>,
    /// The touch sliders' rails drawn in the last frame: accessible name and rectangle (the
    /// touch checks swipe over each).
    pub sliders: Vec<(String, [f32; 4])>,
    /// The drawer's scrolled area in the compact layouts (where a swipe scrolls).
    pub drawer: Option<[f32; 4]>,
    /// The controls a lesson's step locks that were drawn (greyed) in the last frame: dotted keys.
    pub locked: Vec<&'static str>,
    /// The lesson strip when a lesson runs.
    pub lesson_strip: Option<[f32; 4]>,
    /// The lesson's step and its number of steps, when a lesson runs.
    pub lesson_step: Option<[usize; 2]>,
    /// The judgement of the step's last answer (`right`, `wrong`, `ungraded`, `not judged: …`).
    pub lesson_grade: Option<String>,
    /// The lesson strip's buttons and fields drawn in the last frame: accessible name and the part
    /// of its rectangle that takes a tap (not clipped away).
    pub lesson_widgets: Vec<(String, [f32; 4])>,
}
