//! The teacher's workflow in the app: the share link ("Copy link"; on the web the address bar
//! follows the scenario), the exports for a lab report — the history shown as the CSV of spec
//! §15, the scenario as TOML for `dp-sim run --config`, a PNG of the plots with a caption — and
//! the import of a TOML scenario (file picker, path field natively, drag-and-drop on the window
//! or page), validated with errors that name the key and line.
//!
//! The text of every export comes from [`crate::export`] and [`crate::link`], shared with the CLI
//! and `window.dpLab`; this module only moves bytes ([`files`]): natively into a file of the
//! chosen folder (shown with its full path), on the web into a download (a `Blob`). The browser
//! API's export requests wait in the session ([`Session::take_export_requests`]). Outcomes go to
//! the app's one channel of notices ([`Notices`], kind [`NoticeKind::Export`]).
//!
//! - `menu`: the "Copy link" button, the Share menu and the import window;
//! - [`files`]: bytes as scenario text, the PNG encoder, saving;
//! - `platform`: what differs between the window and the page, one module each with the same
//!   names: `native.rs` (a folder, a path field, the `png` crate) and `web.rs` (wasm32: the
//!   address bar, downloads, the file picker, background reads, `page_png`).

pub mod files;
mod menu;
#[cfg(any(target_arch = "wasm32", test))]
mod page_png;
#[cfg(not(target_arch = "wasm32"))]
#[path = "native.rs"]
mod platform;
#[cfg(target_arch = "wasm32")]
#[path = "web.rs"]
mod platform;

use std::sync::{Arc, Mutex};

use super::Lab;
use super::notices::{NoticeKind, Notices};
use crate::export;
pub use crate::export::ExportKind;
use crate::session::Session;
pub use files::{now_text, png_bytes, share_url};

/// The screenshot a PNG export waits for (filled by egui's callback, on another thread natively).
type Shot = Arc<Mutex<Option<Arc<egui::ColorImage>>>>;

/// A PNG export on its way: the screenshot, its caption and file name.
///
/// The picture is of the plots alone at up to twice the resolution: while it is pending the app
/// lays out only the caption and the plots, at [`picture_zoom`], and the
/// screenshot is asked for in the first frame drawn so (a zoom takes effect in the frame after
/// it is set). Then the layout and the zoom come back.
struct PendingPng {
    shot: Shot,
    caption: String,
    name: String,
    /// The zoom the picture is drawn at ([`picture_zoom`]).
    zoom: f32,
    /// The screenshot has been asked for (in a frame laid out for it).
    requested: bool,
    /// Frames waited so far (a backend that never answers is given up on).
    frames: u32,
}

/// How much larger than on screen the exported plots are drawn at most: text and lines as on a
/// screen of twice the pixel density, so that a slide or a report can show them sharp.
pub const PNG_ZOOM: f32 = 2.0;

/// The height the picture needs \[points\]: the caption, the legend and five plots of the
/// screen's readable height (`plots::MIN_PLOT_H`) with their time axis.
pub const PICTURE_HEIGHT_PT: f32 = 620.0;

/// The zoom of a PNG export's picture in a window `window_height` points high at zoom 1: as large
/// as [`PNG_ZOOM`] while the whole stack of plots still fits ([`PICTURE_HEIGHT_PT`]), never below
/// 1 (on a small screen the stack then scrolls, as on the screen): 1.29 in a 1280×800 window,
/// 1.74 at 1920×1080, 2 from 1 240 points up.
pub fn picture_zoom(window_height: f32) -> f32 {
    (window_height / PICTURE_HEIGHT_PT).clamp(1.0, PNG_ZOOM)
}

/// The share/export/import state of the app.
pub struct Share {
    png: Option<PendingPng>,
    /// Where the plots were drawn in the last frame \[points\]: the PNG is cut to it.
    pub plots_rect: Option<egui::Rect>,
    /// Natively: the folder exports are written to.
    pub folder: String,
    /// Natively: the import window is open, with the path typed into it.
    import_window: Option<String>,
    /// What sharing needs of the platform: the page's address bar and background reads.
    platform: platform::Platform,
}

impl Default for Share {
    fn default() -> Self {
        Self {
            png: None,
            plots_rect: None,
            folder: ".".into(),
            import_window: None,
            platform: platform::Platform::default(),
        }
    }
}

impl Share {
    /// The next change of the address bar makes a new history entry (web), so that the browser's
    /// Back brings the link before it back: Reset all and its undo. Natively nothing.
    pub fn new_history_entry(&mut self) {
        self.platform.new_history_entry();
    }
}

/// Frames a PNG export waits for its screenshot.
const PNG_WAIT_FRAMES: u32 = 120;

fn say(notices: &mut Notices, text: impl Into<String>, error: bool) {
    notices.post(NoticeKind::Export, text, error);
}

impl Share {
    /// A PNG export is waiting for its screenshot (the caption is then drawn over the plots).
    pub fn png_pending(&self) -> Option<&str> {
        self.png.as_ref().map(|p| p.caption.as_str())
    }

    /// The zoom a pending PNG export draws at ([`picture_zoom`]).
    pub fn png_zoom(&self) -> Option<f32> {
        self.png.as_ref().map(|p| p.zoom)
    }

    /// Asks for the PNG's screenshot once a frame is drawn at its zoom `zoom` (this frame's
    /// points are then `zoom` times the native pixels).
    fn request_png(&mut self, ctx: &egui::Context) {
        let Some(p) = self.png.as_mut().filter(|p| !p.requested) else { return };
        let zoom = p.zoom;
        let native = ctx.native_pixels_per_point().unwrap_or(1.0);
        if (ctx.pixels_per_point() - native * zoom).abs() > 1e-3 * zoom {
            ctx.request_repaint();
            return;
        }
        let filled = Arc::clone(&p.shot);
        let repaint = ctx.clone();
        ctx.request_screenshot(move |image| {
            if let Ok(mut slot) = filled.lock() {
                *slot = Some(image);
            }
            repaint.request_repaint();
        });
        p.requested = true;
    }

    /// Work of one frame: files dropped on the window, files read in the background, a finished
    /// screenshot, the browser API's export requests, and (web) the address bar, which shows
    /// `lesson_link`, the link fragment of the lesson running, if one is. Returns a lesson file
    /// opened (imported or dropped), for the app to start.
    pub fn frame(
        &mut self,
        ctx: &egui::Context,
        lab: &mut Lab<'_>,
        window_from: Option<f64>,
        lesson_link: Option<&str>,
    ) -> Option<crate::lesson::Lesson> {
        let mut opened = None;
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            opened = self.platform.dropped(file, lab).or(opened);
        }
        opened = self.platform.frame(lab, lesson_link).or(opened);
        for kind in lab.session.take_export_requests() {
            self.export(ctx, lab.session, lab.notices, kind, window_from);
        }
        self.request_png(ctx);
        self.finish_png(ctx, lab.notices);
        opened
    }

    /// Imports a scenario file's text (a full or partial TOML over paper1, as `dp-sim run
    /// --config` reads it), or a lesson file: returned, for the app to start.
    pub fn import(lab: &mut Lab<'_>, name: &str, text: &str) -> Option<crate::lesson::Lesson> {
        if crate::lesson::looks_like_lesson(text) {
            // A lesson file (docs/LESSONS.md) through the same path: refused with its line.
            match crate::lesson::Lesson::parse(text) {
                Ok(l) => {
                    say(
                        lab.notices,
                        format!("Opened the lesson {name}: \"{}\", {} step(s).", l.title, l.steps.len()),
                        false,
                    );
                    return Some(l);
                }
                // The session's notice (shown as the link's is, until dismissed): `dpLab.state()`
                // reports it to a script too.
                Err(e) => lab.session.set_notice(format!("The lesson {name} was not opened: {e}")),
            }
            return None;
        }
        match lab.session.import_toml(text) {
            Ok(()) => {
                lab.edits.clear();
                let c = lab.session.sim().config();
                say(
                    lab.notices,
                    format!("Imported {name}: scenario \"{}\", restarted at t = 0.", c.name),
                    false,
                );
            }
            Err(e) => say(lab.notices, format!("{name} was not imported: {e}"), true),
        }
        None
    }

    /// Starts an export; a PNG finishes a frame or two later, when the screenshot is there.
    pub fn export(
        &mut self,
        ctx: &egui::Context,
        session: &Session,
        notices: &mut Notices,
        kind: ExportKind,
        window_from: Option<f64>,
    ) {
        let c = session.sim().config();
        let t = session.sim().time();
        match kind {
            ExportKind::CsvWindow | ExportKind::CsvAll => {
                let from = if kind == ExportKind::CsvWindow { window_from } else { None };
                let text = export::history_csv(session.sim().history(), from);
                let rows = text.lines().count().saturating_sub(1);
                let what = if kind == ExportKind::CsvWindow { "window" } else { "history" };
                let name = export::file_name(c, t, what, "csv");
                let outcome = files::save(&self.folder, &name, "text/csv", text.as_bytes());
                report(notices, outcome, &format!("{rows} rows of spec §15"));
            }
            ExportKind::Toml => {
                let exported = export::config_to_export(c, session.sim().time());
                let text = export::scenario_toml(&exported, &share_url(&session.link(false)));
                let name = export::file_name(c, t, "", "toml");
                let outcome = files::save(&self.folder, &name, "application/toml", text.as_bytes());
                report(notices, outcome, "run it with dp-sim run --config FILE");
            }
            ExportKind::Png => {
                let caption = export::caption(c, t, &share_url(&session.link(true)));
                let name = export::file_name(c, t, "plots", "png");
                let zoom = picture_zoom(ctx.content_rect().height() * ctx.zoom_factor());
                self.png = Some(PendingPng {
                    shot: Shot::default(),
                    caption,
                    name,
                    zoom,
                    requested: false,
                    frames: 0,
                });
                ctx.request_repaint();
            }
        }
    }

    fn finish_png(&mut self, ctx: &egui::Context, notices: &mut Notices) {
        let Some(p) = self.png.as_mut() else { return };
        let image = p.shot.lock().ok().and_then(|mut s| s.take());
        let Some(image) = image else {
            p.frames += 1;
            if p.frames > PNG_WAIT_FRAMES {
                self.png = None;
                say(notices, "Export failed: no screenshot came back from the graphics backend", true);
            } else {
                ctx.request_repaint();
            }
            return;
        };
        let Some(p) = self.png.take() else { return };
        let crop = self.plots_rect.map(|r| r * ctx.pixels_per_point());
        let outcome = png_bytes(&image, crop, &p.caption)
            .and_then(|bytes| files::save(&self.folder, &p.name, "image/png", &bytes));
        report(notices, outcome, "the plots, captioned");
    }
}

/// Tells where an export went, or why it failed.
fn report(notices: &mut Notices, outcome: Result<String, String>, what: &str) {
    match outcome {
        Ok(place) => say(notices, format!("Saved {place} ({what})."), false),
        Err(e) => say(notices, format!("Export failed: {e}"), true),
    }
}

/// The page's start-up lesson link (a fragment `lesson=…`), if it has one (web); natively none.
pub fn start_lesson_link() -> Option<String> {
    platform::start_hash().filter(|h| crate::lesson::pack::text_of_link(h).is_some())
}

/// The page's start-up link (its fragment), if it has one (web); natively none.
pub fn start_link() -> Option<String> {
    platform::start_hash()
        .filter(|h| crate::link::has_link(h) && crate::lesson::pack::text_of_link(h).is_none())
}
