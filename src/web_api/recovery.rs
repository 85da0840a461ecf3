//! [`DpLab::restart`]: a fresh session (and, on the page, a fresh app) after an internal error.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;

use super::args::{text_arg, tidy};
use super::fault::{IN_API, RESTARTER, show_overlay, take_fault};
use super::{DpLab, WINDOW_API, paper1};
use crate::frame_report::frame_mark::{self, remember};
use crate::session::Session;
use crate::sim::ScenarioConfig;

#[wasm_bindgen]
impl DpLab {
    /// A fresh session on the last valid configuration (or on the preset `name`, if given) and,
    /// on the page, a fresh app on it; clears the internal error. Returns "" or the error message.
    pub fn restart(&self, name: JsValue) -> String {
        let config = match self.restart_config(&name) {
            Ok(c) => c,
            Err(e) => return e,
        };
        let (config, speed) = config;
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
        let origin = take_fault();
        IN_API.set(false);
        frame_mark::clear();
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
}

impl DpLab {
    /// What a restart starts on: the preset `name` if given, else the last settings the app or a
    /// call saw (the page's API), or the session's own (a stand-alone one, if it is not stuck);
    /// with the speed of those settings.
    fn restart_config(&self, name: &JsValue) -> Result<(ScenarioConfig, f64), String> {
        let current = || {
            let shared = Rc::clone(&self.session.borrow());
            let session = shared.try_borrow().ok()?;
            Some((session.sim().config().clone(), session.speed()))
        };
        let last = if self.app { frame_mark::last_valid().map(|l| (l.config, l.speed)) } else { current() };
        let (last, speed) = last.unwrap_or_else(|| (ScenarioConfig::paper1(), 1.0));
        if name.is_undefined() || name.is_null() {
            return Ok((last, speed));
        }
        let name = text_arg(name, "restart", "name")?;
        match ScenarioConfig::preset(&name) {
            Ok(c) => Ok((c, speed)),
            Err(e) => Err(tidy(format!("error: restart: {e}"), &[&name])),
        }
    }
}
