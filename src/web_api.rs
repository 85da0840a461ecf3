//! The browser API `window.dpLab` (wasm32 only): a small wasm-bindgen class over a shared
//! [`Session`], for end-to-end tests and embedding, and the page's recovery from internal errors.
//!
//! ```js
//! JSON.parse(dpLab.state())          // {t, running, error, mode, omega, omega_hat, eta, tau, wave_thrust_amp, …}
//! dpLab.set("corrector.mode", "off") // "" or an error message naming the key and the rule
//! dpLab.get("estimator.h")           // the value as TOML text, or "error: …"
//! JSON.parse(dpLab.keys())           // every dotted key that set/get take
//! dpLab.speed(10)                    // "" or an error; 0 pauses, Infinity = as fast as possible
//! dpLab.step(100)                    // the steps taken (a number), or an error (text)
//! dpLab.preset("paper2")             // loads and restarts; "" or an error
//! dpLab.reset()                      // back to t = 0; "" or an error
//! dpLab.restart()                    // after an internal error: a fresh app on the last valid settings
//! dpLab.memory_bytes()               // the wasm linear memory, in bytes
//! dpLab.link()                       // the share link of the current scenario (page address + #fragment)
//! dpLab.open("#preset=paper2&t=250") // opens a share link; "" or the notice naming the bad key
//! dpLab.export("csv")                // the app exports as its Share menu does: csv | csv_all | toml | png
//! dpLab.import_toml(text)            // imports a TOML scenario; "" or the error naming key and line
//! ```
//!
//! **Hostile calls.** Every argument is taken as a `JsValue` and its type checked here, so that no
//! argument (a Symbol, a BigInt, an object, `undefined`, a 1 MB string) makes the wasm-bindgen glue
//! throw: a wrong type is answered with `error: <method>: <arg> must be …, got <type>`. Echoed
//! values are cut to [`ECHO_CHARS`] characters.
//!
//! **Internal errors.** wasm32 has no unwinding: a panic (or any other trap) stops the call where
//! it is, and a `RefCell` borrow of the session that was live then stays set for good. So:
//! - [`install_panic_hook`] records every panic (message and location) in a thread-local fault
//!   record, logs it with `console.error` and shows the page's `#dp_fault` overlay;
//! - every method checks the fault record first and then answers
//!   `error: internal error: <message>; call dpLab.restart() or press Restart` (never "busy");
//!   a trap without a panic (an abort) is detected too, by a call or frame that never finished;
//! - [`DpLab::restart`] builds a fresh session from the last valid configuration (kept outside any
//!   borrow by [`remember`], after each call and at the end of each app frame) and asks the page's
//!   restarter (`src/main.rs`) for a fresh app on it. Nothing of the old, possibly stuck session
//!   is borrowed again.
//!
//! `dpLab.__test_panic("api" | "frame")` is for the end-to-end test only: it panics inside a call
//! (while the session is borrowed) or in the next app frame, to prove the recovery path.

use std::cell::{Cell, RefCell};
use std::fmt::Write as _;
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::*;

use crate::session::Session;
use crate::sim::ScenarioConfig;

/// A shared session: the app and the browser API hold the same one.
pub type SharedSession = Rc<RefCell<Session>>;

/// A panic hook, as `std::panic::take_hook` returns it.
pub type PanicHook = Box<dyn Fn(&std::panic::PanicHookInfo<'_>) + Sync + Send + 'static>;

/// What the page does on [`DpLab::restart`]: start a fresh app on the given session. The second
/// argument says where the fault that is being recovered from happened (`None`: no fault).
pub type Restarter = Rc<dyn Fn(SharedSession, Option<FaultOrigin>) -> Result<(), String>>;

/// Echoed argument values are cut to this many characters in messages.
pub const ECHO_CHARS: usize = 80;
/// The longest value `set` passes to the core (a 1000-row set-point table is ~30 kB).
pub const MAX_VALUE_BYTES: usize = 256 * 1024;
/// The most steps one `step(n)` call takes (≈ 0.5 s of wall time): a call cannot hang the page.
pub const MAX_STEPS_PER_CALL: u32 = 100_000;
/// The fastest speed `speed(x)` accepts besides `Infinity` (simulated s per wall s).
pub const MAX_SPEED: f64 = 1e6;
/// Messages are cut to this many characters.
const MAX_MESSAGE_CHARS: usize = 2000;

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
    /// The last valid configuration and speed of the app's session, outside any borrow.
    static LAST: RefCell<Option<(ScenarioConfig, f64)>> = const { RefCell::new(None) };
    /// A `dpLab` call is running (still set at the next call: that call trapped).
    static IN_API: Cell<bool> = const { Cell::new(false) };
    /// An app frame is running (still set at the next call: that frame trapped).
    static IN_FRAME: Cell<bool> = const { Cell::new(false) };
    /// `__test_panic("frame")`: the next app frame panics.
    static PANIC_NEXT_FRAME: Cell<bool> = const { Cell::new(false) };
    static RESTARTER: RefCell<Option<Restarter>> = const { RefCell::new(None) };
    /// The `window.dpLab` object, to put back on the window after a restart.
    static WINDOW_API: RefCell<Option<JsValue>> = const { RefCell::new(None) };
}

/// Which of the page's eframe runners is running the app (index into the hooks given to
/// [`install_panic_hook`]).
static ACTIVE_RUNNER: AtomicUsize = AtomicUsize::new(0);

/// `window.dpLab`.
#[wasm_bindgen]
pub struct DpLab {
    /// Swapped by [`DpLab::restart`]; never borrowed across a call into the session.
    session: RefCell<SharedSession>,
    /// The API of the page (restarts the app), not a stand-alone one.
    app: bool,
}

#[wasm_bindgen]
impl DpLab {
    /// A stand-alone API on its own `paper1` session (tests, embedding without the app).
    #[wasm_bindgen(constructor)]
    pub fn new() -> DpLab {
        DpLab { session: RefCell::new(Rc::new(RefCell::new(paper1()))), app: false }
    }

    /// The state report as JSON text (see [`crate::session::StateReport`]). After an internal
    /// error: `{"error": "error: internal error: …", "fault": true}`.
    pub fn state(&self) -> String {
        match self.with(|s| s.state_json()) {
            Ok(json) => json,
            Err(e) => serde_json::json!({ "error": e, "fault": fault().is_some() }).to_string(),
        }
    }

    /// Sets a dotted configuration key (text, or a finite number); returns "" or the error message.
    pub fn set(&self, key: JsValue, value: JsValue) -> String {
        let key = match text_arg(&key, "set", "key") {
            Ok(k) => k,
            Err(e) => return e,
        };
        let value = if let Some(v) = value.as_string() {
            v
        } else if let Some(x) = value.as_f64() {
            if !x.is_finite() {
                return format!("error: set: {}: must be a finite number (got {x})", short(&key));
            }
            number_text(x)
        } else if let Some(b) = value.as_bool() {
            b.to_string()
        } else {
            return format!(
                "error: set: value for {} must be a string or a number, got {}",
                short(&key),
                type_name(&value)
            );
        };
        if value.len() > MAX_VALUE_BYTES {
            return format!(
                "error: set: {}: the value is too long ({} bytes; at most {MAX_VALUE_BYTES}): {}",
                short(&key),
                value.len(),
                short(&value)
            );
        }
        let out = self.with(|s| s.set(&key, &value).err().map(|e| e.to_string()).unwrap_or_default());
        tidy(out.unwrap_or_else(|e| e), &[&key, &value])
    }

    /// Reads a dotted configuration key as TOML text, or `error: …`.
    pub fn get(&self, key: JsValue) -> String {
        let key = match text_arg(&key, "get", "key") {
            Ok(k) => k,
            Err(e) => return e,
        };
        let out = self.with(|s| s.sim().get(&key).unwrap_or_else(|e| format!("error: {e}")));
        tidy(out.unwrap_or_else(|e| e), &[&key])
    }

    /// Every dotted key that `set` and `get` take, as a JSON array (text).
    pub fn keys(&self) -> String {
        serde_json::to_string(&ScenarioConfig::keys()).unwrap_or_else(|_| "[]".into())
    }

    /// Sets the speed: simulated s per wall s, a number in [0, 1e6] or `Infinity` (as fast as
    /// the frame budget allows); 0 pauses. Returns "" or the error message.
    pub fn speed(&self, factor: JsValue) -> String {
        let Some(x) = factor.as_f64() else {
            return format!("error: speed: factor must be a number, got {}", type_name(&factor));
        };
        if !(x == f64::INFINITY || (0.0..=MAX_SPEED).contains(&x)) {
            return format!(
                "error: speed: must be a number in [0, {MAX_SPEED:e}] or Infinity (0 pauses; got {x})"
            );
        }
        let out = self.with(|s| s.set_speed(x).err().map(|e| e.to_string()).unwrap_or_default());
        out.unwrap_or_else(|e| e)
    }

    /// Loads a preset (`paper1`, `paper2`, `jonswap`) and restarts on it; returns "" or the error message.
    pub fn preset(&self, name: JsValue) -> String {
        let name = match text_arg(&name, "preset", "name") {
            Ok(n) => n,
            Err(e) => return e,
        };
        let out = self.with(|s| s.load_preset(&name).err().map(|e| e.to_string()).unwrap_or_default());
        tidy(out.unwrap_or_else(|e| e), &[&name])
    }

    /// Takes `n` steps now, whatever the speed; `n` is an integer in [0, 100 000]. Returns the
    /// steps taken (a number; fewer if the run diverged), or the error message (text).
    pub fn step(&self, n: JsValue) -> JsValue {
        let Some(x) = n.as_f64() else {
            return format!("error: step: n must be a number, got {}", type_name(&n)).into();
        };
        if !(x.fract() == 0.0 && (0.0..=f64::from(MAX_STEPS_PER_CALL)).contains(&x)) {
            return format!("error: step: n must be an integer in [0, {MAX_STEPS_PER_CALL}] (got {x})")
                .into();
        }
        // Exact: x is an integer in [0, 100 000].
        let n = x as usize;
        match self.with(|s| s.steps(n)) {
            Ok(taken) => JsValue::from(taken as f64),
            Err(e) => e.into(),
        }
    }

    /// Restarts the current scenario at t = 0; returns "" or the error message.
    pub fn reset(&self) -> String {
        self.with(Session::reset).err().unwrap_or_default()
    }

    /// A fresh session on the last valid configuration (or on the preset `name`, if given) and,
    /// on the page, a fresh app on it; clears the internal error. Returns "" or the error message.
    pub fn restart(&self, name: JsValue) -> String {
        // The page's API restarts from the last settings the app or a call saw; a stand-alone one
        // from its session's, if that is not stuck.
        let current = || {
            let shared = Rc::clone(&self.session.borrow());
            let session = shared.try_borrow().ok()?;
            Some((session.sim().config().clone(), session.speed()))
        };
        let last = if self.app { LAST.with(|l| l.borrow().clone()) } else { current() };
        let (last, speed) = last.unwrap_or_else(|| (ScenarioConfig::paper1(), 1.0));
        let config = if name.is_undefined() || name.is_null() {
            last
        } else {
            let name = match text_arg(&name, "restart", "name") {
                Ok(n) => n,
                Err(e) => return e,
            };
            match ScenarioConfig::preset(&name) {
                Ok(c) => c,
                Err(e) => return tidy(format!("error: restart: {e}"), &[&name]),
            }
        };
        // A panic while building counts as one inside a call (it leaves the runner intact).
        IN_API.set(true);
        let mut session = Session::new(config).unwrap_or_else(|e| {
            log::warn!("restart: the last configuration does not validate ({e}); restarting on paper1");
            paper1()
        });
        IN_API.set(false);
        let _ = session.set_speed(speed);
        if self.app {
            remember(&session);
        }
        let shared = Rc::new(RefCell::new(session));
        // The old session may be stuck in a borrow: it is only dropped, never borrowed again.
        *self.session.borrow_mut() = Rc::clone(&shared);
        let origin = FAULT.with(|f| f.borrow_mut().take()).map(|f| f.origin);
        IN_API.set(false);
        IN_FRAME.set(false);
        PANIC_NEXT_FRAME.set(false);
        show_overlay(None);
        if !self.app {
            return String::new();
        }
        WINDOW_API.with(|w| {
            if let (Some(api), Some(window)) = (w.borrow().as_ref(), web_sys::window()) {
                let _ = js_sys::Reflect::set(&window, &JsValue::from_str("dpLab"), api);
            }
        });
        match RESTARTER.with(|r| r.borrow().clone()) {
            Some(restart) => match restart(shared, origin) {
                Ok(()) => String::new(),
                Err(e) => {
                    let msg = format!("error: restart: {e}");
                    show_overlay(Some(&msg));
                    msg
                }
            },
            None => String::new(),
        }
    }

    /// The size of the wasm linear memory \[bytes\].
    pub fn memory_bytes(&self) -> f64 {
        wasm_bindgen::memory()
            .dyn_into::<js_sys::WebAssembly::Memory>()
            .ok()
            .and_then(|m| m.buffer().dyn_into::<js_sys::ArrayBuffer>().ok())
            .map_or(f64::NAN, |b| f64::from(b.byte_length()))
    }

    /// **Test only.** `"api"`: panics now, inside this call, while the session is mutably
    /// borrowed; `"frame"`: the next app frame panics while it has the session borrowed. Anything
    /// else is refused.
    #[wasm_bindgen(js_name = "__test_panic")]
    pub fn test_panic(&self, place: JsValue) -> String {
        match place.as_string().as_deref() {
            Some("api") => self
                .with(|s| -> String {
                    panic!(
                        "dpLab.__test_panic('api') at t = {} s: a deliberate panic (test only)",
                        s.sim().time()
                    )
                })
                .unwrap_or_else(|e| e),
            Some("frame") => {
                if let Some(f) = fault() {
                    return fault_text(&f);
                }
                PANIC_NEXT_FRAME.set(true);
                String::new()
            }
            _ => format!("error: __test_panic: where must be \"api\" or \"frame\", got {}", describe(&place)),
        }
    }
}

// --- the teacher's workflow (issue 11): share links, exports, imports -----------------------------

/// The export kinds `dpLab.export` takes (the app's Share menu).
pub const EXPORT_KINDS: [&str; 4] = ["csv", "csv_all", "toml", "png"];

thread_local! {
    /// Exports asked for by `dpLab.export`, done by the app at its next frame.
    static EXPORTS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// The exports `dpLab.export` asked for since the last call (the app does them in its frame).
#[cfg(feature = "gui")]
pub fn take_export_requests() -> Vec<crate::app::share::ExportKind> {
    EXPORTS
        .try_with(|e| e.try_borrow_mut().map(|mut e| std::mem::take(&mut *e)).unwrap_or_default())
        .unwrap_or_default()
        .iter()
        .filter_map(|k| crate::app::share::ExportKind::parse(k))
        .collect()
}

#[wasm_bindgen]
impl DpLab {
    /// The share link of the current scenario: the page's address and `#fragment` (only the keys
    /// that differ from the preset, and the speed when it is not 1×); with `true`, also `t=`.
    pub fn link(&self, with_time: JsValue) -> String {
        let with_time = with_time.as_bool().unwrap_or(false);
        let out = self.with(|s| s.link(with_time));
        match out {
            Ok(fragment) => {
                let base = web_sys::window()
                    .and_then(|w| w.location().href().ok())
                    .map(|h| h.split('#').next().unwrap_or_default().to_string())
                    .unwrap_or_default();
                format!("{base}#{fragment}")
            }
            Err(e) => e,
        }
    }

    /// Opens a share link (a whole URL, `#fragment` or a bare fragment) in the running page;
    /// returns "" or the notice (the link's preset is then open as it is).
    pub fn open(&self, text: JsValue) -> String {
        let text = match text_arg(&text, "open", "link") {
            Ok(t) => t,
            Err(e) => return e,
        };
        let out = self.with(|s| s.open_link(&text));
        tidy(out.unwrap_or_else(|e| e), &[&text])
    }

    /// Asks the app to export as its Share menu does (`csv` the plotted window, `csv_all`, `toml`,
    /// `png`): the browser downloads the file at the next frame. Returns "" or the error.
    pub fn export(&self, kind: JsValue) -> String {
        let kind = match text_arg(&kind, "export", "kind") {
            Ok(k) => k,
            Err(e) => return e,
        };
        if !EXPORT_KINDS.contains(&kind.as_str()) {
            return format!(
                "error: export: kind must be one of {}, got {:?}",
                EXPORT_KINDS.join(", "),
                short(&kind)
            );
        }
        if let Some(f) = fault() {
            return fault_text(&f);
        }
        let _ = EXPORTS.try_with(|e| e.try_borrow_mut().map(|mut e| e.push(kind)));
        String::new()
    }

    /// What the app's last frame laid out, as JSON: `{layout: "wide" | "landscape" | "portrait",
    /// window, run_button: [x, y, w, h], plots: [x, y, w, h]}` in CSS px (the tablet checks).
    #[cfg(feature = "gui")]
    pub fn layout(&self) -> String {
        crate::app::layout::report_json()
    }

    /// Imports a TOML scenario (as exported, or partial over paper1) and restarts on it; returns
    /// "" or the error naming the key and line.
    pub fn import_toml(&self, text: JsValue) -> String {
        let text = match text_arg(&text, "import_toml", "text") {
            Ok(t) => t,
            Err(e) => return e,
        };
        let out = self.with(|s| s.import_toml(&text).err().map(|e| e.to_string()).unwrap_or_default());
        cut(&out.unwrap_or_else(|e| e), MAX_MESSAGE_CHARS)
    }
}

impl Default for DpLab {
    fn default() -> Self {
        Self::new()
    }
}

impl DpLab {
    /// The API over a session shared with the app (no restarter: a stand-alone API).
    pub fn from_shared(session: SharedSession) -> Self {
        Self { session: RefCell::new(session), app: false }
    }

    /// Runs `f` on the session; `Err` with the error text after an internal error.
    fn with<T>(&self, f: impl FnOnce(&mut Session) -> T) -> Result<T, String> {
        detect_traps();
        if let Some(fault) = fault() {
            return Err(fault_text(&fault));
        }
        // The outer cell is released at once: a trap inside `f` cannot leave it borrowed.
        let shared = Rc::clone(&self.session.borrow());
        let Ok(mut session) = shared.try_borrow_mut() else {
            // Calls and frames never nest (wasm32 has one thread and frames do not call the API),
            // so a borrowed session was left so by a trap.
            record_fault(
                "the simulation was left locked by an earlier failure that gave no panic message".into(),
                FaultOrigin::Other,
            );
            return Err(fault().map(|f| fault_text(&f)).unwrap_or_default());
        };
        IN_API.set(true);
        let out = f(&mut session);
        IN_API.set(false);
        if self.app {
            remember(&session);
        }
        Ok(out)
    }

    /// Puts the API on `window.dpLab` (the page's API: [`DpLab::restart`] asks the restarter for a
    /// fresh app).
    pub fn install_on_window(session: SharedSession) -> Result<(), JsValue> {
        let window = web_sys::window().ok_or_else(|| JsValue::from_str("no window"))?;
        remember(&*session.try_borrow().map_err(|_| JsValue::from_str("the session is borrowed"))?);
        let api = JsValue::from(DpLab { session: RefCell::new(session), app: true });
        js_sys::Reflect::set(&window, &JsValue::from_str("dpLab"), &api)?;
        WINDOW_API.with(|w| *w.borrow_mut() = Some(api));
        Ok(())
    }
}

// --- the fault record, the panic hook, the overlay ---------------------------------------------

/// Sets what [`DpLab::restart`] calls to start a fresh app (the page, `src/main.rs`).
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

/// Records an internal error (the first one is kept) and shows the overlay.
pub fn record_fault(message: String, origin: FaultOrigin) {
    let message = cut(&message, MAX_MESSAGE_CHARS);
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
    } else if IN_FRAME.try_with(Cell::get).unwrap_or(false) {
        FaultOrigin::Frame
    } else {
        FaultOrigin::Other
    }
}

/// A call or a frame that started and never finished trapped (an abort, or a panic whose hook
/// could not run): record it.
fn detect_traps() {
    if fault().is_some() {
        return;
    }
    if IN_API.get() {
        record_fault("an earlier dpLab call stopped with a trap (no panic message)".into(), FaultOrigin::Api);
    } else if IN_FRAME.get() {
        record_fault("an app frame stopped with a trap (no panic message)".into(), FaultOrigin::Frame);
    }
}

/// Shows the page's `#dp_fault` overlay with `text` in `#dp_fault_text`, or hides it (`None`).
/// Does nothing if the page has no overlay.
fn show_overlay(text: Option<&str>) {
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

// --- the app's side (a few lines in `DpLabApp::ui`) ---------------------------------------------

/// Marks an app frame as running until the returned guard is dropped (a frame that traps never
/// drops it, which is how a trap without a panic is detected); panics if `__test_panic("frame")`
/// asked for it. Call it in the frame, with the session borrowed.
#[must_use = "the frame counts as running until the guard is dropped"]
pub fn frame_begin() -> FrameGuard {
    IN_FRAME.set(true);
    if PANIC_NEXT_FRAME.replace(false) {
        panic!("dpLab.__test_panic('frame'): a deliberate panic inside an app frame (test only)");
    }
    FrameGuard(())
}

/// See [`frame_begin`].
#[derive(Debug)]
pub struct FrameGuard(());

impl Drop for FrameGuard {
    fn drop(&mut self) {
        IN_FRAME.set(false);
    }
}

/// Keeps a copy of the session's configuration and speed, outside any borrow, for
/// [`DpLab::restart`]. The app calls it at the end of each frame; every `dpLab` call too.
pub fn remember(session: &Session) {
    let config = session.sim().config();
    let _ = LAST.try_with(|l| {
        if let Ok(mut l) = l.try_borrow_mut() {
            match l.as_mut() {
                Some((c, s)) => {
                    if c != config {
                        c.clone_from(config);
                    }
                    *s = session.speed();
                }
                None => *l = Some((config.clone(), session.speed())),
            }
        }
    });
}

// --- arguments and messages ---------------------------------------------------------------------

fn paper1() -> Session {
    // paper1 is a constant that the native tests validate.
    match Session::preset("paper1") {
        Ok(s) => s,
        Err(e) => wasm_bindgen::throw_str(&e.to_string()),
    }
}

/// A number as the core reads it: integers without a fraction (`10`), others in Rust's shortest
/// round-trip form (`0.05`, `1e308`, `5e-324`).
fn number_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { format!("{x:?}") }
}

/// The argument as text, or the error message.
fn text_arg(v: &JsValue, method: &str, arg: &str) -> Result<String, String> {
    v.as_string().ok_or_else(|| format!("error: {method}: {arg} must be a string, got {}", type_name(v)))
}

/// `typeof v`, with `null` said as such.
fn type_name(v: &JsValue) -> String {
    if v.is_null() { "null".into() } else { v.js_typeof().as_string().unwrap_or_else(|| "unknown".into()) }
}

/// A short description of a value for a message: text and numbers as such, else the type.
fn describe(v: &JsValue) -> String {
    match (v.as_string(), v.as_f64()) {
        (Some(s), _) => format!("{:?}", short(&s)),
        (None, Some(x)) => x.to_string(),
        _ => type_name(v),
    }
}

/// At most [`ECHO_CHARS`] characters of `s` (with its length when cut).
fn short(s: &str) -> String {
    let n = s.chars().count();
    if n <= ECHO_CHARS {
        s.to_string()
    } else {
        format!("{}… ({n} characters)", s.chars().take(ECHO_CHARS).collect::<String>())
    }
}

fn cut(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(max).collect::<String>())
    }
}

/// The message with long echoed arguments shortened, and cut to a sane length.
fn tidy(message: String, args: &[&str]) -> String {
    let mut message = message;
    for arg in args {
        if arg.chars().count() > ECHO_CHARS && message.contains(*arg) {
            message = message.replace(*arg, &short(arg));
        }
    }
    cut(&message, MAX_MESSAGE_CHARS)
}
