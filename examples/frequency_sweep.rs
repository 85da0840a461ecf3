//! The core as a library: how much wave-frequency thrust the dynamical corrector keeps from the
//! thrusters, across sea frequencies (a parameter sweep, the researcher's use of DP Lab).
//!
//! For each wave frequency ω, paper1's set-up runs twice to its end (1000 s) with that single ω:
//! once with the paper's whole system (the corrector dynamical from the start, re-tuned to the
//! estimator's ω̂, spec §11–§13, paper (37)–(51)), once with the corrector off. The table gives
//! the wave-frequency amplitude of τ fitted over the last 200 s (spec §15's fit, as `dp-sim run`
//! by default) and the ratio off / dynamical: the corrector's suppression at that frequency.
//! Above π/h (0.785 rad/s with paper1's h = 4 s) the estimator sees the sea at its alias (the
//! app's Estimator panel says so), and the suppression is gone.
//!
//! ```text
//! cargo run --release --example frequency_sweep            # ω = 0.3 … 0.9 rad/s
//! cargo run --release --example frequency_sweep -- 0.455   # the frequencies given
//! ```

use std::process::ExitCode;

use dp_lab::sim::{ScenarioConfig, Simulation, WaveThrust};

/// The sea frequencies of the default sweep [rad/s] (paper1's sea is 0.455 rad/s).
const DEFAULT_OMEGAS: [f64; 8] = [0.3, 0.35, 0.4, 0.455, 0.55, 0.7, 0.75, 0.9];

/// The amplitude fit's window: the last 200 s, as `dp-sim run` by default. (Over the app's four
/// periods the residual of the dynamical corrector, tens of newtons, varies with the window by up
/// to a factor of 60: it is the model's nonlinearity, not a sinusoid at ω.)
const FIT_WINDOW_S: f64 = 200.0;

/// paper1 at one wave frequency and corrector mode, run to its end; the fitted wave-frequency
/// amplitude of τ = (X, Y, N) [N, N, N·m] and the estimator's last ω̂ [rad/s].
fn run(omega_rad_s: f64, mode: &str) -> Result<([f64; 3], f64), String> {
    let config = ScenarioConfig::preset("paper1")
        .and_then(|c| c.with_set("wave.omega", &omega_rad_s.to_string()))
        .and_then(|c| c.with_set("corrector.mode", mode))
        .map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(config).map_err(|e| e.to_string())?;
    sim.run(|_| {}).map_err(|e| e.to_string())?;
    match sim.wave_thrust(FIT_WINDOW_S * omega_rad_s / std::f64::consts::TAU) {
        Some(WaveThrust::Fitted(a)) => Ok(([a.x, a.y, a.z], sim.omega_hat())),
        Some(WaveThrust::Settling { ready_at_s }) => {
            Err(format!("the fit window is still settling (until t = {ready_at_s:.1} s)"))
        }
        None => Err("no step was taken".into()),
    }
}

fn main() -> ExitCode {
    let mut omegas = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.parse::<f64>() {
            Ok(w) if w.is_finite() && w > 0.0 => omegas.push(w),
            _ => {
                eprintln!("frequency_sweep: `{arg}` is not a wave frequency (a positive number in rad/s)");
                return ExitCode::from(2);
            }
        }
    }
    if omegas.is_empty() {
        omegas.extend(DEFAULT_OMEGAS);
    }

    println!("paper1 at each ω, 1000 s; wave-frequency amplitude of τ over the last {FIT_WINDOW_S} s");
    println!(
        "{:>9} {:>9}  {:>10} {:>10}  {:>10} {:>10}  {:>8} {:>8}",
        "ω rad/s", "ω^ rad/s", "X dyn N", "X off N", "N dyn N·m", "N off N·m", "X off/dyn", "N off/dyn"
    );
    for w in omegas {
        let rows = run(w, "dynamical").and_then(|dynamical| run(w, "off").map(|off| (dynamical, off)));
        match rows {
            Ok(((dyn_amp, omega_hat), (off_amp, _))) => println!(
                "{w:>9.3} {omega_hat:>9.4}  {:>10.3e} {:>10.3e}  {:>10.3e} {:>10.3e}  {:>8.0}× {:>8.0}×",
                dyn_amp[0],
                off_amp[0],
                dyn_amp[2],
                off_amp[2],
                off_amp[0] / dyn_amp[0],
                off_amp[2] / dyn_amp[2],
            ),
            Err(e) => {
                eprintln!("frequency_sweep: ω = {w} rad/s: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
