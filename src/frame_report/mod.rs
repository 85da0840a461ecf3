//! What the app's frames report for the browser API and the checks, GUI-free: the layout of the
//! last frame (`dpLab.layout()`: where the Run button, the sliders, the map are), the text it
//! painted (`dpLab.texts()`: the contrast check), the frame-stats line (`dpLab.frameStats()`,
//! the native `DP_LAB_FRAME_STATS=1`) and the frame mark (a frame running, the last settings a
//! frame ended with: what a restart after a fault needs). A leaf between the app, which writes
//! them, and `window.dpLab`, which reads them: neither names the other for it. The reports are
//! plain data ([`layout`], [`texts`]); a frame publishes them once, at its end ([`published`]).

pub mod frame_mark;
pub mod layout;
pub mod published;
pub mod stats;
pub mod texts;
