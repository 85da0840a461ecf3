//! The page's compute pool as the app sees it: `window.dpLabCompute` (web/compute/pool.js), a pool
//! of dedicated Web Workers on the compute module (crates/dp-lab-compute: the core at opt-level
//! 3), one per core but one, 1 to 8 (the page's frames keep a core). A job is started with its
//! scenario as TOML ([`ScenarioConfig::to_toml`](crate::sim::ScenarioConfig::to_toml)), its state
//! polled (each frame, and by `dpLab.capability()`), and it is cancelled when its [`PoolJob`] is
//! dropped.
//!
//! Natively there is no pool: [`available`] is false and the app computes in its frames, as it
//! does in a page where workers cannot start (no `Worker`, a page from the file system, a
//! Content-Security-Policy that forbids them: [`why_not`] says which, for the one notice).

/// Where a pool job stands (pool.js's `state`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JobState {
    /// Tasks are queued or running.
    Running,
    /// Every task has its result.
    Done,
    /// Stopped by a cancel.
    Cancelled,
    /// The workers could not run it (they failed to start, or a task failed): see the error.
    Failed,
}

/// A rose job's state as polled.
#[derive(Debug, Clone, PartialEq)]
pub struct RoseState {
    /// Where the job stands.
    pub state: JobState,
    /// The largest load held per direction \[N\], `None` while that direction runs.
    pub values_n: Vec<Option<f64>>,
    /// The trials finished per direction.
    pub runs: Vec<u64>,
    /// Why it failed ("" otherwise).
    pub error: String,
    /// The workers of the pool.
    pub workers: usize,
}

/// A catch-up job's state as polled: a run being brought from t = 0 to a step.
#[derive(Debug, Clone, PartialEq)]
pub struct CatchUpState {
    /// Where the job stands.
    pub state: JobState,
    /// The steps taken so far.
    pub steps: u64,
    /// Why it failed ("" otherwise).
    pub error: String,
}

/// A job of the pool; dropping it cancels it.
#[derive(Debug)]
pub struct PoolJob {
    /// pool.js's id of the job.
    id: f64,
}

impl Drop for PoolJob {
    fn drop(&mut self) {
        imp::cancel(self.id);
    }
}

impl PoolJob {
    /// The state of a rose job (`None` if the pool no longer knows it).
    pub fn rose(&self) -> Option<RoseState> {
        imp::rose(self.id)
    }

    /// The state of a catch-up job (`None` if the pool no longer knows it).
    pub fn catch_up(&self) -> Option<CatchUpState> {
        imp::catch_up(self.id)
    }

    /// A finished catch-up's snapshot ([`crate::sim::Simulation::snapshot`]), handed over once.
    pub fn take_snapshot(&self) -> Option<Vec<u8>> {
        imp::take_snapshot(self.id)
    }
}

/// The pool can run jobs here (as far as is known before one is tried).
pub fn available() -> bool {
    imp::available()
}

/// Why the pool cannot run jobs here, for the notice.
pub fn why_not() -> String {
    imp::why_not()
}

/// Starts the dynamic rose of the scenario `toml` in the directions θ \[deg\], one task per
/// direction (the roses before it are cancelled); `None` without a pool.
pub fn start_rose(toml: &str, theta_deg: &[f64]) -> Option<PoolJob> {
    imp::start_rose(toml, theta_deg).map(|id| PoolJob { id })
}

/// Starts a catch-up: the scenario `toml` run from t = 0 for `steps` steps (fewer if it
/// diverges) with a history of `capacity` samples, on a worker, which then sends the run's
/// snapshot back; `None` without a pool.
pub fn start_catch_up(toml: &str, capacity: usize, steps: u64) -> Option<PoolJob> {
    imp::start_catch_up(toml, capacity, steps).map(|id| PoolJob { id })
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use super::{CatchUpState, RoseState};

    pub fn available() -> bool {
        false
    }
    pub fn why_not() -> String {
        "the native app computes in its frames".into()
    }
    pub fn start_rose(_toml: &str, _theta_deg: &[f64]) -> Option<f64> {
        None
    }
    pub fn rose(_id: f64) -> Option<RoseState> {
        None
    }
    pub fn cancel(_id: f64) {}
    pub fn start_catch_up(_toml: &str, _capacity: usize, _steps: u64) -> Option<f64> {
        None
    }
    pub fn catch_up(_id: f64) -> Option<CatchUpState> {
        None
    }
    pub fn take_snapshot(_id: f64) -> Option<Vec<u8>> {
        None
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::{Array, Function, Reflect};
    use wasm_bindgen::{JsCast as _, JsValue};

    use super::{CatchUpState, JobState, RoseState};

    /// `window.dpLabCompute`, if the page defines it.
    fn api() -> Option<JsValue> {
        let window = web_sys::window()?;
        let api = Reflect::get(&window, &JsValue::from_str("dpLabCompute")).ok()?;
        api.is_object().then_some(api)
    }

    /// `dpLabCompute[name](...args)`; `None` if it is missing or throws.
    fn call(name: &str, args: &[JsValue]) -> Option<JsValue> {
        let api = api()?;
        let f: Function = Reflect::get(&api, &JsValue::from_str(name)).ok()?.dyn_into().ok()?;
        f.apply(&api, &args.iter().collect::<Array>()).ok()
    }

    fn field(v: &JsValue, name: &str) -> JsValue {
        Reflect::get(v, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED)
    }

    pub fn available() -> bool {
        call("available", &[]).and_then(|v| v.as_bool()).unwrap_or(false)
    }

    pub fn why_not() -> String {
        if api().is_none() {
            return "the page has no compute pool (compute/pool.js did not load)".into();
        }
        let failed = call("stats", &[]).map(|s| field(&s, "failed")).and_then(|f| f.as_string());
        failed.unwrap_or_else(|| "Web Workers cannot start here".into())
    }

    pub fn start_rose(toml: &str, theta_deg: &[f64]) -> Option<f64> {
        let theta: Array = theta_deg.iter().map(|t| JsValue::from_f64(*t)).collect();
        call("startRose", &[JsValue::from_str(toml), theta.into()])?.as_f64()
    }

    pub fn rose(id: f64) -> Option<RoseState> {
        let r = call("rose", &[JsValue::from_f64(id)])?;
        let state = job_state(&r)?;
        let numbers = |name: &str| -> Vec<Option<f64>> {
            field(&r, name)
                .dyn_into::<Array>()
                .map(|a| a.iter().map(|v| v.as_f64()).collect())
                .unwrap_or_default()
        };
        let runs = numbers("runs").into_iter().map(|v| v.unwrap_or(0.0).max(0.0) as u64).collect();
        Some(RoseState {
            state,
            values_n: numbers("values"),
            runs,
            error: field(&r, "error").as_string().unwrap_or_default(),
            workers: field(&r, "workers").as_f64().unwrap_or(0.0).max(0.0) as usize,
        })
    }

    pub fn cancel(id: f64) {
        call("cancel", &[JsValue::from_f64(id)]);
    }

    fn job_state(r: &JsValue) -> Option<JobState> {
        Some(match field(r, "state").as_string()?.as_str() {
            "running" => JobState::Running,
            "done" => JobState::Done,
            "cancelled" => JobState::Cancelled,
            _ => JobState::Failed,
        })
    }

    pub fn start_catch_up(toml: &str, capacity: usize, steps: u64) -> Option<f64> {
        let args =
            [JsValue::from_str(toml), JsValue::from_f64(capacity as f64), JsValue::from_f64(steps as f64)];
        call("startCatchUp", &args)?.as_f64()
    }

    pub fn catch_up(id: f64) -> Option<CatchUpState> {
        let r = call("catchUp", &[JsValue::from_f64(id)])?;
        Some(CatchUpState {
            state: job_state(&r)?,
            steps: field(&r, "steps").as_f64().unwrap_or(0.0).max(0.0) as u64,
            error: field(&r, "error").as_string().unwrap_or_default(),
        })
    }

    pub fn take_snapshot(id: f64) -> Option<Vec<u8>> {
        let bytes: js_sys::Uint8Array = call("takeSnapshot", &[JsValue::from_f64(id)])?.dyn_into().ok()?;
        Some(bytes.to_vec())
    }
}
