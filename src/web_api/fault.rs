//! The fault record, the page's panic hook and overlay, and the marks of a running call or frame.
//!
//! wasm32 has no unwinding: a panic (or any other trap) stops the call where it is, and a
//! `RefCell` borrow of the session that was live then stays set for good. Every panic is recorded
//! here (message and location) with where it happened; a call or a frame that started and never
//! finished is detected as a trap without a panic (a frame's mark and the last valid settings are
//! the GUI-free [`crate::frame_report::frame_mark`], which the app writes).

use std::cell::{Cell, RefCell};
use std::fmt::Write as _;
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};

use wasm_bindgen::prelude::*;

use super::args::MAX_MESSAGE_CHARS;
use crate::frame_report::frame_mark::frame_running;
use crate::session::SharedSession;
use crate::sim::error::clip;

/// A panic hook, as `std::panic::take_hook` returns it.
pub type PanicHook = Box<dyn Fn(&std::panic::PanicHookInfo<'_>) + Sync + Send + 'static>;

/// What the page does on [`super::DpLab::restart`]: start a fresh app on the given session. The
/// second argument says where the fault that is being recovered from happened (`None`: no fault).
pub type Restarter = Rc<dyn Fn(SharedSession, Option<FaultOrigin>) -> Result<(), String>>;

/// Where an internal error happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultOrigin {
    /// Inside a `window.dpLab` call: the app's runner is intact, only the session is stuck.
    Api,
    /// Inside an app frame (the session and eframe's runner are stuck).
    Frame,
    /// Elsewhere (inside eframe, or a trap seen only by the page's script).
    Other,
}

/// An internal error: what happened and where.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fault {
    /// The panic message and location, or what was detected.
    pub message: String,
    /// Where it happened.
    pub origin: FaultOrigin,
}

thread_local! {
    static FAULT: RefCell<Option<Fault>> = const { RefCell::new(None) };
    /// A `dpLab` call is running (still set at the next call: that call trapped).
    pub(super) static IN_API: Cell<bool> = const { Cell::new(false) };
    pub(super) static RESTARTER: RefCell<Option<Restarter>> = const { RefCell::new(None) };
}

/// Which of the page's eframe runners is running the app (index into the hooks given to
/// [`install_panic_hook`]).
static ACTIVE_RUNNER: AtomicUsize = AtomicUsize::new(0);

/// Sets what [`super::DpLab::restart`] calls to start a fresh app (the page, `src/main.rs`).
pub fn set_restarter(restarter: Restarter) {
    RESTARTER.with(|r| *r.borrow_mut() = Some(restarter));
}

/// Installs the panic hook of the page: every panic is logged with `console.error`, recorded
/// (see [`fault`]) and shown in the page's `#dp_fault` overlay. `runner_hooks` are the hooks that
/// eframe's `WebRunner::new()` installed, one per runner (taken with `std::panic::take_hook`):
/// the hook of the active runner (see [`set_active_runner`]) is called after this one for a panic
/// outside a `dpLab` call, so that eframe stops that runner. A panic inside a `dpLab` call leaves
/// the runner intact, so eframe is not told (the runner is then reused by the restart).
///
/// Call it once, before anything can panic: after a panic `std::panic::set_hook` aborts on wasm32
/// (the hook's lock stays taken, since the panic never returns).
pub fn install_panic_hook(runner_hooks: Vec<PanicHook>) {
    std::panic::set_hook(Box::new(move |info| {
        let origin = current_origin();
        let mut message = info.payload_as_str().unwrap_or("(a panic with a non-text payload)").to_string();
        if let Some(at) = info.location() {
            let _ = write!(message, " (at {}:{}:{})", at.file(), at.line(), at.column());
        }
        let stack = js_sys::Reflect::get(&js_sys::Error::new(""), &JsValue::from_str("stack"))
            .ok()
            .and_then(|s| s.as_string())
            .unwrap_or_default();
        web_sys::console::error_1(&JsValue::from_str(&format!(
            "DP Lab: internal error ({origin:?}): {message}\n{stack}"
        )));
        record_fault(message, origin);
        if origin != FaultOrigin::Api
            && let Some(hook) = runner_hooks.get(ACTIVE_RUNNER.load(Ordering::Relaxed))
        {
            hook(info);
        }
    }));
}

/// Which runner the app runs on now (index into the hooks of [`install_panic_hook`]).
pub fn set_active_runner(index: usize) {
    ACTIVE_RUNNER.store(index, Ordering::Relaxed);
}

/// The internal error, if one happened since the last restart.
pub fn fault() -> Option<Fault> {
    FAULT.try_with(|f| f.try_borrow().ok().and_then(|f| f.clone())).ok().flatten()
}

/// Forgets the internal error (a restart) and returns where it happened.
pub(super) fn take_fault() -> Option<FaultOrigin> {
    FAULT.with(|f| f.borrow_mut().take()).map(|f| f.origin)
}

/// Records an internal error (the first one is kept) and shows the overlay.
pub fn record_fault(message: String, origin: FaultOrigin) {
    let message = clip(&message, MAX_MESSAGE_CHARS);
    let recorded = FAULT
        .try_with(|f| match f.try_borrow_mut() {
            Ok(mut f) => {
                if f.is_none() {
                    *f = Some(Fault { message, origin });
                }
                f.clone()
            }
            Err(_) => None,
        })
        .ok()
        .flatten();
    if let Some(f) = recorded {
        show_overlay(Some(&fault_text(&f)));
    }
}

/// What every method answers after an internal error.
pub fn fault_text(fault: &Fault) -> String {
    format!("error: internal error: {}; call dpLab.restart() or press Restart", fault.message)
}

fn current_origin() -> FaultOrigin {
    if IN_API.try_with(Cell::get).unwrap_or(false) {
        FaultOrigin::Api
    } else if frame_running() {
        FaultOrigin::Frame
    } else {
        FaultOrigin::Other
    }
}

/// A call or a frame that started and never finished trapped (an abort, or a panic whose hook
/// could not run): record it.
pub(super) fn detect_traps() {
    if fault().is_some() {
        return;
    }
    if IN_API.get() {
        record_fault("an earlier dpLab call stopped with a trap (no panic message)".into(), FaultOrigin::Api);
    } else if frame_running() {
        record_fault("an app frame stopped with a trap (no panic message)".into(), FaultOrigin::Frame);
    }
}

/// Shows the page's `#dp_fault` overlay with `text` in `#dp_fault_text`, or hides it (`None`).
/// Does nothing if the page has no overlay.
pub(super) fn show_overlay(text: Option<&str>) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(overlay) = document.get_element_by_id("dp_fault") else {
        return;
    };
    match text {
        Some(text) => {
            if let Some(el) = document.get_element_by_id("dp_fault_text") {
                el.set_text_content(Some(text));
            }
            let _ = overlay.remove_attribute("hidden");
        }
        None => {
            let _ = overlay.set_attribute("hidden", "");
        }
    }
}
