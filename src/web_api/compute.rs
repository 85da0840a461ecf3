//! The page's long computations through `window.dpLab`: the dynamic capability rose, started
//! here, its state in `dpLab.capability().dynamic` ([`crate::session::Session::rose_report`]);
//! Compare, whose run from t = 0 to now, like a link's `t=`, goes to a worker when it is long
//! ([`crate::catch_up`]). They run on the page's pool of Web Workers ([`crate::compute_pool`]),
//! else in the app's frames.

use wasm_bindgen::prelude::*;

use super::DpLab;
use super::args::{done, text_arg, type_name, value_arg};
use crate::session::{FRAME_DIRECTIONS, WORKER_DIRECTIONS};
use crate::sim::Edit;
use crate::sim::scenario::validate::bounds::DIRECTIONS_MAX;
use crate::sim::snapshot::digest;

#[wasm_bindgen]
impl DpLab {
    /// Starts the dynamic rose of the scenario now in `n` directions every 360°/n from 0° (an
    /// integer in [1, 360]; without it the app's: 36 on the workers, 12 in the frames),
    /// replacing the one before; returns "" or the error.
    #[wasm_bindgen(js_name = startDynamicRose)]
    pub fn start_dynamic_rose(&self, n: JsValue) -> String {
        let n = if n.is_undefined() {
            if crate::compute_pool::available() { WORKER_DIRECTIONS } else { FRAME_DIRECTIONS }
        } else {
            match n.as_f64() {
                Some(x) if x.fract() == 0.0 && (1.0..=DIRECTIONS_MAX as f64).contains(&x) => x as usize,
                _ => {
                    let got = n.as_f64().map_or_else(|| type_name(&n), |x| x.to_string());
                    return format!(
                        "error: startDynamicRose: n must be an integer in [1, {DIRECTIONS_MAX}], got {got}"
                    );
                }
            }
        };
        done(self.with(|s| s.start_rose(n).map_err(|e| format!("error: startDynamicRose: {e}"))), &[])
    }

    /// Stops the dynamic rose (its jobs are cancelled); returns "".
    #[wasm_bindgen(js_name = cancelDynamicRose)]
    pub fn cancel_dynamic_rose(&self) -> String {
        self.with(|s| s.cancel_rose()).err().unwrap_or_default()
    }

    /// Starts Compare: a second run of the scenario with one setting `key` = `value` (e.g.
    /// `"corrector.mode", "wave_filter"`), from t = 0 up to now, then in step; returns "" or the
    /// error. A long run up to now goes to a worker: `dpLab.compare().catching_up` says how far.
    #[wasm_bindgen(js_name = startCompare)]
    pub fn start_compare(&self, key: JsValue, value: JsValue) -> String {
        let key = match text_arg(&key, "startCompare", "key") {
            Ok(k) => k,
            Err(e) => return e,
        };
        let value = match value_arg(&value, &key) {
            Ok(v) => v,
            Err(e) => return e.replacen("error: set:", "error: startCompare:", 1),
        };
        let started = self.with(|s| Edit::parse(&key, &value).and_then(|d| s.start_compare(d)));
        done(started, &[&key, &value])
    }

    /// Stops Compare; returns "".
    #[wasm_bindgen(js_name = stopCompare)]
    pub fn stop_compare(&self) -> String {
        self.with(|s| s.stop_compare()).err().unwrap_or_default()
    }

    /// The compared run as JSON (`null` without one): `dpLab.state().compare` (its `catching_up`:
    /// `{fraction, steps, target_steps, target_t}` while its run from t = 0 is in a worker) and
    /// `digest`, the FNV-1a 64 of its snapshot (the same digest: the same run to the last bit,
    /// its whole history included).
    pub fn compare(&self) -> String {
        let out = self.with(|s| {
            let (Some(report), Some(c)) = (s.state().compare, s.compare()) else { return "null".to_owned() };
            // The report's object with one member more (its serialiser is the state report's).
            let json = serde_json::to_string(&report).unwrap_or_default();
            match json.strip_suffix('}') {
                Some(open) => format!("{open},\"digest\":\"{}\"}}", digest(&c.sim().snapshot())),
                None => "null".to_owned(),
            }
        });
        out.unwrap_or_else(|e| format!("error: compare: {e}"))
    }

    /// The session run's digest: the FNV-1a 64 of its snapshot, as 16 hex digits (two runs with
    /// one digest are the same run to the last bit, their histories included).
    pub fn digest(&self) -> String {
        self.with(|s| digest(&s.sim().snapshot())).unwrap_or_else(|e| format!("error: digest: {e}"))
    }
}
