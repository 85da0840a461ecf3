//! How `dp-sim` ends: exit codes, and writing to stdout and stderr without ever panicking (a
//! closed pipe is a quiet success, any other write error a failure).

use std::io::{self, BufWriter, Write};

use anyhow::anyhow;

use crate::sim::error::clip;

/// How a command failed, and so its exit status.
#[derive(Debug)]
pub enum Failure {
    /// Bad usage or configuration: nothing was run or written. Exit status 2.
    Usage(anyhow::Error),
    /// The run diverged or an output could not be written. Exit status 1.
    Run(anyhow::Error),
    /// The reader of stdout went away (`dp-sim keys | head -1`): a quiet exit 0.
    BrokenPipe,
    /// A signal (its number) stopped the run; the temporary outputs are removed. Exit status
    /// 128 + the signal's number.
    Interrupted(i32, anyhow::Error),
}

impl Failure {
    /// The process exit status.
    pub fn exit_code(&self) -> i32 {
        match self {
            Failure::Usage(_) => 2,
            Failure::Run(_) => 1,
            Failure::BrokenPipe => 0,
            Failure::Interrupted(sig, _) => 128 + sig,
        }
    }

    /// The error to print, if any.
    pub fn error(&self) -> Option<&anyhow::Error> {
        match self {
            Failure::Usage(e) | Failure::Run(e) | Failure::Interrupted(_, e) => Some(e),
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
pub(super) fn stdout_failure(e: io::Error) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::BrokenPipe
    } else {
        Failure::Run(anyhow!(e).context("writing to stdout"))
    }
}

/// Writes to a locked, buffered stdout and flushes, with errors as [`Failure`]s.
pub(super) fn to_stdout(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), Failure> {
    let stdout = io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    f(&mut out).and_then(|()| out.flush()).map_err(stdout_failure)
}

/// Longest message printed \[characters\].
const MESSAGE_MAX: usize = 600;

/// One line on stderr, safe to print: control characters from user text (ESC, NUL, line
/// breaks) escaped and the whole clipped to a few hundred characters. A failure to write it is
/// ignored (there is nowhere else to say it).
pub fn say(line: &str) {
    let _ = writeln!(io::stderr().lock(), "{}", clip(line, MESSAGE_MAX));
}

/// Prints a clap error or help: help and version go to stdout (exit 0, or 1 if stdout cannot be
/// written, 0 for a closed pipe), usage errors to stderr (exit 2), each line of them safe to
/// print and clipped (clap echoes a bad value whole: 100 kB of it would flood the terminal).
pub fn report_clap(e: &clap::Error) -> i32 {
    let code = e.exit_code();
    if e.use_stderr() {
        let text = e.render().to_string();
        let lines: Vec<String> = text.lines().take(12).map(|l| clip(l, 200)).collect();
        let _ = writeln!(io::stderr().lock(), "{}", lines.join("\n"));
        return code;
    }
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
