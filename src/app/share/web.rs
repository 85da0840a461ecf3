//! The page's side of the share menu (wasm32 only): the address bar, downloads, the file
//! picker and dropped files read in the background, the PNG by `page_png`. The window's side is
//! `native.rs`, with the same names.

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::*;

use super::{Share, say};
use crate::app::notices::Notices;
use crate::app::{EditGate, Lab};
use crate::lesson::Lesson;
use crate::link;
use crate::session::Session;

/// Scenario files read in the background (the file picker and dropped files): file name and
/// text, or why it could not be read.
pub type Inbox = std::rc::Rc<std::cell::RefCell<Vec<(String, Result<String, String>)>>>;

/// Exports are downloads (no folder field).
pub const EXPORTS_TO_A_FOLDER: bool = false;

/// The page's sharing state: the files read in the background and the address bar.
#[derive(Default)]
pub struct Platform {
    inbox: Inbox,
    url: UrlSync,
}

impl Platform {
    /// The next change of the address bar makes a new history entry, so that the browser's Back
    /// brings the link before it back (Reset all and its undo).
    pub fn new_history_entry(&mut self) {
        self.url.push_next = true;
    }

    /// A frame's platform work: the files read since the last frame (a lesson file among them is
    /// returned), then the address bar (showing `lesson_link` while a lesson runs).
    pub fn frame(&mut self, lab: &mut Lab<'_>, lesson_link: Option<&str>) -> Option<Lesson> {
        let read: Vec<_> = self.inbox.borrow_mut().drain(..).collect();
        let mut opened = None;
        for (name, text) in read {
            match text {
                Ok(text) => opened = Share::import(lab, &name, &text).or(opened),
                Err(e) => say(lab.notices, format!("cannot read {name}: {e}"), true),
            }
        }
        self.url.frame(lab.session, lab.edits, lesson_link);
        opened
    }

    /// A file dropped on the page, read in the background (its text arrives in a later frame).
    pub fn dropped(&mut self, file: egui::DroppedFileHandle, _lab: &mut Lab<'_>) -> Option<Lesson> {
        let inbox = self.inbox.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.path().display().to_string();
            let text = file.bytes_async().await.and_then(|b| super::files::text_of(&b));
            inbox.borrow_mut().push((name, text));
        });
        None
    }

    /// "Import…": the browser's file picker (there is no path to type).
    pub fn open_import(&mut self, _window: &mut Option<String>, ctx: &egui::Context, notices: &mut Notices) {
        if let Err(e) = pick_file(self.inbox.clone(), ctx.clone()) {
            say(notices, format!("cannot open the file picker: {e}"), true);
        }
    }
}

/// The fragment the page was opened with (`#` included), if it has one.
pub fn start_hash() -> Option<String> {
    Some(hash()).filter(|h| !h.is_empty())
}

/// The page has no import path field: the file picker and drops bring files.
pub fn import_path(_lab: &mut Lab<'_>, _path: &str) -> Option<Lesson> {
    None
}

/// The PNG by [`super::page_png::encode`], compressed by a small run-length deflate (the page's
/// size budget has no room for a full deflate encoder; the browser's own is asynchronous).
pub fn encode_png(pw: u32, ph: u32, data: &[u8], caption: &str) -> Result<Vec<u8>, String> {
    super::page_png::encode(pw, ph, data, caption)
}

/// Hands `bytes` to the browser as a download named `name`.
pub fn save(_folder: &str, name: &str, mime: &str, bytes: &[u8]) -> Result<String, String> {
    download(name, mime, bytes).map(|()| format!("{name} (downloaded)"))
}

/// The wall clock now as an ISO 8601 text in UTC (`2026-12-21T17:50:00Z`): when an answer was
/// given, for the answers' CSV.
pub fn now_text() -> String {
    String::from(js_sys::Date::new_0().to_iso_string())
}

fn js(e: JsValue) -> String {
    e.as_string().unwrap_or_else(|| format!("{e:?}"))
}

/// The page's address without its fragment.
pub fn page_address() -> Option<String> {
    let href = web_sys::window()?.location().href().ok()?;
    Some(crate::link::address_of(&href).to_string())
}

/// The page's fragment, `#` included (empty if none).
pub fn hash() -> String {
    web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default()
}

/// Replaces the page's fragment without a new history entry (no reload, no `hashchange`), or,
/// with `push`, in a new one (Back returns to the fragment before).
pub fn replace_hash(fragment: &str, push: bool) -> Result<(), String> {
    let window = web_sys::window().ok_or("no window")?;
    let history = window.history().map_err(js)?;
    let url = format!("#{fragment}");
    if push {
        history.push_state_with_url(&JsValue::NULL, "", Some(&url)).map_err(js)
    } else {
        history.replace_state_with_url(&JsValue::NULL, "", Some(&url)).map_err(js)
    }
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

/// Keeps the address bar's fragment in step with the scenario (web): a link typed into the
/// address bar of the open page is opened; an edit, a preset or a new speed replaces the
/// fragment (`history.replaceState`: no new history entry, and nothing is written while nothing
/// changes). A refused link stays in the address bar until the user changes something, so that
/// it can be looked at and fixed.
#[derive(Default)]
pub struct UrlSync {
    /// The fragment last read from or written to the address bar (`None` before the first frame).
    seen: Option<String>,
    /// The session's link when the address bar was last read or written.
    base: String,
    /// The configuration and speed the fragment was last computed for.
    config: Option<crate::sim::ScenarioConfig>,
    speed: f64,
    zoom: f32,
    /// The next write makes a new history entry (after Reset all or its undo).
    pub push_next: bool,
}

impl UrlSync {
    pub fn frame(&mut self, session: &mut Session, edits: &mut EditGate, lesson_link: Option<&str>) {
        let hash = hash();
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
        if let Some(lesson) = lesson_link {
            // A lesson runs: its link, not the step's set-up, is what a reload or a copy of the
            // address should open. Nothing is remembered, so that its end writes the run's link.
            if self.base != lesson {
                self.write(lesson);
                self.base = lesson.to_string();
            }
            self.config = None;
            return;
        }
        let changed = self.config.as_ref() != Some(session.sim().config())
            || self.speed != session.speed()
            || self.zoom != session.zoom();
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
        self.zoom = session.zoom();
    }

    fn write(&mut self, fragment: &str) {
        let push = std::mem::take(&mut self.push_next);
        match replace_hash(fragment, push) {
            Ok(()) => self.seen = Some(hash()),
            Err(e) => log::warn!("cannot update the address bar: {e}"),
        }
    }
}
