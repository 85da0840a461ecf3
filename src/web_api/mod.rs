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
//! dpLab.capability()                 // the static capability rose now, and the dynamic one's state, as JSON
//! dpLab.startDynamicRose(36)         // the dynamic rose in 36 directions (Web Workers, else frames); "" or an error
//! dpLab.cancelDynamicRose()          // stops it
//! dpLab.frameStats()                 // "frame stats: fps=… ui_ms_mean=… cpu_ms_mean=…" of the last 2 s
//! ```
//!
//! By concern:
//! - this module: the `#[wasm_bindgen]` surface of the simulation (state, keys, speed, steps);
//! - [`compute`]: the dynamic capability rose, on the page's Web Workers;
//! - [`workflow`]: the teacher's workflow (links, exports, imports, the layout report);
//! - [`recovery`]: [`DpLab::restart`] after an internal error;
//! - [`fault`]: the fault record, the panic hook and overlay, the marks of a running call or frame;
//! - [`args`]: argument checking, and a call's outcome as the API's answer.
//!
//! **Internal errors.** wasm32 has no unwinding: a panic (or any other trap) stops the call where
//! it is, and a `RefCell` borrow of the session that was live then stays set for good. So:
//! - [`install_panic_hook`] records every panic (message and location) in a thread-local fault
//!   record, logs it with `console.error` and shows the page's `#dp_fault` overlay;
//! - every method checks the fault record first and then answers
//!   `error: internal error: <message>; call dpLab.restart() or press Restart` (never "busy");
//!   a trap without a panic (an abort) is detected too, by a call or frame that never finished;
//! - [`DpLab::restart`] builds a fresh session from the last valid configuration (kept outside any
//!   borrow by [`frame_mark::remember`], after each call and at the end of each app frame) and asks the page's
//!   restarter (`src/main.rs`) for a fresh app on it. Nothing of the old, possibly stuck session
//!   is borrowed again.
//!
//! `dpLab.__test_panic("api" | "frame")` is for the end-to-end test only: it panics inside a call
//! (while the session is borrowed) or in the next app frame, to prove the recovery path.

pub mod args;
pub mod compute;
pub mod fault;
pub mod recovery;
pub mod workflow;

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::*;

use crate::frame_report::frame_mark::{self, remember};
use crate::session::Session;
pub use crate::session::{MAX_SPEED, SharedSession};
use crate::sim::ScenarioConfig;
pub use args::{ECHO_CHARS, MAX_STEPS_PER_CALL, MAX_VALUE_BYTES};
use args::{answer, describe, done, speed_arg, steps_arg, text_arg, value_arg};
pub use fault::{
    Fault, FaultOrigin, PanicHook, Restarter, fault, fault_text, install_panic_hook, record_fault,
    set_active_runner, set_restarter,
};
use fault::{IN_API, detect_traps};

thread_local! {
    /// The `window.dpLab` object, to put back on the window after a restart.
    static WINDOW_API: RefCell<Option<JsValue>> = const { RefCell::new(None) };
}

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
        let value = match value_arg(&value, &key) {
            Ok(v) => v,
            Err(e) => return e,
        };
        done(self.with(|s| s.set(&key, &value)), &[&key, &value])
    }

    /// Reads a dotted configuration key as TOML text, or `error: …`.
    pub fn get(&self, key: JsValue) -> String {
        let key = match text_arg(&key, "get", "key") {
            Ok(k) => k,
            Err(e) => return e,
        };
        let out = self.with(|s| s.sim().get(&key).map_err(|e| format!("error: {e}")));
        answer(out, &[&key], std::convert::identity)
    }

    /// Every dotted key that `set` and `get` take, as a JSON array (text).
    pub fn keys(&self) -> String {
        serde_json::to_string(&ScenarioConfig::keys()).unwrap_or_else(|_| "[]".into())
    }

    /// Sets the speed: simulated s per wall s, a number in [0, 1e6] or `Infinity` (as fast as
    /// the frame budget allows); 0 pauses. Returns "" or the error message.
    pub fn speed(&self, factor: JsValue) -> String {
        match speed_arg(&factor) {
            Ok(x) => done(self.with(|s| s.set_speed(x)), &[]),
            Err(e) => e,
        }
    }

    /// Loads a preset (`paper1`, `paper2`, `jonswap`) and restarts on it; returns "" or the error message.
    pub fn preset(&self, name: JsValue) -> String {
        let name = match text_arg(&name, "preset", "name") {
            Ok(n) => n,
            Err(e) => return e,
        };
        done(self.with(|s| s.load_preset(&name)), &[&name])
    }

    /// Takes `n` steps now, whatever the speed; `n` is an integer in [0, 100 000]. Returns the
    /// steps taken (a number; fewer if the run diverged), or the error message (text).
    pub fn step(&self, n: JsValue) -> JsValue {
        let n = match steps_arg(&n) {
            Ok(n) => n,
            Err(e) => return e.into(),
        };
        match self.with(|s| s.steps(n)) {
            Ok(taken) => JsValue::from(taken as f64),
            Err(e) => e.into(),
        }
    }

    /// Restarts the current scenario at t = 0; returns "" or the error message.
    pub fn reset(&self) -> String {
        self.with(Session::reset).err().unwrap_or_default()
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
                frame_mark::arm_frame_panic();
                String::new()
            }
            _ => format!("error: __test_panic: where must be \"api\" or \"frame\", got {}", describe(&place)),
        }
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

/// A session on paper1.
fn paper1() -> Session {
    // paper1 is a constant that the native tests validate.
    match Session::preset("paper1") {
        Ok(s) => s,
        Err(e) => wasm_bindgen::throw_str(&e.to_string()),
    }
}
