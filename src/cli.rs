//! The headless runner `dp-sim`: runs any scenario and streams the CSV of spec §15.
//!
//! `dp-sim run --scenario paper1 --set corrector.mode=off --csv out.csv --summary out.json`
//!
//! Hostile input is refused before anything is written: the configuration file must be a regular
//! file of at most 1 MiB of UTF-8, outputs must be regular files (or not exist yet) that are
//! neither each other nor the configuration file, and the CSV and the summary are written to
//! temporary files next to their targets and renamed over them only at the end, so that a
//! rejected run never truncates an existing file. Exit status: 0 success, 1 the run diverged or an
//! output could not be written, 2 bad usage or configuration (nothing written).

use std::fs::{File, Metadata};
use std::io::{self, BufWriter, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Parser, Subcommand};
use serde::Serialize;
use tempfile::NamedTempFile;

use crate::sim::fit::FitWindow;
use crate::sim::scenario::PRESETS;
use crate::sim::scenario::file::edits_from_toml;
use crate::sim::scenario::multiple_of;
use crate::sim::signals::{csv_header, write_csv_row};
use crate::sim::{Edit, ScenarioConfig, SimError, Simulation, TuningError};

/// Largest configuration file `--config` reads.
pub const CONFIG_CAP_BYTES: u64 = 1 << 20;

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
    /// every `--set` in order. `run` and `config` both come through here (via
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
        if let Some((name, text)) = &file {
            edits_from_toml(text).with_context(|| format!("--config {name}"))?;
        }
        for (k, v) in &sets {
            Edit::parse(k, v).with_context(|| format!("--set {}", shown(&format!("{k}={v}"))))?;
        }
        let context = match &file {
            Some((name, _)) => {
                format!("--scenario {} with --config {name} and the --set options", shown(&self.scenario))
            }
            None => format!("--scenario {} with the --set options", shown(&self.scenario)),
        };
        let c = ScenarioConfig::from_layers(&self.scenario, file.as_ref().map(|(_, t)| t.as_str()), &sets)
            .with_context(|| context)?;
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
        None => bail!("--set {}: expected KEY=VALUE, for example --set corrector.mode=off", shown(kv)),
    }
}

/// The user's text for a message: at most 40 characters.
fn shown(text: &str) -> String {
    const MAX: usize = 40;
    if text.chars().count() <= MAX {
        text.to_string()
    } else {
        format!("{}…", text.chars().take(MAX).collect::<String>())
    }
}

/// A number for a message: at most 6 significant digits, exponent form outside [1e-4, 1e6)
/// (`10`, `0.05`, `1e300`, `1.23457e-7`).
pub fn num(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let sci = format!("{x:.5e}");
    let Some((mantissa, exp)) = sci.split_once('e') else { return sci };
    let exp: i32 = exp.parse().unwrap_or(0);
    let trim = |s: String| {
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    };
    if (-4..6).contains(&exp) {
        let decimals = usize::try_from(5 - exp).unwrap_or(0);
        trim(format!("{x:.decimals$}"))
    } else {
        format!("{}e{exp}", trim(mantissa.to_string()))
    }
}

/// What kind of file a non-regular path is, for messages.
fn kind(meta: &Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// `a` and `b` are the same file (device and inode on Unix).
fn same_file(a: &Metadata, b: &Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        a.dev() == b.dev() && a.ino() == b.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a, b);
        false
    }
}

/// Reads a `--config` file: a regular file (not a FIFO, device or directory) of at most
/// [`CONFIG_CAP_BYTES`], read through `take` so that a file growing under us stays bounded, in
/// UTF-8.
fn read_config(path: &Path) -> Result<String> {
    let name = path.display();
    let meta = std::fs::metadata(path).with_context(|| format!("--config {name}"))?;
    if !meta.is_file() {
        bail!("--config {name}: {}, not a regular file", kind(&meta));
    }
    let file = File::open(path).with_context(|| format!("--config {name}"))?;
    // The name may point elsewhere since `metadata`: check what was opened.
    let meta = file.metadata().with_context(|| format!("--config {name}"))?;
    if !meta.is_file() {
        bail!("--config {name}: {}, not a regular file", kind(&meta));
    }
    let mut bytes = Vec::new();
    file.take(CONFIG_CAP_BYTES + 1).read_to_end(&mut bytes).with_context(|| format!("--config {name}"))?;
    if bytes.len() as u64 > CONFIG_CAP_BYTES {
        bail!("--config {name}: larger than 1 MiB");
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        anyhow!("--config {name}: not valid UTF-8 (line {}, byte {at})", line_of_bytes(e.as_bytes(), at))
    })
}

fn line_of_bytes(bytes: &[u8], offset: usize) -> usize {
    bytes[..offset.min(bytes.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// An output file: where it will be, resolved before anything is written.
#[derive(Debug)]
struct OutputPath {
    /// `--csv` or `--summary`.
    option: &'static str,
    /// As given, for messages.
    given: PathBuf,
    /// The canonical directory joined with the file name (symbolic links resolved).
    target: PathBuf,
    /// Metadata of the existing target, if there is one.
    existing: Option<Metadata>,
}

impl OutputPath {
    fn new(option: &'static str, given: &Path) -> Result<Self> {
        let shown = given.display();
        let name = given.file_name().ok_or_else(|| anyhow!("{option} {shown}: not a file name"))?;
        let parent = match given.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let dir = parent
            .canonicalize()
            .with_context(|| format!("{option} {shown}: directory {}", parent.display()))?;
        let mut target = dir.join(name);
        if std::fs::symlink_metadata(&target).is_ok_and(|m| m.file_type().is_symlink()) {
            target = target
                .canonicalize()
                .with_context(|| format!("{option} {shown}: a symbolic link to nothing usable"))?;
        }
        let existing = match std::fs::metadata(&target) {
            Ok(m) => Some(m),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(anyhow!(e).context(format!("{option} {shown}"))),
        };
        if let Some(m) = &existing {
            if !m.is_file() {
                bail!("{option} {shown}: {}, not a regular file (outputs go to regular files)", kind(m));
            }
            // It will be replaced, which File::create would refuse for a read-only file.
            std::fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .with_context(|| format!("{option} {shown}: cannot write"))?;
        }
        Ok(Self { option, given: given.to_path_buf(), target, existing })
    }

    /// This output is the file at `path` with metadata `meta`.
    fn is(&self, path: &Path, meta: Option<&Metadata>) -> bool {
        self.target == path || matches!((&self.existing, meta), (Some(a), Some(b)) if same_file(a, b))
    }

    /// A temporary file next to the target (so that the final rename stays on one file system),
    /// with the target's permissions or those File::create would give.
    fn temporary(&self) -> Result<NamedTempFile> {
        let dir = self.target.parent().unwrap_or(Path::new("."));
        let name = self.target.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = self.existing.as_ref().map_or(0o666, |m| m.permissions().mode() & 0o777);
            builder.permissions(std::fs::Permissions::from_mode(mode));
        }
        builder.tempfile_in(dir).with_context(|| {
            format!(
                "{} {}: creating a temporary file in {}",
                self.option,
                self.given.display(),
                dir.display()
            )
        })
    }

    fn write_error(&self, e: impl Into<anyhow::Error>) -> Failure {
        Failure::Run(e.into().context(format!("writing {} {}", self.option, self.given.display())))
    }

    /// Flushes and renames the temporary file over the target.
    fn persist(&self, w: BufWriter<NamedTempFile>) -> Result<(), Failure> {
        let tmp = w.into_inner().map_err(|e| self.write_error(e.into_error()))?;
        tmp.as_file().sync_data().map_err(|e| self.write_error(e))?;
        tmp.persist(&self.target).map_err(|e| self.write_error(e.error))?;
        Ok(())
    }
}

/// Refuses outputs that are each other or the configuration file (compared by canonical
/// directory and name, and by device and inode when both exist).
fn check_clashes(outputs: &[&OutputPath], config: Option<&Path>) -> Result<()> {
    for (i, a) in outputs.iter().enumerate() {
        for b in &outputs[i + 1..] {
            if a.is(&b.target, b.existing.as_ref()) {
                bail!(
                    "{} {} and {} {} are the same file",
                    a.option,
                    a.given.display(),
                    b.option,
                    b.given.display()
                );
            }
        }
    }
    if let Some(config) = config {
        let canonical = config.canonicalize().with_context(|| format!("--config {}", config.display()))?;
        let meta = std::fs::metadata(&canonical).ok();
        for o in outputs {
            if o.is(&canonical, meta.as_ref()) {
                bail!(
                    "{} {} is the --config file {}: it would be overwritten",
                    o.option,
                    o.given.display(),
                    config.display()
                );
            }
        }
    }
    Ok(())
}

/// The length of a headless run: `n` steps, logging samples t_0 … t_{n−1} and ending at
/// t_n = n·dt ≤ t_end (to 1e-9 relative, the tolerance of [`crate::sim::scenario::multiple_of`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunLength {
    /// Number of steps.
    pub steps: u64,
    /// t_n \[s\].
    pub end_s: f64,
    /// `t_end` is a whole number of steps.
    pub exact: bool,
}

/// The length of a run of `c` ([`ScenarioConfig::steps`]: it never goes past `t_end`).
pub fn run_length(c: &ScenarioConfig) -> RunLength {
    let steps = c.steps();
    RunLength { steps, end_s: c.end_time(), exact: multiple_of(c.t_end, c.dt) == Some(steps) }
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
    /// `ok` or `diverged`.
    status: &'static str,
    /// Why the run stopped early, or null.
    error: Option<String>,
    /// Steps done.
    steps: u64,
    rows: u64,
    /// t of the last CSV row written, or null (no `--csv`, or no row).
    csv_last_t: Option<f64>,
    t_sim_s: f64,
    wall_seconds: f64,
    steps_per_second: f64,
    retunes: u64,
    tuning_failures: u64,
    /// The last tuning error of the run (even if a later tuning succeeded), or null.
    last_tuning_error: Option<String>,
    final_eta: [f64; 3],
    final_omega_hat: f64,
    final_w_true: f64,
    windows: Vec<WindowSummary>,
}

/// A `--window FROM:TO`, half-open [FROM, TO).
fn parse_window(text: &str, t_end: f64) -> Result<(f64, f64)> {
    let fail = |what: &str| {
        anyhow!(
            "--window {}: {what} (expected FROM:TO with 0 ≤ FROM < TO ≤ t_end = {} s)",
            shown(text),
            num(t_end)
        )
    };
    let Some((a, b)) = text.split_once(':') else { return Err(fail("no `:`")) };
    let (Ok(a), Ok(b)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) else {
        return Err(fail("FROM and TO must be numbers of seconds"));
    };
    if !(a.is_finite() && b.is_finite()) {
        return Err(fail("FROM and TO must be finite"));
    }
    if a < 0.0 {
        return Err(fail("FROM must be ≥ 0"));
    }
    if b <= a {
        return Err(fail("TO must be > FROM"));
    }
    if b > t_end {
        return Err(fail("TO is past t_end"));
    }
    Ok((a, b))
}

/// How a command failed, and so its exit status.
#[derive(Debug)]
pub enum Failure {
    /// Bad usage or configuration: nothing was run or written. Exit status 2.
    Usage(anyhow::Error),
    /// The run diverged or an output could not be written. Exit status 1.
    Run(anyhow::Error),
    /// The reader of stdout went away (`dp-sim keys | head -1`): a quiet exit 0.
    BrokenPipe,
}

impl Failure {
    /// The process exit status.
    pub fn exit_code(&self) -> i32 {
        match self {
            Failure::Usage(_) => 2,
            Failure::Run(_) => 1,
            Failure::BrokenPipe => 0,
        }
    }

    /// The error to print, if any.
    pub fn error(&self) -> Option<&anyhow::Error> {
        match self {
            Failure::Usage(e) | Failure::Run(e) => Some(e),
            Failure::BrokenPipe => None,
        }
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Usage(e)
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.error() {
            Some(e) => write!(f, "{e:#}"),
            None => f.write_str("broken pipe"),
        }
    }
}

/// A write error on stdout: a closed pipe is a quiet success, anything else a failure.
fn stdout_failure(e: io::Error) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::BrokenPipe
    } else {
        Failure::Run(anyhow!(e).context("writing to stdout"))
    }
}

/// Writes to a locked, buffered stdout and flushes, with errors as [`Failure`]s.
fn to_stdout(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    f(&mut out).and_then(|()| out.flush()).map_err(stdout_failure)
}

/// One line on stderr; a failure to write it is ignored (there is nowhere else to say it).
pub fn say(line: &str) {
    let _ = writeln!(io::stderr().lock(), "{line}");
}

/// Prints a clap error or help: help and version go to stdout (exit 0, or 1 if stdout cannot be
/// written, 0 for a closed pipe), usage errors to stderr (exit 2).
pub fn report_clap(e: &clap::Error) -> i32 {
    let code = e.exit_code();
    match e.print() {
        Ok(()) => code,
        Err(_) if code != 0 => code,
        Err(io) => {
            let f = stdout_failure(io);
            if let Some(err) = f.error() {
                say(&format!("error: {err:#}"));
            }
            f.exit_code()
        }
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
    let csv_path = csv.map(|p| OutputPath::new("--csv", p)).transpose()?;
    let summary_path = summary.map(|p| OutputPath::new("--summary", p)).transpose()?;
    let outputs: Vec<&OutputPath> = csv_path.iter().chain(summary_path.iter()).collect();
    check_clashes(&outputs, scenario.config.as_deref())?;

    // --- the run: outputs go to temporary files, renamed over the targets at the end ---
    let mut csv_out = match &csv_path {
        Some(o) => {
            let mut w = BufWriter::with_capacity(1 << 16, o.temporary()?);
            writeln!(w, "{}", csv_header()).map_err(|e| o.write_error(e))?;
            Some((o, w))
        }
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
    let mut line = String::with_capacity(1024);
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
        if k % every == 0 {
            if let Some((o, w)) = csv_out.as_mut() {
                line.clear();
                write_csv_row(&s, &mut line);
                w.write_all(line.as_bytes()).map_err(|e| o.write_error(e))?;
                csv_last_t = Some(s.t);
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
            windows: fits
                .iter()
                .map(|w| WindowSummary {
                    from_s: w.from_s,
                    to_s: w.to_s,
                    samples: w.fit().len(),
                    wave_thrust_amp: w.fit().amplitude().map(Into::into),
                })
                .collect(),
        };
        let mut w = BufWriter::new(tmp);
        serde_json::to_writer_pretty(&mut w, &report).map_err(|e| o.write_error(e))?;
        writeln!(w).map_err(|e| o.write_error(e))?;
        if let Some((c, csv_w)) = csv_out.take() {
            c.persist(csv_w)?;
        }
        o.persist(w)?;
    } else if let Some((c, csv_w)) = csv_out.take() {
        c.persist(csv_w)?;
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
