//! The headless runner `dp-sim`: runs any scenario and streams the CSV of spec §15.
//!
//! `dp-sim run --scenario paper1 --set corrector.mode=off --csv out.csv --summary out.json`

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use serde::Serialize;

use crate::sim::fit::WaveFit;
use crate::sim::scenario::PRESETS;
use crate::sim::signals::{csv_header, write_csv_row};
use crate::sim::{ScenarioConfig, Simulation};

/// Command line of `dp-sim`.
#[derive(Debug, Parser)]
#[command(
    name = "dp-sim",
    version,
    about = "Headless DP Lab runs (Vedyakova 2020): CSV of spec §15 and a JSON summary"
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
        /// CSV output file (spec §15), written as the run goes.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// JSON summary output file.
        #[arg(long)]
        summary: Option<PathBuf>,
        /// Log every N-th step.
        #[arg(long, default_value_t = 1)]
        every: u64,
        /// Window FROM:TO (seconds) for the wave-frequency thrust amplitude fit; repeatable.
        /// Default: the last 200 s.
        #[arg(long = "window", value_name = "FROM:TO")]
        windows: Vec<String>,
    },
    /// Print the full TOML of a scenario (a preset with the file and --set applied).
    Config {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// List the presets.
    Scenarios,
    /// List every key that --set accepts.
    Keys,
}

#[derive(Debug, clap::Args)]
struct ScenarioArgs {
    /// Preset to start from.
    #[arg(long, default_value = "paper1")]
    scenario: String,
    /// A TOML file laid over the preset (all of it, as printed by `dp-sim config`, or only some keys).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Set one dotted key, e.g. `--set corrector.mode=off --set wave.omega=0.3`; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

impl ScenarioArgs {
    fn build(&self) -> Result<ScenarioConfig> {
        let mut c = ScenarioConfig::preset(&self.scenario)?;
        if let Some(path) = &self.config {
            let text =
                std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
            c = c.overlay_toml(&text).with_context(|| format!("in {}", path.display()))?;
        }
        for kv in &self.sets {
            let Some((k, v)) = kv.split_once('=') else {
                bail!("--set {kv}: expected KEY=VALUE, for example --set corrector.mode=off");
            };
            c = c.with_set(k.trim(), v).with_context(|| format!("--set {kv}"))?;
        }
        Ok(c)
    }
}

/// One fit window of the summary.
#[derive(Debug, Serialize)]
struct WindowSummary {
    from_s: f64,
    to_s: f64,
    samples: usize,
    /// Fitted amplitude of τ at the active wave frequency \[N, N, N·m\]; null if the window is too short.
    wave_thrust_amp: Option<[f64; 3]>,
}

/// The JSON summary.
#[derive(Debug, Serialize)]
struct Summary {
    scenario: String,
    steps: u64,
    rows: u64,
    t_sim_s: f64,
    wall_seconds: f64,
    steps_per_second: f64,
    retunes: u64,
    tuning_failures: u64,
    final_eta: [f64; 3],
    final_omega_hat: f64,
    final_w_true: f64,
    windows: Vec<WindowSummary>,
}

fn parse_window(text: &str, t_end: f64) -> Result<(f64, f64)> {
    let parsed = text
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)));
    match parsed {
        Some((a, b)) if a.is_finite() && b.is_finite() && 0.0 <= a && a < b && b <= t_end => Ok((a, b)),
        _ => bail!(
            "--window {text}: expected FROM:TO with 0 ≤ FROM < TO ≤ t_end = {t_end} s, for example 300:500"
        ),
    }
}

/// Runs the command line; errors carry their context for `{:#}`.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Scenarios => {
            for p in PRESETS {
                println!("{p}");
            }
            Ok(())
        }
        Command::Keys => {
            for k in ScenarioConfig::keys() {
                println!("{k}");
            }
            Ok(())
        }
        Command::Config { scenario } => {
            print!("{}", scenario.build()?.to_toml());
            Ok(())
        }
        Command::Run { scenario, csv, summary, every, windows } => {
            let config = scenario.build()?;
            if every == 0 {
                bail!("--every 0: must be ≥ 1");
            }
            let mut fits: Vec<(f64, f64, WaveFit)> = if windows.is_empty() {
                let from = (config.t_end - 200.0).max(0.0);
                vec![(from, config.t_end, WaveFit::new(from))]
            } else {
                windows
                    .iter()
                    .map(|w| parse_window(w, config.t_end).map(|(a, b)| (a, b, WaveFit::new(a))))
                    .collect::<Result<_>>()?
            };
            let mut out = match &csv {
                Some(path) => {
                    let f = File::create(path).with_context(|| format!("creating {}", path.display()))?;
                    let mut w = BufWriter::new(f);
                    writeln!(w, "{}", csv_header())?;
                    Some(w)
                }
                None => None,
            };
            let steps = config.steps();
            let progress = if std::io::stderr().is_terminal() && steps > 20_000 {
                indicatif::ProgressBar::new(steps)
            } else {
                indicatif::ProgressBar::hidden()
            };
            let mut sim = Simulation::with_history(config, 1)?;
            let started = Instant::now();
            let mut line = String::with_capacity(1024);
            let mut rows = 0u64;
            while sim.step_index() < steps {
                let k = sim.step_index();
                let s = sim.step().with_context(|| format!("running {}", sim.config().name))?;
                for (from, to, fit) in fits.iter_mut() {
                    if s.t >= *from && s.t <= *to {
                        fit.add(s.t, s.wave_phase, &s.tau);
                    }
                }
                if k % every == 0 {
                    if let Some(w) = out.as_mut() {
                        line.clear();
                        write_csv_row(&s, &mut line);
                        w.write_all(line.as_bytes()).context("writing the CSV")?;
                    }
                    rows += 1;
                }
                if k % 500 == 0 {
                    progress.set_position(k);
                }
            }
            if let Some(mut w) = out {
                w.flush().context("writing the CSV")?;
            }
            progress.finish_and_clear();
            let wall = started.elapsed().as_secs_f64();
            if let Some(path) = summary {
                let eta = sim.state().fixed_rows::<3>(3);
                let last = sim.last_sample();
                let report = Summary {
                    scenario: sim.config().name.clone(),
                    steps,
                    rows,
                    t_sim_s: sim.time(),
                    wall_seconds: wall,
                    steps_per_second: steps as f64 / wall.max(1e-9),
                    retunes: sim.stats().retunes,
                    tuning_failures: sim.stats().tuning_failures,
                    final_eta: [eta[0], eta[1], eta[2]],
                    final_omega_hat: sim.omega_hat(),
                    final_w_true: last.map_or(0.0, |s| s.w_true),
                    windows: fits
                        .iter()
                        .map(|(a, b, fit)| WindowSummary {
                            from_s: *a,
                            to_s: *b,
                            samples: fit.len(),
                            wave_thrust_amp: fit.amplitude().map(Into::into),
                        })
                        .collect(),
                };
                let text = serde_json::to_string_pretty(&report)?;
                std::fs::write(&path, text + "\n").with_context(|| format!("writing {}", path.display()))?;
            }
            Ok(())
        }
    }
}
