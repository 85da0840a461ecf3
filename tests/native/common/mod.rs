//! Helpers shared by the native integration tests.
#![allow(dead_code)]

#[cfg(feature = "gui")]
pub mod harness;

use dp_lab::sim::Sample;
use dp_lab::sim::fit::FitWindow;
use dp_lab::sim::{ScenarioConfig, Simulation};

/// Runs a configuration to `t_end` and returns every sample.
pub fn run(config: ScenarioConfig) -> Vec<Sample> {
    let steps = config.steps() as usize;
    let mut sim = Simulation::with_history(config, 1).expect("valid config");
    let mut out = Vec::with_capacity(steps);
    sim.run(|s| out.push(*s)).expect("the run must not diverge");
    out
}

/// Fitted wave-frequency amplitude of τ over samples with `from ≤ t < to` (the core's half-open
/// [`FitWindow`], as the CLI uses it).
pub fn wave_thrust(samples: &[Sample], from: f64, to: f64) -> [f64; 3] {
    let mut w = FitWindow::new(from, to);
    samples.iter().for_each(|s| w.add(s));
    w.fit().amplitude().expect("window long enough").into()
}

/// Mean of `f` over samples with `from ≤ t < to`.
pub fn mean(samples: &[Sample], from: f64, to: f64, f: impl Fn(&Sample) -> f64) -> f64 {
    let w: Vec<f64> = samples.iter().filter(|s| s.t >= from && s.t < to).map(f).collect();
    w.iter().sum::<f64>() / w.len() as f64
}

/// Runs `sim` on to `to_s`; the largest distance from the set-point over [from, to) \[m\].
pub fn max_offset_m(sim: &mut Simulation, from_s: f64, to_s: f64) -> f64 {
    let mut worst: f64 = 0.0;
    while sim.time() < to_s {
        let s = sim.step().expect("no divergence");
        if s.t >= from_s {
            worst = worst.max((s.eta.x - s.eta_star.x).hypot(s.eta.y - s.eta_star.y));
        }
    }
    worst
}
