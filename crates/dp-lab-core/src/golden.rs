//! Checkpoints of a run (η, τ, ω̂ at chosen times) and their comparison, shared by the native and
//! wasm32 golden tests so that both targets are held to the same numbers.

use serde::{Deserialize, Serialize};

use super::error::{ConfigError, SimError};
use super::scenario::ScenarioConfig;
use super::simulation::Simulation;

/// Times of the `paper1` golden file \[s\].
pub const GOLDEN_TIMES: [f64; 4] = [100.0, 250.0, 600.0, 1000.0];

/// One checkpoint: the logged sample at `t`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Time \[s\].
    pub t: f64,
    /// η \[m, m, rad\].
    pub eta: [f64; 3],
    /// τ \[N, N, N·m\].
    pub tau: [f64; 3],
    /// ω̂ \[rad/s\].
    pub omega_hat: f64,
}

/// The checkpoints of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoints {
    /// What the file pins.
    pub what: String,
    /// In time order.
    pub checkpoints: Vec<Checkpoint>,
}

/// Why a run could not produce its checkpoints.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The configuration is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run diverged.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Runs `config` and records the samples at `times` (on the step grid; the run goes on past
/// `t_end` if a time asks for it).
pub fn checkpoints(config: ScenarioConfig, times: &[f64]) -> Result<Checkpoints, CheckpointError> {
    let what = format!("{}: logged sample (η, τ, ω̂) at the checkpoint times, native run", config.name);
    let mut sim = Simulation::with_history(config, 1)?;
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        let k = (t / sim.config().dt).round() as u64;
        while sim.step_index() < k {
            sim.step()?;
        }
        let s = sim.step()?;
        out.push(Checkpoint { t: s.t, eta: s.eta.into(), tau: s.tau.into(), omega_hat: s.omega_hat });
    }
    Ok(Checkpoints { what, checkpoints: out })
}

impl Checkpoints {
    /// The largest relative difference of any value, `None` if the checkpoint times differ.
    pub fn max_relative_difference(&self, other: &Checkpoints) -> Option<f64> {
        if self.checkpoints.len() != other.checkpoints.len() {
            return None;
        }
        let rel = |a: f64, b: f64| if a == b { 0.0 } else { (a - b).abs() / a.abs().max(b.abs()) };
        let mut worst: f64 = 0.0;
        for (a, b) in self.checkpoints.iter().zip(&other.checkpoints) {
            if a.t != b.t {
                return None;
            }
            for (x, y) in a.eta.iter().chain(&a.tau).zip(b.eta.iter().chain(&b.tau)) {
                worst = worst.max(rel(*x, *y));
            }
            worst = worst.max(rel(a.omega_hat, b.omega_hat));
        }
        Some(worst)
    }
}
