//! The teacher's workflow in the app (issue 11): the share link ("Copy link"; on the web the
//! address bar follows the scenario), the exports for a lab report — the history shown as the CSV
//! of spec §15, the scenario as TOML for `dp-sim run --config`, a PNG of the plots with a caption —
//! and the import of a TOML scenario (file picker, path field natively, drag-and-drop on the window
//! or page), validated with errors that name the key and line.
//!
//! The text of every export comes from [`crate::export`] and [`crate::link`], shared with the CLI
//! and `window.dpLab`; this module only moves bytes: natively into a file of the chosen folder
//! (shown with its full path), on the web into a download (a `Blob`).

use std::sync::{Arc, Mutex};

use egui::{RichText, Ui};

use super::Edits;
use super::controls::ERROR_RED;
use crate::export;
use crate::link;
use crate::session::Session;

/// What to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportKind {
    /// The CSV of the samples in the plots' time window.
    CsvWindow,
    /// The CSV of the whole history ring.
    CsvAll,
    /// The scenario as TOML.
    Toml,
    /// A PNG of the plots, with a caption.
    Png,
}

impl ExportKind {
    /// The kind of a name of `dpLab.export` (`csv`, `csv_all`, `toml`, `png`).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "csv" => Some(Self::CsvWindow),
            "csv_all" => Some(Self::CsvAll),
            "toml" => Some(Self::Toml),
            "png" => Some(Self::Png),
            _ => None,
        }
    }
}

/// The screenshot a PNG export waits for (filled by egui's callback, on another thread natively).
type Shot = Arc<Mutex<Option<Arc<egui::ColorImage>>>>;

/// A PNG export on its way: the screenshot, its caption and file name.
struct PendingPng {
    shot: Shot,
    caption: String,
    name: String,
    /// Frames waited so far (a backend that never answers is given up on).
    frames: u32,
}

/// Scenario files read in the background (the web's file picker and dropped files): file name
/// and text, or why it could not be read.
#[cfg(target_arch = "wasm32")]
type Inbox = std::rc::Rc<std::cell::RefCell<Vec<(String, Result<String, String>)>>>;

/// The share/export/import state of the app.
pub struct Share {
    /// The last outcome: text and whether it is an error.
    message: Option<(String, bool)>,
    png: Option<PendingPng>,
    /// Where the plots were drawn in the last frame \[points\]: the PNG is cut to it.
    pub plots_rect: Option<egui::Rect>,
    /// Natively: the folder exports are written to.
    pub folder: String,
    /// Natively: the import window is open, with the path typed into it.
    import_window: Option<String>,
    #[cfg(target_arch = "wasm32")]
    inbox: Inbox,
    #[cfg(target_arch = "wasm32")]
    url: UrlSync,
}

impl Default for Share {
    fn default() -> Self {
        Self {
            message: None,
            png: None,
            plots_rect: None,
            folder: ".".into(),
            import_window: None,
            #[cfg(target_arch = "wasm32")]
            inbox: Inbox::default(),
            #[cfg(target_arch = "wasm32")]
            url: UrlSync::default(),
        }
    }
}

/// Frames a PNG export waits for its screenshot.
const PNG_WAIT_FRAMES: u32 = 120;

impl Share {
    /// The last outcome of an export or import (text, is an error).
    pub fn message(&self) -> Option<(&str, bool)> {
        self.message.as_ref().map(|(m, e)| (m.as_str(), *e))
    }

    fn say(&mut self, text: impl Into<String>, error: bool) {
        let text = text.into();
        if error {
            log::warn!("{text}");
        } else {
            log::info!("{text}");
        }
        self.message = Some((text, error));
    }

    /// A PNG export is waiting for its screenshot (the caption is then drawn over the plots).
    pub fn png_pending(&self) -> Option<&str> {
        self.png.as_ref().map(|p| p.caption.as_str())
    }

    /// Work of one frame: files dropped on the window, files read in the background, a finished
    /// screenshot, the browser API's export requests, and (web) the address bar.
    pub fn frame(
        &mut self,
        ctx: &egui::Context,
        session: &mut Session,
        edits: &mut Edits,
        window_from: Option<f64>,
    ) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            self.dropped(file, session, edits);
        }
        #[cfg(target_arch = "wasm32")]
        {
            let read: Vec<_> = self.inbox.borrow_mut().drain(..).collect();
            for (name, text) in read {
                match text {
                    Ok(text) => self.import(session, edits, &name, &text),
                    Err(e) => self.say(format!("cannot read {name}: {e}"), true),
                }
            }
            for kind in crate::web_api::take_export_requests() {
                self.export(ctx, session, kind, window_from);
            }
            self.url.frame(session, edits);
        }
        self.finish_png(ctx);
        let _ = window_from;
    }

    /// Imports a scenario file's text (a full or partial TOML over paper1, as `dp-sim --config`).
    pub fn import(&mut self, session: &mut Session, edits: &mut Edits, name: &str, text: &str) {
        match session.import_toml(text) {
            Ok(()) => {
                edits.clear();
                let c = session.sim().config();
                self.say(format!("Imported {name}: scenario \"{}\", restarted at t = 0.", c.name), false);
            }
            Err(e) => self.say(format!("{name} was not imported: {e}"), true),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn dropped(&mut self, file: egui::DroppedFileHandle, session: &mut Session, edits: &mut Edits) {
        let name = file.path().display().to_string();
        match file.bytes() {
            Ok(bytes) => self.import_bytes(session, edits, &name, &bytes),
            Err(e) => self.say(format!("cannot read {name}: {e}"), true),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn dropped(&mut self, file: egui::DroppedFileHandle, _session: &mut Session, _edits: &mut Edits) {
        let inbox = self.inbox.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.path().display().to_string();
            let text = file.bytes_async().await.and_then(|b| text_of(&b));
            inbox.borrow_mut().push((name, text));
        });
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn import_bytes(&mut self, session: &mut Session, edits: &mut Edits, name: &str, bytes: &[u8]) {
        match text_of(bytes) {
            Ok(text) => self.import(session, edits, name, &text),
            Err(e) => self.say(format!("{name} was not imported: {e}"), true),
        }
    }

    /// Starts an export; a PNG finishes a frame or two later, when the screenshot is there.
    pub fn export(
        &mut self,
        ctx: &egui::Context,
        session: &Session,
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
                let outcome = save(&self.folder, &name, "text/csv", text.as_bytes());
                self.report(outcome, &format!("{rows} rows of spec §15"));
            }
            ExportKind::Toml => {
                let text = export::scenario_toml(c, &share_url(&session.link(false)));
                let name = export::file_name(c, t, "", "toml");
                let outcome = save(&self.folder, &name, "application/toml", text.as_bytes());
                self.report(outcome, "run it with dp-sim run --config FILE");
            }
            ExportKind::Png => {
                let shot: Shot = Arc::default();
                let filled = Arc::clone(&shot);
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    if let Ok(mut slot) = filled.lock() {
                        *slot = Some(image);
                    }
                    repaint.request_repaint();
                });
                let caption = export::caption(c, t, &share_url(&session.link(true)));
                let name = export::file_name(c, t, "plots", "png");
                self.png = Some(PendingPng { shot, caption, name, frames: 0 });
            }
        }
    }

    fn report(&mut self, outcome: Result<String, String>, what: &str) {
        match outcome {
            Ok(place) => self.say(format!("Saved {place} ({what})."), false),
            Err(e) => self.say(format!("Export failed: {e}"), true),
        }
    }

    fn finish_png(&mut self, ctx: &egui::Context) {
        let Some(p) = self.png.as_mut() else { return };
        let image = p.shot.lock().ok().and_then(|mut s| s.take());
        let Some(image) = image else {
            p.frames += 1;
            if p.frames > PNG_WAIT_FRAMES {
                self.png = None;
                self.say("Export failed: no screenshot came back from the graphics backend", true);
            } else {
                ctx.request_repaint();
            }
            return;
        };
        let Some(p) = self.png.take() else { return };
        let crop = self.plots_rect.map(|r| r * ctx.pixels_per_point());
        let outcome = png_bytes(&image, crop, &p.caption)
            .and_then(|bytes| save(&self.folder, &p.name, "image/png", &bytes));
        self.report(outcome, "the plots, captioned");
    }

    /// The "Copy link" button and the "Share" menu (in the toolbar).
    pub fn toolbar_ui(&mut self, ui: &mut Ui, session: &Session, window_from: Option<f64>) {
        if ui
            .button("Copy link")
            .on_hover_text(
                "Copies a link to this set-up (scenario, edits and speed) to the clipboard: send it to a class; \
                 it opens the same set-up in the browser, or natively with dp-lab 'LINK'.",
            )
            .accessible_name("Copy link")
            .clicked()
        {
            self.copy_link(ui.ctx(), session, false);
        }
        ui.menu_button("Share…", |ui| {
            if ui.button("Copy link").on_hover_text("A link to this set-up, from t = 0.").clicked() {
                self.copy_link(ui.ctx(), session, false);
            }
            if ui
                .button(format!("Copy link at t = {:.0} s", session.sim().time()))
                .on_hover_text("A link that opens paused at the present time (the simulation is run there first).")
                .clicked()
            {
                self.copy_link(ui.ctx(), session, true);
            }
            ui.separator();
            let h = session.sim().history();
            let rows_window = window_from.map_or(h.len(), |t| h.since(t).count());
            let size = |rows: usize| format!("{:.1} MB", (rows * export::CSV_ROW_BYTES) as f64 / 1e6);
            let tip_csv = "The columns of spec §15 (SI units, angles in rad), one row per step: the rows dp-sim run --csv \
                           writes for the same scenario and seed.";
            if ui
                .button(format!("Export CSV of the plotted window ({rows_window} rows, ~{})", size(rows_window)))
                .on_hover_text(tip_csv)
                .clicked()
            {
                self.export(ui.ctx(), session, ExportKind::CsvWindow, window_from);
            }
            if ui
                .button(format!("Export CSV of the whole history ({} rows, ~{})", h.len(), size(h.len())))
                .on_hover_text(tip_csv)
                .clicked()
            {
                self.export(ui.ctx(), session, ExportKind::CsvAll, window_from);
            }
            if ui
                .button("Export scenario as TOML")
                .on_hover_text("The whole configuration in use: dp-sim run --config FILE runs it headless.")
                .clicked()
            {
                self.export(ui.ctx(), session, ExportKind::Toml, window_from);
            }
            if ui
                .button("Export PNG of the plots")
                .on_hover_text("A picture of the plots as shown, with a caption naming the scenario, time and link.")
                .clicked()
            {
                self.export(ui.ctx(), session, ExportKind::Png, window_from);
            }
            ui.separator();
            if ui
                .button("Import scenario (TOML)…")
                .on_hover_text(
                    "Opens a TOML scenario (as exported, or as dp-sim config prints it; a partial file is laid over \
                     paper1), validated; errors name the key and line. You can also drop the file on the window.",
                )
                .clicked()
            {
                self.open_import(ui.ctx());
            }
            #[cfg(not(target_arch = "wasm32"))]
            {
                ui.separator();
                ui.horizontal(|ui| {
                    ui.label("Export folder:");
                    ui.add(egui::TextEdit::singleline(&mut self.folder).desired_width(160.0))
                        .on_hover_text("Exports are written into this folder (relative to where dp-lab was started).")
                        .accessible_name("Export folder");
                });
            }
        })
        .response
        .on_hover_text("Share this set-up by link; export data, the scenario and a figure; import a scenario.");
    }

    fn copy_link(&mut self, ctx: &egui::Context, session: &Session, with_time: bool) {
        let url = share_url(&session.link(with_time));
        let n = url.chars().count();
        ctx.copy_text(url);
        if n > link::LONG_LINK_CHARS {
            self.say(
                format!(
                    "Link copied, but it is long ({n} characters, over {}): some mail and chat programs cut such \
                     links; export the scenario as TOML instead.",
                    link::LONG_LINK_CHARS
                ),
                true,
            );
        } else {
            self.say(format!("Link copied ({n} characters)."), false);
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn open_import(&mut self, _ctx: &egui::Context) {
        self.import_window.get_or_insert_with(String::new);
    }

    #[cfg(target_arch = "wasm32")]
    fn open_import(&mut self, ctx: &egui::Context) {
        if let Err(e) = web::pick_file(self.inbox.clone(), ctx.clone()) {
            self.say(format!("cannot open the file picker: {e}"), true);
        }
    }

    /// The import window (native: a path field; the web uses the browser's file picker).
    pub fn windows_ui(&mut self, ctx: &egui::Context, session: &mut Session, edits: &mut Edits) {
        let Some(mut path) = self.import_window.take() else { return };
        let mut open = true;
        let mut import = false;
        egui::Window::new("Import a scenario (TOML)").open(&mut open).collapsible(false).show(ctx, |ui| {
            ui.label("Path of a TOML scenario file (as exported, or as dp-sim config prints it):");
            let r = ui
                .add(egui::TextEdit::singleline(&mut path).desired_width(320.0))
                .accessible_name("Import path");
            import = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            import |= ui.button("Import").clicked();
            ui.label(RichText::new("Or drop the file on the window.").weak().small());
        });
        if import {
            self.import_path(session, edits, &path);
            open = self.message().is_some_and(|(_, error)| error);
        }
        if open {
            self.import_window = Some(path);
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn import_path(&mut self, session: &mut Session, edits: &mut Edits, path: &str) {
        let path = path.trim();
        let read = std::fs::metadata(path).map_err(|e| e.to_string()).and_then(|m| {
            if !m.is_file() {
                Err("not a regular file".to_string())
            } else if m.len() > crate::sim::scenario::file::MAX_FILE_BYTES as u64 {
                Err(format!("larger than {} bytes", crate::sim::scenario::file::MAX_FILE_BYTES))
            } else {
                std::fs::read(path).map_err(|e| e.to_string())
            }
        });
        match read {
            Ok(bytes) => self.import_bytes(session, edits, path, &bytes),
            Err(e) => self.say(format!("cannot read {path}: {e}"), true),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn import_path(&mut self, _session: &mut Session, _edits: &mut Edits, _path: &str) {}

    /// The outcome line (under the toolbar).
    pub fn message_ui(&mut self, ui: &mut Ui) {
        let Some((text, error)) = self.message.clone() else { return };
        ui.horizontal_wrapped(|ui| {
            let text = RichText::new(super::fonts::on_screen(&text));
            ui.label(if error { text.color(ERROR_RED) } else { text });
            if ui.small_button("dismiss").accessible_name("dismiss export message").clicked() {
                self.message = None;
            }
        });
    }
}

/// A file's bytes as scenario text: bounded, UTF-8.
fn text_of(bytes: &[u8]) -> Result<String, String> {
    let max = crate::sim::scenario::file::MAX_FILE_BYTES;
    if bytes.len() > max {
        return Err(format!("larger than {max} bytes (a scenario is about 2 kB)"));
    }
    String::from_utf8(bytes.to_vec()).map_err(|_| "not UTF-8 text (a TOML scenario is text)".to_string())
}

/// The whole link to share: the page's address with the fragment (web), or the fragment alone
/// (native: `dp-lab '#…'` opens it, and it can be put after the page's address).
pub fn share_url(fragment: &str) -> String {
    #[cfg(target_arch = "wasm32")]
    if let Some(base) = web::page_address() {
        return format!("{base}#{fragment}");
    }
    format!("#{fragment}")
}

/// The PNG of `image` (cut to `crop` in pixels, if given), with the caption as its description.
pub fn png_bytes(
    image: &egui::ColorImage,
    crop: Option<egui::Rect>,
    caption: &str,
) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let (x0, y0, x1, y1) = match crop {
        Some(r) => {
            let clamp = |v: f32, max: usize| (v.max(0.0) as usize).min(max);
            (clamp(r.min.x, w), clamp(r.min.y, h), clamp(r.max.x, w), clamp(r.max.y, h))
        }
        None => (0, 0, w, h),
    };
    if x1 <= x0 || y1 <= y0 {
        return Err("the plots are not on screen".into());
    }
    let mut data = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        for px in &image.pixels[y * w + x0..y * w + x1] {
            data.extend_from_slice(&px.to_srgba_unmultiplied());
        }
    }
    let mut out = Vec::new();
    let (pw, ph) = (
        u32::try_from(x1 - x0).map_err(|e| e.to_string())?,
        u32::try_from(y1 - y0).map_err(|e| e.to_string())?,
    );
    let mut enc = png::Encoder::new(&mut out, pw, ph);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    enc.add_itxt_chunk("Description".into(), caption.into()).map_err(|e| e.to_string())?;
    enc.add_itxt_chunk("Software".into(), "DP Lab".into()).map_err(|e| e.to_string())?;
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&data).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes `bytes` to `folder/name` (natively; a new name if that file exists) and says where.
#[cfg(not(target_arch = "wasm32"))]
fn save(folder: &str, name: &str, _mime: &str, bytes: &[u8]) -> Result<String, String> {
    let dir = std::path::Path::new(folder.trim());
    if !dir.is_dir() {
        return Err(format!("the export folder {} is not a folder", dir.display()));
    }
    let (stem, ext) = name.rsplit_once('.').unwrap_or((name, ""));
    let mut path = dir.join(name);
    let mut n = 2;
    while path.exists() && n < 1000 {
        path = dir.join(format!("{stem}-{n}.{ext}"));
        n += 1;
    }
    std::fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    let shown = std::fs::canonicalize(&path).unwrap_or(path);
    Ok(shown.display().to_string())
}

/// Hands `bytes` to the browser as a download named `name`.
#[cfg(target_arch = "wasm32")]
fn save(_folder: &str, name: &str, mime: &str, bytes: &[u8]) -> Result<String, String> {
    web::download(name, mime, bytes).map(|()| format!("{name} (downloaded)"))
}

/// The page's side: the address bar, downloads and the file picker.
#[cfg(target_arch = "wasm32")]
mod web {
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::*;

    use super::Inbox;

    fn js(e: JsValue) -> String {
        e.as_string().unwrap_or_else(|| format!("{e:?}"))
    }

    /// The page's address without its fragment.
    pub fn page_address() -> Option<String> {
        let href = web_sys::window()?.location().href().ok()?;
        Some(href.split('#').next().unwrap_or(&href).to_string())
    }

    /// The page's fragment, `#` included (empty if none).
    pub fn hash() -> String {
        web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default()
    }

    /// Replaces the page's fragment without a new history entry (no reload, no `hashchange`).
    pub fn replace_hash(fragment: &str) -> Result<(), String> {
        let window = web_sys::window().ok_or("no window")?;
        let history = window.history().map_err(js)?;
        history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}"))).map_err(js)
    }

    pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
        let window = web_sys::window().ok_or("no window")?;
        let document = window.document().ok_or("no document")?;
        let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(mime);
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
        let a: web_sys::HtmlAnchorElement =
            document.create_element("a").map_err(js)?.dyn_into().map_err(|_| "not an anchor")?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        // Revoked a minute later: the download has long started by then.
        let revoke = Closure::once_into_js(move || {
            let _ = web_sys::Url::revoke_object_url(&url);
        });
        let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 60_000);
        Ok(())
    }

    /// Opens the browser's file picker; the chosen file's text arrives in `inbox`.
    pub fn pick_file(inbox: Inbox, ctx: egui::Context) -> Result<(), String> {
        let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
        let input: web_sys::HtmlInputElement =
            document.create_element("input").map_err(js)?.dyn_into().map_err(|_| "not an input")?;
        input.set_type("file");
        input.set_accept(".toml,text/plain,application/toml");
        let chosen = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = chosen.files().and_then(|f| f.get(0)) else { return };
            let name = file.name();
            let max = crate::sim::scenario::file::MAX_FILE_BYTES;
            if file.size() > max as f64 {
                inbox.borrow_mut().push((name, Err(format!("larger than {max} bytes"))));
                ctx.request_repaint();
                return;
            }
            wasm_bindgen_futures::spawn_local(async move {
                let text = wasm_bindgen_futures::JsFuture::from(file.text())
                    .await
                    .map_err(js)
                    .and_then(|t| t.as_string().ok_or_else(|| "not text".to_string()));
                inbox.borrow_mut().push((name, text));
                ctx.request_repaint();
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
        Ok(())
    }
}

/// Keeps the address bar's fragment in step with the scenario (web): a link typed into the
/// address bar of the open page is opened; an edit, a preset or a new speed replaces the
/// fragment (`history.replaceState`: no new history entry, and nothing is written while nothing
/// changes). A refused link stays in the address bar until the user changes something, so that
/// it can be looked at and fixed.
#[cfg(target_arch = "wasm32")]
#[derive(Default)]
struct UrlSync {
    /// The fragment last read from or written to the address bar (`None` before the first frame).
    seen: Option<String>,
    /// The session's link when the address bar was last read or written.
    base: String,
    /// The configuration and speed the fragment was last computed for.
    config: Option<crate::sim::ScenarioConfig>,
    speed: f64,
}

#[cfg(target_arch = "wasm32")]
impl UrlSync {
    fn frame(&mut self, session: &mut Session, edits: &mut Edits) {
        let hash = web::hash();
        if self.seen.as_deref() != Some(hash.as_str()) {
            // The page's first frame (the start-up link was opened by the app already), or the user
            // typed a new link into the address bar.
            if self.seen.is_some() && link::has_link(&hash) {
                session.open_link(&hash);
                edits.clear();
            }
            self.seen = Some(hash.clone());
            self.remember(session);
            self.base = session.link(false);
            if !link::has_link(&hash) {
                let base = self.base.clone();
                self.write(&base);
            }
            return;
        }
        let changed = self.config.as_ref() != Some(session.sim().config()) || self.speed != session.speed();
        if !changed {
            return;
        }
        self.remember(session);
        let fragment = session.link(false);
        if fragment != self.base {
            self.write(&fragment);
            self.base = fragment;
        }
    }

    fn remember(&mut self, session: &Session) {
        self.config = Some(session.sim().config().clone());
        self.speed = session.speed();
    }

    fn write(&mut self, fragment: &str) {
        match web::replace_hash(fragment) {
            Ok(()) => self.seen = Some(web::hash()),
            Err(e) => log::warn!("cannot update the address bar: {e}"),
        }
    }
}

/// The page's start-up link (its fragment), if it has one (web); natively none.
pub fn start_link() -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        let hash = web::hash();
        if link::has_link(&hash) {
            return Some(hash);
        }
    }
    None
}
