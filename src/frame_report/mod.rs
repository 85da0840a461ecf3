//! What the app's frames report for the browser API and the checks, GUI-free: the layout of the
//! last frame (`dpLab.layout()`: where the Run button, the sliders, the map are), the text it
//! painted (`dpLab.texts()`: the contrast check) and the frame-stats line (`dpLab.frameStats()`,
//! the native `DP_LAB_FRAME_STATS=1`). A leaf between the app, which writes them, and
//! `window.dpLab`, which reads them: neither names the other for it.

pub mod layout;
pub mod stats;
pub mod texts;
