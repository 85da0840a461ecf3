//! `dp-sim run`: acceptance (nothing is written before all of it passes, exit 2 otherwise), the
//! run with its outputs in temporary files, and the end (the summary, the renames over the
//! targets, the exit status).

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Result, anyhow};
use tempfile::NamedTempFile;

use super::ScenarioArgs;
use super::budget::{check_csv_size, check_work};
use super::csv_sink::CsvSink;
use super::exit::{Failure, say};
use super::files::{OutputPath, check_clashes};
use super::interrupt::Interrupt;
use super::progress::Progress;
use super::report::{RunLength, Summary, WindowSummary, parse_window, run_length};
use crate::sim::error::num;
use crate::sim::fit::FitWindow;
use crate::sim::scenario::validate::bounds::WINDOWS_MAX;
use crate::sim::thrusters::ThrusterWindow;
use crate::sim::{SimError, Simulation, TuningError};

/// The options of `dp-sim run`.
#[derive(Debug, clap::Args)]
pub(super) struct RunArgs {
    #[command(flatten)]
    pub(super) scenario: ScenarioArgs,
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
    /// fit: a sample at t counts iff FROM ≤ t < TO; 0 ≤ FROM < TO ≤ t_end; repeatable (at most
    /// 100). Default: the last 200 s.
    #[arg(long = "window", value_name = "FROM:TO", allow_hyphen_values = true)]
    windows: Vec<String>,
    /// Run even when the work or the CSV is larger than the caps of `dp-sim bounds` (WORK_MAX,
    /// CSV_BYTES_MAX). A CSV larger than the disk's free space is refused all the same.
    #[arg(long)]
    allow_large: bool,
}

/// A run that passed acceptance.
struct Plan {
    sim: Simulation,
    fits: Vec<FitWindow>,
    thruster_windows: Vec<ThrusterWindow>,
    csv: Option<OutputPath>,
    summary: Option<OutputPath>,
    every: u64,
    length: RunLength,
}

/// What the steps gave.
struct Outcome {
    rows: u64,
    csv_last_t: Option<f64>,
    last_tuning_error: Option<TuningError>,
    diverged: Option<SimError>,
    wall_s: f64,
}

/// `dp-sim run`.
pub(super) fn run_scenario(args: &RunArgs) -> Result<(), Failure> {
    let mut plan = accept(args)?;
    // From here on the outputs exist as temporary files: a signal must remove them.
    let interrupt = Interrupt::catch();
    let mut csv_out = match &plan.csv {
        Some(o) => Some(CsvSink::start(o.temporary()?).map_err(|e| o.write_error(e))?),
        None => None,
    };
    let summary_tmp = plan.summary.as_ref().map(OutputPath::temporary).transpose()?;
    let outcome = step(&mut plan, &mut csv_out, &interrupt)?;
    if let Some((sig, name)) = interrupt.caught() {
        // Join the CSV's threads so that its temporary file is removed before the exit.
        drop(csv_out.map(CsvSink::finish));
        drop(summary_tmp);
        let done = plan.sim.step_index();
        return Err(Failure::Interrupted(
            sig,
            anyhow!(
                "interrupted by {name} at step {done} of {}: the temporary outputs were removed, \
                 the targets are as they were",
                plan.length.steps
            ),
        ));
    }
    finish(&plan, csv_out, summary_tmp, &outcome)?;
    if let Some((sig, name)) = interrupt.caught() {
        // The signal came while the finished outputs were renamed over their targets.
        return Err(Failure::Interrupted(
            sig,
            anyhow!("interrupted by {name} after the outputs were complete"),
        ));
    }
    report(&plan, outcome)
}

/// Every check of a run, before anything is written.
fn accept(args: &RunArgs) -> Result<Plan, Failure> {
    if args.every == 0 {
        return Err(anyhow!("--every 0: must be ≥ 1").into());
    }
    if args.windows.len() > WINDOWS_MAX {
        return Err(anyhow!("--window: at most {WINDOWS_MAX} windows (got {})", args.windows.len()).into());
    }
    let sim = args.scenario.simulation()?;
    let c = sim.config();
    let length = run_length(c);
    let fits: Vec<FitWindow> = if args.windows.is_empty() {
        // The default window covers the run's last 200 s, its last sample included.
        vec![FitWindow::new((length.end_s - 200.0).max(0.0), length.end_s)]
    } else {
        args.windows
            .iter()
            .map(|w| parse_window(w, c.t_end).map(|(a, b)| FitWindow::new(a, b)))
            .collect::<Result<_>>()?
    };
    check_work(c, fits.len(), args.allow_large)?;
    let thruster_windows =
        fits.iter().map(|f| ThrusterWindow::new(&sim.model().thrusters, f.from_s, f.to_s, c.dt)).collect();
    let csv = args.csv.as_deref().map(|p| OutputPath::new("--csv", p)).transpose()?;
    let summary = args.summary.as_deref().map(|p| OutputPath::new("--summary", p)).transpose()?;
    let outputs: Vec<&OutputPath> = csv.iter().chain(summary.iter()).collect();
    check_clashes(&outputs, args.scenario.config.as_deref())?;
    if let Some(o) = &csv {
        check_csv_size(o, length.steps.div_ceil(args.every), args.every, args.allow_large)?;
    }
    Ok(Plan { sim, fits, thruster_windows, csv, summary, every: args.every, length })
}

/// The steps, until the end, a divergence, a write error or a signal.
fn step(plan: &mut Plan, csv: &mut Option<CsvSink>, interrupt: &Interrupt) -> Result<Outcome, Failure> {
    let steps = plan.length.steps;
    if !plan.length.exact {
        let c = plan.sim.config();
        say(&format!(
            "note: t_end = {} s is not a multiple of dt = {} s: the run stops at t = {} s ({steps} steps)",
            num(c.t_end),
            num(c.dt),
            num(plan.length.end_s)
        ));
    }
    let mut progress = Progress::new("run", steps, 20_000);
    let started = Instant::now();
    let mut out = Outcome { rows: 0, csv_last_t: None, last_tuning_error: None, diverged: None, wall_s: 0.0 };
    let mut failures_seen = 0u64;
    while plan.sim.step_index() < steps {
        let k = plan.sim.step_index();
        let step = plan.sim.step();
        let stats = plan.sim.stats();
        if stats.tuning_failures != failures_seen {
            failures_seen = stats.tuning_failures;
            out.last_tuning_error = stats.last_tuning_error.clone().or(out.last_tuning_error.take());
        }
        let s = match step {
            Ok(s) => s,
            Err(e) => {
                out.diverged = Some(e);
                break;
            }
        };
        plan.fits.iter_mut().for_each(|w| w.add(&s));
        plan.thruster_windows.iter_mut().for_each(|w| w.add(&s));
        if k.is_multiple_of(plan.every) {
            if let Some(sink) = csv.as_mut() {
                if sink.push(&s).is_err() {
                    return Err(writer_stopped(plan, csv.take()));
                }
                out.csv_last_t = Some(s.t);
            }
            out.rows += 1;
        }
        if k.is_multiple_of(500) {
            progress.set(k);
            if interrupt.caught().is_some() {
                break;
            }
        }
    }
    progress.finish();
    out.wall_s = started.elapsed().as_secs_f64();
    Ok(out)
}

/// The CSV writer stopped (a write error): its error is the one to report.
fn writer_stopped(plan: &Plan, sink: Option<CsvSink>) -> Failure {
    let e = sink.and_then(|s| s.finish().err()).unwrap_or_else(|| io::Error::other("the CSV writer stopped"));
    match &plan.csv {
        Some(o) => o.write_error(e),
        None => Failure::Run(e.into()),
    }
}

/// Writes the summary and renames the outputs over their targets (the CSV first).
fn finish(
    plan: &Plan,
    csv: Option<CsvSink>,
    summary_tmp: Option<NamedTempFile>,
    out: &Outcome,
) -> Result<(), Failure> {
    let summary = match (&plan.summary, summary_tmp) {
        (Some(o), Some(tmp)) => {
            let mut w = BufWriter::new(tmp);
            serde_json::to_writer_pretty(&mut w, &summary_of(plan, out)).map_err(|e| o.write_error(e))?;
            writeln!(w).map_err(|e| o.write_error(e))?;
            Some((o, w))
        }
        _ => None,
    };
    if let (Some(c), Some(sink)) = (&plan.csv, csv) {
        c.persist_synced(sink.finish().map_err(|e| c.write_error(e))?)?;
    }
    if let Some((o, w)) = summary {
        o.persist(w)?;
    }
    Ok(())
}

fn summary_of(plan: &Plan, out: &Outcome) -> Summary {
    let sim = &plan.sim;
    let eta = sim.state().fixed_rows::<3>(3);
    let done = sim.step_index();
    Summary {
        scenario: sim.config().name.clone(),
        status: if out.diverged.is_some() { "diverged" } else { "ok" },
        error: out.diverged.as_ref().map(ToString::to_string),
        steps: done,
        rows: out.rows,
        csv_last_t: out.csv_last_t,
        t_sim_s: sim.time(),
        wall_seconds: out.wall_s,
        steps_per_second: done as f64 / out.wall_s.max(1e-9),
        retunes: sim.stats().retunes,
        tuning_failures: sim.stats().tuning_failures,
        last_tuning_error: out.last_tuning_error.as_ref().map(ToString::to_string),
        final_eta: [eta[0], eta[1], eta[2]],
        final_omega_hat: sim.omega_hat(),
        final_w_true: sim.last_sample().map_or(0.0, |s| s.w_true),
        windows: plan
            .fits
            .iter()
            .zip(&plan.thruster_windows)
            .map(|(f, t)| WindowSummary::new(f, t))
            .collect(),
        thruster_events: super::report::thruster_events(sim),
    }
}

/// The warnings and the exit status of a finished run.
fn report(plan: &Plan, out: Outcome) -> Result<(), Failure> {
    let failures = plan.sim.stats().tuning_failures;
    if failures > 0 {
        let last = out.last_tuning_error.map_or("unknown".to_string(), |e| e.to_string());
        say(&format!("warning: {failures} tuning failures; last: {last}"));
    }
    for e in super::report::thruster_events(&plan.sim) {
        say(&format!("note: at t = {} s {}", num(e.t_s), e.what));
    }
    let Some(e) = out.diverged else { return Ok(()) };
    let given = |o: &OutputPath| shown(&o.given);
    let csv_note = match (&plan.csv, out.csv_last_t) {
        (Some(o), Some(t)) => format!("; the CSV {} stops at t = {} s", given(o), num(t)),
        (Some(o), None) => format!("; the CSV {} has no rows", given(o)),
        (None, _) => String::new(),
    };
    Err(Failure::Run(anyhow!("running {}: {e}{csv_note}", plan.sim.config().name)))
}

fn shown(p: &Path) -> String {
    p.display().to_string()
}
