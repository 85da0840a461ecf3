//! The headless runner `dp-sim`: runs any scenario and streams the CSV of spec §15.
//!
//! `dp-sim run --scenario paper1 --set corrector.mode=off --csv out.csv --summary out.json`;
//! `dp-sim response` and `dp-sim sweep` compute and measure the frequency response G(jω)
//! (module `response`); `dp-sim compare` runs arms of one scenario side by side (module `compare`).
//!
//! Hostile input is refused before anything is written: the configuration file must be a regular
//! file of at most 1 MiB of UTF-8, outputs must be regular files (or not exist yet) that are
//! neither each other nor the configuration file, and the CSV and the summary are written to
//! temporary files next to their targets and renamed over them only at the end, so that a
//! rejected run never truncates an existing file; a run whose work or CSV would be too large is
//! refused before it starts (`budget`), and SIGINT, SIGTERM or SIGHUP remove the temporary files
//! (`interrupt`). Exit status: 0 success, 1 the run diverged or an output could not be written,
//! 2 bad usage or configuration (nothing written), 128 + the signal's number when interrupted.

mod budget;
mod capability;
mod compare;
mod csv_sink;
mod exit;
mod files;
mod interrupt;
mod lesson;
mod progress;
mod report;
mod response;
mod run;

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

use crate::sim::error::{clip, num};
use crate::sim::scenario::file::edits_from_toml;
use crate::sim::scenario::validate::bounds::SETS_MAX;
use crate::sim::scenario::validate::bounds_table;
use crate::sim::scenario::{PRESETS, preset_list};
use crate::sim::{Edit, ScenarioConfig, Simulation};

use exit::to_stdout;
pub use exit::{Failure, report_clap, say};
use files::read_config;
pub use report::{RunLength, run_length};

pub use files::CONFIG_CAP_BYTES;

/// Command line of `dp-sim`.
#[derive(Debug, Parser)]
#[command(
    name = "dp-sim",
    version,
    about = "Headless DP Lab runs (Vedyakova 2020): CSV of spec §15 and a JSON summary",
    after_help = "Exit status: 0 success; 1 the run diverged (the CSV so far and the summary are \
                  kept) or an output could not be written; 2 bad usage or configuration (nothing \
                  is written); 130, 143, 129 interrupted by SIGINT, SIGTERM, SIGHUP (the temporary \
                  outputs are removed, the targets kept)."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write its CSV (and a JSON summary).
    Run(run::RunArgs),
    /// Print the full TOML of a scenario (a preset with the file and --set applied), after the
    /// same checks as `run`.
    Config {
        #[command(flatten)]
        scenario: ScenarioArgs,
    },
    /// List the presets, one a line: name, a tab, what it is.
    Scenarios,
    /// Print every bound of the configuration's rules (min, max, unit, meaning) and the key each
    /// single-bound key is checked against.
    Bounds {
        /// As JSON: {"bounds": {NAME: {"min", "max", "unit", "meaning"}}, "keys": {KEY: NAME}}.
        #[arg(long)]
        json: bool,
    },
    /// List every key that --set accepts.
    Keys,
    /// The closed-loop frequency response G(jω) from the wave η_w (added to the measurement) to the
    /// thrust τ, linearised at the first set-point heading, for the astatic, dynamical (tuned at
    /// --tuned) and off correctors and the wave filter (ω_o = --tuned): |G_ii| [N/m, N/m,
    /// N·m/rad] and phase [deg] per row.
    Response(response::ResponseArgs),
    /// Measure |G(jω)| with the nonlinear simulation: for each ω and each DOF j one run with a
    /// constant wave at ω in DOF j only (noise off, the first set-point held), the amplitude of
    /// each τ_i fitted over the last third of the run [from, t_end), divided by A_j. The runs are
    /// independent and run in parallel on all cores.
    Sweep(response::SweepArgs),
    /// Run two or more arms of one scenario in parallel (each arm: KEY=VALUE edits over it, the
    /// same seed, sea and events) and print, per arm, the wave-band thrust, the position error's
    /// mean and RMS over a window, the thrusters' wear, power and energy, and the largest position
    /// error since the last event.
    Compare(compare::CompareArgs),
    /// The thrust capability rose (teaching only, in the spirit of DNV-ST-0111 level 1): per
    /// body-frame direction of a force with zero moment, the largest one the thrusters balance
    /// (intact, after each single failure and the worst one, with thrusters.allocation), and with
    /// --dynamic the largest constant load the closed loop holds within the footprint
    /// capability.footprint_m / capability.footprint_deg (runs in parallel on all cores).
    Capability(capability::CapabilityArgs),
    /// Lessons (docs/LESSONS.md): `dp-sim lesson check FILE…` validates each lesson file, runs
    /// every step's set-up and prints each of its claims with the measured value and whether it
    /// holds (exit 1 if one fails, 2 if a file is invalid).
    Lesson(lesson::LessonArgs),
}

#[derive(Debug, clap::Args)]
struct ScenarioArgs {
    #[arg(long, default_value = PRESETS[0].name, help = preset_help())]
    scenario: String,
    /// A TOML file laid over the preset (all of it, as printed by `dp-sim config`, or only some
    /// keys); a regular file of at most 1 MiB.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Set one dotted key, e.g. `--set corrector.mode=off --set wave.omega=0.3`; repeatable, each
    /// key once. Overrides the --config file: a single value (wave.omega, setpoint) replaces the
    /// file's schedule it stands for.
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
        if self.sets.len() > SETS_MAX {
            bail!("--set: at most {SETS_MAX} options (got {})", self.sets.len());
        }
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
        refuse_repeated(&set_edits)?;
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

/// The same key in two `--set` options: refused as share links refuse it (the last would
/// silently win), naming the key.
fn refuse_repeated(edits: &[Edit]) -> Result<()> {
    for (i, e) in edits.iter().enumerate() {
        if edits[..i].iter().any(|d| d.key() == e.key()) {
            bail!("--set {}: given twice; give each key once (links refuse it too)", e.key());
        }
    }
    Ok(())
}

/// `dp-sim`'s process: parses the command line, runs it, prints an error as `error: …` (with its
/// context, `{:#}`) and returns the exit status.
pub fn main() -> i32 {
    match Cli::try_parse() {
        Err(e) => report_clap(&e),
        Ok(cli) => match run(cli) {
            Ok(()) => 0,
            Err(failure) => {
                if let Some(e) = failure.error() {
                    say(&format!("error: {e:#}"));
                }
                failure.exit_code()
            }
        },
    }
}

/// Runs the command line; errors carry their context for `{:#}` and their exit status.
pub fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Scenarios => {
            to_stdout(|o| PRESETS.iter().try_for_each(|p| writeln!(o, "{}\t{}", p.name, p.description)))
        }
        Command::Bounds { json } => print_bounds(json),
        Command::Keys => to_stdout(|o| ScenarioConfig::keys().iter().try_for_each(|k| writeln!(o, "{k}"))),
        Command::Config { scenario } => {
            let sim = scenario.simulation()?;
            let text = sim.config().to_toml();
            to_stdout(|o| o.write_all(text.as_bytes()))
        }
        Command::Run(args) => run::run_scenario(&args),
        Command::Response(args) => response::response(&args),
        Command::Sweep(args) => response::sweep(&args),
        Command::Compare(args) => compare::compare(&args),
        Command::Capability(args) => capability::capability(&args),
        Command::Lesson(args) => lesson::lesson(&args),
    }
}

/// The help of `--scenario`: the presets of the core's table.
fn preset_help() -> String {
    format!("Preset to start from: {} (`dp-sim scenarios` describes them)", preset_list())
}

/// `dp-sim bounds`: the core's bounds as JSON, or one readable line each.
fn print_bounds(json: bool) -> Result<(), Failure> {
    let table = bounds_table();
    if json {
        let text = serde_json::to_string_pretty(&table).map_err(|e| Failure::Run(e.into()))?;
        return to_stdout(|o| writeln!(o, "{text}"));
    }
    to_stdout(|o| {
        for (name, b) in &table.bounds {
            let limit = |v: Option<f64>| v.map_or("-".to_string(), num);
            let unit = if b.unit.is_empty() { String::new() } else { format!(" {}", b.unit) };
            writeln!(o, "{name:<30} [{}, {}]{unit}: {}", limit(b.min), limit(b.max), b.meaning)?;
        }
        writeln!(o)?;
        table.keys.iter().try_for_each(|(key, name)| writeln!(o, "{key:<30} {name}"))
    })
}

/// User text in a message, cut to 40 characters.
fn clip_40(text: &str) -> String {
    clip(text, 40)
}

#[cfg(test)]
mod tests {
    use super::report::parse_window;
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
