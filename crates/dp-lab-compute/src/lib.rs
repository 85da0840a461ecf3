//! The compute module of the page: the simulation core's long computations behind a small
//! wasm-bindgen surface, for a dedicated Web Worker (`web/compute/worker.js`) that steps a job in
//! slices between which it reads its messages (a cancel). Built at opt-level 3 with LTO
//! (`wasm-compute` profile), apart from the page's size-optimised module; the numbers are the
//! core's, the same arithmetic as `dp-sim` (libm on every target, IEEE f64), so a direction's
//! result equals the CLI's to the last bit.
//!
//! ```js
//! const s = new DirectionJob(tomlText, 90);  // throws the scenario's error
//! while (!s.done()) s.advance(20000);        // steps taken; s.runs() the trials finished
//! s.result_n();                              // the largest load held [N]
//! const c = new CatchUpJob(tomlText, 65536, 6000); // paper1 to t = 300 s
//! while (!c.done()) c.advance(20000);
//! c.snapshot();                               // Uint8Array, for Simulation::restore in the page
//! ```

use dp_lab_core::ScenarioConfig;
use dp_lab_core::capability::dynamic::DirectionSearch;
use dp_lab_core::simulation::Simulation;
use wasm_bindgen::prelude::*;

/// The scenario of a job, from the TOML the page sends ([`ScenarioConfig::to_toml`], validated).
fn scenario(toml: &str) -> Result<ScenarioConfig, JsError> {
    ScenarioConfig::from_toml(toml).map_err(|e| JsError::new(&e.to_string()))
}

/// One direction of the dynamic capability rose: the bisection of
/// [`dp_lab_core::capability::dynamic`] in direction θ, stepped within budgets.
#[wasm_bindgen]
pub struct DirectionJob {
    search: DirectionSearch,
}

#[wasm_bindgen]
impl DirectionJob {
    /// The search in direction `theta_deg` \[deg\] of the scenario `toml`.
    #[wasm_bindgen(constructor)]
    pub fn new(toml: &str, theta_deg: f64) -> Result<DirectionJob, JsError> {
        let c = scenario(toml)?;
        let search = DirectionSearch::new(&c, theta_deg).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(DirectionJob { search })
    }

    /// Takes up to `budget` steps (a whole number ≥ 0; fractions and negatives count as 0);
    /// returns the steps taken.
    pub fn advance(&mut self, budget: f64) -> f64 {
        self.search.advance(budget.max(0.0) as u64) as f64
    }

    /// The bisection has finished.
    pub fn done(&self) -> bool {
        self.search.done()
    }

    /// The trials finished (whole runs of the closed loop).
    pub fn runs(&self) -> f64 {
        self.search.runs as f64
    }

    /// The largest load held \[N\], once done.
    pub fn result_n(&self) -> Option<f64> {
        self.search.result_n()
    }
}

/// A run brought from t = 0 to a step (Compare's compared run, a share link's `t=`), stepped in
/// slices, then handed over as its snapshot ([`Simulation::snapshot`]), which the page restores
/// ([`Simulation::restore`]) and steps on bit for bit.
#[wasm_bindgen]
pub struct CatchUpJob {
    sim: Simulation,
    target: u64,
}

#[wasm_bindgen]
impl CatchUpJob {
    /// The scenario `toml` at t = 0 with a history of `capacity` samples, to be stepped `steps`
    /// steps (whole numbers; fractions and negatives count as 0).
    #[wasm_bindgen(constructor)]
    pub fn new(toml: &str, capacity: f64, steps: f64) -> Result<CatchUpJob, JsError> {
        let capacity = capacity.max(1.0) as usize;
        let sim =
            Simulation::with_history(scenario(toml)?, capacity).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(CatchUpJob { sim, target: steps.max(0.0) as u64 })
    }

    /// Takes up to `budget` steps towards the target (none after a divergence, which ends the
    /// run as the page's frames end it); returns the steps taken so far.
    pub fn advance(&mut self, budget: f64) -> f64 {
        for _ in 0..budget.max(0.0) as u64 {
            if self.done() || self.sim.step().is_err() {
                break;
            }
        }
        self.sim.step_index() as f64
    }

    /// At the target, or diverged before it.
    pub fn done(&self) -> bool {
        self.sim.step_index() >= self.target || self.sim.error().is_some()
    }

    /// The run's snapshot now.
    pub fn snapshot(&self) -> Vec<u8> {
        self.sim.snapshot()
    }
}

/// Steps/s of the core in this module: `steps` steps of the scenario `toml` (its history ring
/// of one sample, as the rose's trials run) and the steps taken; the caller times it
/// (`performance.now()`: the core has no clock). For the measure of the worker's speed against
/// native (web/tests/compute.spec.mjs).
#[wasm_bindgen]
pub fn run_steps(toml: &str, steps: f64) -> Result<f64, JsError> {
    let mut sim = Simulation::with_history(scenario(toml)?, 1).map_err(|e| JsError::new(&e.to_string()))?;
    let mut taken = 0u64;
    for _ in 0..steps.max(0.0) as u64 {
        if sim.step().is_err() {
            break;
        }
        taken += 1;
    }
    Ok(taken as f64)
}
