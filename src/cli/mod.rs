//! The headless runner `dp-sim`: runs any scenario and streams the CSV of spec §15.
//!
//! `dp-sim run --scenario paper1 --set corrector.mode=off --csv out.csv --summary out.json`;
//! `dp-sim response` and `dp-sim sweep` compute and measure the frequency response G(jω)
//! (module `response`).
//!
//! Hostile input is refused before anything is written: the configuration file must be a regular
//! file of at most 1 MiB of UTF-8, outputs must be regular files (or not exist yet) that are
//! neither each other nor the configuration file, and the CSV and the summary are written to
//! temporary files next to their targets and renamed over them only at the end, so that a
//! rejected run never truncates an existing file. Exit status: 0 success, 1 the run diverged or an
//! output could not be written, 2 bad usage or configuration (nothing written).

mod csv_sink;
mod exit;
mod files;
mod report;
mod response;

use std::io::{self, BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Parser, Subcommand};

use crate::sim::error::{clip, num};
use crate::sim::fit::FitWindow;
use crate::sim::scenario::PRESETS;
use crate::sim::scenario::file::edits_from_toml;
use crate::sim::thrusters::ThrusterWindow;
use crate::sim::{Edit, ScenarioConfig, SimError, Simulation, TuningError};

use csv_sink::CsvSink;
use exit::to_stdout;
pub use exit::{Failure, report_clap, say};
use files::{OutputPath, check_clashes, read_config};
pub use report::{RunLength, run_length};
use report::{Summary, WindowSummary, parse_window};

pub use files::CONFIG_CAP_BYTES;

/// Command line of `dp-sim`.
#[derive(Debug, Parser)]
#[command(
    name = "dp-sim",
    version,
    about = "Headless DP Lab runs (Vedyakova 2020): CSV of spec §15 and a JSON summary",
    after_help = "Exit status: 0 success; 1 the run diverged (the CSV so far and the summary are \
                  kept) or an output could not be written; 2 bad usage or configuration (nothing \
                  is written)."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write its CSV (and a JSON summary).
    Run {
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// CSV output file (spec §15), a regular file; replaced only when the run ends.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// JSON summary output file, a regular file; replaced only when the run ends.
        #[arg(long)]
        summary: Option<PathBuf>,
        /// Log every N-th step.
        #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
        every: u64,
        /// Window FROM:TO (seconds), half-open [FROM, TO), for the wave-frequency thrust amplitude
        /// fit: a sample at t counts iff FROM ≤ t < TO; 0 ≤ FROM < TO ≤ t_end; repeatable.
        /// Default: the last 200 s.
        #[arg(long = "window", value_name = "FROM:TO", allow_hyphen_values = true)]
        windows: Vec<String>,
    },
    /// Print the full TOML of a scenario (a preset with the file and --set applied), after the
    /// same checks as `run`.
    Config {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// List the presets.
    Scenarios,
    /// List every key that --set accepts.
    Keys,
    /// The closed-loop frequency response G(jω) from the wave η_w (added to the measurement) to the
    /// thrust τ, linearised at the first set-point heading, for the astatic, dynamical (tuned at
    /// --tuned) and off correctors: |G_ii| [N/m, N/m, N·m/rad] and phase [deg] per row.
    Response(response::ResponseArgs),
    /// Measure |G(jω)| with the nonlinear simulation: for each ω and each DOF j one run with a
    /// constant wave at ω in DOF j only (noise off, the first set-point held), the amplitude of
    /// each τ_i fitted over the last third of the run [from, t_end), divided by A_j. The runs are
    /// independent and run in parallel on all cores.
    Sweep(response::SweepArgs),
}

#[derive(Debug, clap::Args)]
struct ScenarioArgs {
    /// Preset to start from.
    #[arg(long, default_value = "paper1")]
    scenario: String,
    /// A TOML file laid over the preset (all of it, as printed by `dp-sim config`, or only some
    /// keys); a regular file of at most 1 MiB.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Set one dotted key, e.g. `--set corrector.mode=off --set wave.omega=0.3`; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    sets: Vec<String>,
}

impl ScenarioArgs {
    /// The one place where a configuration is built: the preset, then the `--config` file, then
    /// every `--set`, validated once. `run` and `config` both come through here (via
    /// [`ScenarioArgs::simulation`]), so they accept and reject the same things.
    fn build(&self) -> Result<ScenarioConfig> {
        let file = match &self.config {
            Some(path) => Some((path.display().to_string(), read_config(path)?)),
            None => None,
        };
        let sets = self.sets.iter().map(|kv| split_set(kv)).collect::<Result<Vec<_>>>()?;

        // Each layer is read on its own first, so that an error says which option it came from;
        // then the core applies all of them and validates once: the order of --set options never
        // matters, and a file's key is named with its line.
        let file_edits = match &file {
            Some((name, text)) => edits_from_toml(text).with_context(|| format!("--config {name}"))?,
            None => Vec::new(),
        };
        let set_edits = sets
            .iter()
            .map(|(k, v)| {
                Edit::parse(k, v).with_context(|| format!("--set {}", clip_40(&format!("{k}={v}"))))
            })
            .collect::<Result<Vec<_>>>()?;
        let context = match &file {
            Some((name, _)) => {
                format!("--scenario {} with --config {name} and the --set options", clip_40(&self.scenario))
            }
            None => format!("--scenario {} with the --set options", clip_40(&self.scenario)),
        };
        let c =
            ScenarioConfig::from_layers(&self.scenario, &file_edits, &set_edits).with_context(|| context)?;
        Ok(c)
    }

    /// The configuration of [`ScenarioArgs::build`] as a simulation at t = 0 (which also runs the
    /// initial tuning), keeping one sample of history.
    fn simulation(&self) -> Result<Simulation> {
        Ok(Simulation::with_history(self.build()?, 1)?)
    }
}

fn split_set(kv: &str) -> Result<(String, String)> {
    match kv.split_once('=') {
        Some((k, v)) => Ok((k.trim().to_string(), v.to_string())),
        None => bail!("--set {}: expected KEY=VALUE, for example --set corrector.mode=off", clip_40(kv)),
    }
}

/// Runs the command line; errors carry their context for `{:#}` and their exit status.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Scenarios => to_stdout(|o| PRESETS.iter().try_for_each(|p| writeln!(o, "{p}"))),
        Command::Keys => to_stdout(|o| ScenarioConfig::keys().iter().try_for_each(|k| writeln!(o, "{k}"))),
        Command::Config { scenario } => {
            let sim = scenario.simulation()?;
            let text = sim.config().to_toml();
            to_stdout(|o| o.write_all(text.as_bytes()))
        }
        Command::Run { scenario, csv, summary, every, windows } => {
            run_scenario(&scenario, csv.as_deref(), summary.as_deref(), every, &windows)
        }
        Command::Response(args) => response::response(&args),
        Command::Sweep(args) => response::sweep(&args),
    }
}

fn run_scenario(
    scenario: &ScenarioArgs,
    csv: Option<&Path>,
    summary: Option<&Path>,
    every: u64,
    windows: &[String],
) -> Result<(), Failure> {
    // --- acceptance: nothing is written before all of it passes (exit 2 otherwise) ---
    if every == 0 {
        return Err(anyhow!("--every 0: must be ≥ 1").into());
    }
    let mut sim = scenario.simulation()?;
    let t_end = sim.config().t_end;
    let mut fits: Vec<FitWindow> = if windows.is_empty() {
        // The default window covers the run's last 200 s, its last sample included.
        let end = run_length(sim.config()).end_s;
        vec![FitWindow::new((end - 200.0).max(0.0), end)]
    } else {
        windows
            .iter()
            .map(|w| parse_window(w, t_end).map(|(a, b)| FitWindow::new(a, b)))
            .collect::<Result<_>>()?
    };
    let mut thruster_windows: Vec<ThrusterWindow> = fits
        .iter()
        .map(|f| ThrusterWindow::new(&sim.model().thrusters, f.from_s, f.to_s, sim.config().dt))
        .collect();
    let csv_path = csv.map(|p| OutputPath::new("--csv", p)).transpose()?;
    let summary_path = summary.map(|p| OutputPath::new("--summary", p)).transpose()?;
    let outputs: Vec<&OutputPath> = csv_path.iter().chain(summary_path.iter()).collect();
    check_clashes(&outputs, scenario.config.as_deref())?;

    // --- the run: outputs go to temporary files, renamed over the targets at the end ---
    let mut csv_out = match &csv_path {
        Some(o) => Some((o, CsvSink::start(o.temporary()?).map_err(|e| o.write_error(e))?)),
        None => None,
    };
    let summary_tmp = summary_path.as_ref().map(|o| o.temporary().map(|t| (o, t))).transpose()?;

    let length = run_length(sim.config());
    let steps = length.steps;
    if !length.exact {
        say(&format!(
            "note: t_end = {} s is not a multiple of dt = {} s: the run stops at t = {} s ({steps} steps)",
            num(t_end),
            num(sim.config().dt),
            num(length.end_s)
        ));
    }
    let progress = if io::stderr().is_terminal() && steps > 20_000 {
        indicatif::ProgressBar::new(steps)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let started = Instant::now();
    let mut rows = 0u64;
    let mut csv_last_t: Option<f64> = None;
    let mut failures_seen = 0u64;
    let mut last_tuning_error: Option<TuningError> = None;
    let mut diverged: Option<SimError> = None;
    while sim.step_index() < steps {
        let k = sim.step_index();
        let step = sim.step();
        let stats = sim.stats();
        if stats.tuning_failures != failures_seen {
            failures_seen = stats.tuning_failures;
            last_tuning_error = stats.last_tuning_error.clone().or(last_tuning_error);
        }
        let s = match step {
            Ok(s) => s,
            Err(e) => {
                diverged = Some(e);
                break;
            }
        };
        for w in fits.iter_mut() {
            w.add(&s);
        }
        for w in thruster_windows.iter_mut() {
            w.add(&s);
        }
        if k % every == 0 {
            match csv_out.as_mut().map(|(_, sink)| sink.push(&s)) {
                Some(Ok(())) => csv_last_t = Some(s.t),
                Some(Err(_)) => {
                    // The writer stopped: its error is the one to report.
                    if let Some((o, sink)) = csv_out.take() {
                        let e =
                            sink.finish().err().unwrap_or_else(|| io::Error::other("the CSV writer stopped"));
                        return Err(o.write_error(e));
                    }
                }
                None => {}
            }
            rows += 1;
        }
        if k % 500 == 0 {
            progress.set_position(k);
        }
    }
    progress.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let done = sim.step_index();

    if let Some((o, tmp)) = summary_tmp {
        let eta = sim.state().fixed_rows::<3>(3);
        let last = sim.last_sample();
        let report = Summary {
            scenario: sim.config().name.clone(),
            status: if diverged.is_some() { "diverged" } else { "ok" },
            error: diverged.as_ref().map(ToString::to_string),
            steps: done,
            rows,
            csv_last_t,
            t_sim_s: sim.time(),
            wall_seconds: wall,
            steps_per_second: done as f64 / wall.max(1e-9),
            retunes: sim.stats().retunes,
            tuning_failures: sim.stats().tuning_failures,
            last_tuning_error: last_tuning_error.as_ref().map(ToString::to_string),
            final_eta: [eta[0], eta[1], eta[2]],
            final_omega_hat: sim.omega_hat(),
            final_w_true: last.map_or(0.0, |s| s.w_true),
            windows: fits.iter().zip(&thruster_windows).map(|(f, t)| WindowSummary::new(f, t)).collect(),
        };
        let mut w = BufWriter::new(tmp);
        serde_json::to_writer_pretty(&mut w, &report).map_err(|e| o.write_error(e))?;
        writeln!(w).map_err(|e| o.write_error(e))?;
        if let Some((c, sink)) = csv_out.take() {
            c.persist_synced(sink.finish().map_err(|e| c.write_error(e))?)?;
        }
        o.persist(w)?;
    } else if let Some((c, sink)) = csv_out.take() {
        c.persist_synced(sink.finish().map_err(|e| c.write_error(e))?)?;
    }

    let failures = sim.stats().tuning_failures;
    if failures > 0 {
        let last = last_tuning_error.map_or("unknown".to_string(), |e| e.to_string());
        say(&format!("warning: {failures} tuning failures; last: {last}"));
    }
    match diverged {
        None => Ok(()),
        Some(e) => {
            let csv_note = match (&csv_path, csv_last_t) {
                (Some(o), Some(t)) => format!("; the CSV {} stops at t = {} s", o.given.display(), num(t)),
                (Some(o), None) => format!("; the CSV {} has no rows", o.given.display()),
                (None, _) => String::new(),
            };
            Err(Failure::Run(anyhow!("running {}: {e}{csv_note}", sim.config().name)))
        }
    }
}

/// User text in a message, cut to 40 characters.
fn clip_40(text: &str) -> String {
    clip(text, 40)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(num(10.0), "10");
        assert_eq!(num(0.05), "0.05");
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(-1.234567e-7), "-1.23457e-7");
        assert_eq!(num(10.000000000000002), "10");
        assert_eq!(num(999999.7), "1e6");
        assert_eq!(num(123456.0), "123456");
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn a_run_never_goes_past_t_end() {
        let mut c = ScenarioConfig::paper1();
        assert_eq!(run_length(&c), RunLength { steps: 20_000, end_s: 1000.0, exact: true });
        c.t_end = 10.03;
        let l = run_length(&c);
        assert_eq!((l.steps, l.exact), (200, false));
        assert!(l.end_s <= c.t_end);
        c.t_end = 10.049;
        assert_eq!(run_length(&c).steps, 200);
        c.t_end = 0.3;
        c.dt = 0.1;
        assert_eq!(run_length(&c), RunLength { steps: 3, end_s: 3.0 * 0.1, exact: true });
    }

    #[test]
    fn windows_are_half_open_and_checked() {
        assert_eq!(parse_window("300:500", 1000.0).ok(), Some((300.0, 500.0)));
        for bad in ["-10:100", "nan:100", "0:inf", "500:300", "100:100", "0:2000", "x", "1:y"] {
            let e = parse_window(bad, 1000.0).expect_err(bad).to_string();
            assert!(e.starts_with("--window"), "{e}");
            assert!(e.len() < 160, "{e}");
        }
    }
}
