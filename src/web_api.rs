//! The browser API `window.dpLab` (wasm32 only): a small wasm-bindgen class over a shared
//! [`Session`], for end-to-end tests and embedding.
//!
//! ```js
//! JSON.parse(dpLab.state())          // {t, running, error, mode, omega, omega_hat, eta, tau, wave_thrust_amp, …}
//! dpLab.set("corrector.mode", "off") // "" or an error message naming the key and the rule
//! dpLab.get("estimator.h")           // the value as TOML text, or "error: …"
//! dpLab.speed(10)                    // "" or an error; 0 pauses, Infinity = as fast as possible
//! dpLab.preset("paper2")             // loads and restarts; "" or an error
//! ```
//!
//! Every method returns text and never throws: the page cannot be broken from the console.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;

use crate::session::Session;

/// A shared session: the app and the browser API hold the same one.
pub type SharedSession = Rc<RefCell<Session>>;

/// `window.dpLab`.
#[wasm_bindgen]
pub struct DpLab {
    session: SharedSession,
}

const BUSY: &str = "error: the simulation is busy (called from inside a frame)";

#[wasm_bindgen]
impl DpLab {
    /// A stand-alone API on its own `paper1` session (tests, embedding without the app).
    #[wasm_bindgen(constructor)]
    pub fn new() -> DpLab {
        match Session::preset("paper1") {
            Ok(s) => DpLab { session: Rc::new(RefCell::new(s)) },
            // The preset is a constant that the native tests validate.
            Err(e) => wasm_bindgen::throw_str(&e.to_string()),
        }
    }

    /// The state report as JSON text (see [`crate::session::StateReport`]).
    pub fn state(&self) -> String {
        self.session.try_borrow().map_or_else(|_| format!("{{\"error\":\"{BUSY}\"}}"), |s| s.state_json())
    }

    /// Sets a dotted configuration key; returns "" or the error message.
    pub fn set(&self, key: &str, value: &str) -> String {
        self.with(|s| s.set(key, value).err().map(|e| e.to_string()).unwrap_or_default())
    }

    /// Reads a dotted configuration key as TOML text, or `error: …`.
    pub fn get(&self, key: &str) -> String {
        self.session
            .try_borrow()
            .map_or_else(|_| BUSY.to_string(), |s| s.sim().get(key).unwrap_or_else(|e| format!("error: {e}")))
    }

    /// Sets the speed (simulated s per wall s; 0 pauses); returns "" or the error message.
    pub fn speed(&self, factor: f64) -> String {
        self.with(|s| s.set_speed(factor).err().map(|e| e.to_string()).unwrap_or_default())
    }

    /// Loads a preset and restarts on it; returns "" or the error message.
    pub fn preset(&self, name: &str) -> String {
        self.with(|s| s.load_preset(name).err().map(|e| e.to_string()).unwrap_or_default())
    }

    /// Takes `n` steps now, whatever the speed (tests); returns the steps taken.
    pub fn step(&self, n: u32) -> u32 {
        self.session.try_borrow_mut().map_or(0, |mut s| s.steps(n as usize) as u32)
    }

    /// Restarts the current scenario at t = 0.
    pub fn reset(&self) {
        if let Ok(mut s) = self.session.try_borrow_mut() {
            s.reset();
        }
    }
}

impl Default for DpLab {
    fn default() -> Self {
        Self::new()
    }
}

impl DpLab {
    /// The API over a session shared with the app.
    pub fn from_shared(session: SharedSession) -> Self {
        Self { session }
    }

    fn with(&self, f: impl FnOnce(&mut Session) -> String) -> String {
        match self.session.try_borrow_mut() {
            Ok(mut s) => f(&mut s),
            Err(_) => BUSY.to_string(),
        }
    }

    /// Puts the API on `window.dpLab`.
    pub fn install_on_window(session: SharedSession) -> Result<(), JsValue> {
        let window = web_sys::window().ok_or_else(|| JsValue::from_str("no window"))?;
        let api = JsValue::from(DpLab::from_shared(session));
        js_sys::Reflect::set(&window, &JsValue::from_str("dpLab"), &api)?;
        Ok(())
    }
}
