//! `dp-sim` under hostile input, black-box: one family of problems found by an adversarial run per
//! file. Every run goes through [`guarded`]: no hang (a hang guard, not a timing assertion), no
//! panic, and files that existed before are checked afterwards.

mod capability;
mod compare;
mod config_path;
mod files;
mod interrupts;
mod links;
mod messages;
mod panics;
mod runs;
mod set_override;
mod work_bounds;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longer than any of these runs on a loaded 2-core machine: only a hang reaches it.
pub const HANG_GUARD: Duration = Duration::from_secs(60);

pub const SENTINEL: &str = "SENTINEL: this file existed before and must survive\n";

#[derive(Debug)]
pub struct Run {
    pub code: Option<i32>,
    pub stdout: Vec<u8>,
    pub stderr: String,
}

impl Run {
    pub fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.stdout).into_owned()
    }
}

pub fn dp_sim_command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dp-sim"));
    c.args(args);
    c
}

/// Runs `cmd` with stdout piped (unless `stdout` is given) and stderr piped; kills it and fails
/// the test if it is still running after [`HANG_GUARD`]. Asserts that it did not panic.
pub fn guarded_with(mut cmd: Command, stdout: Option<Stdio>) -> Run {
    let piped_stdout = stdout.is_none();
    cmd.stdin(Stdio::null()).stderr(Stdio::piped()).stdout(stdout.unwrap_or_else(Stdio::piped));
    let mut child = cmd.spawn().expect("dp-sim starts");
    let reader = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = reader(child.stdout.take().map(|s| Box::new(s) as Box<dyn Read + Send>));
    let err = reader(child.stderr.take().map(|s| Box::new(s) as Box<dyn Read + Send>));
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > HANG_GUARD {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} still running after {HANG_GUARD:?}: killed (a hang)");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stdout = out.join().expect("stdout reader");
    let stderr = String::from_utf8_lossy(&err.join().expect("stderr reader")).into_owned();
    assert!(!stderr.contains("panicked"), "{cmd:?} panicked: {stderr}");
    assert!(status.code().is_some(), "{cmd:?} killed by a signal ({status:?}): {stderr}");
    assert!(piped_stdout || stdout.is_empty());
    Run { code: status.code(), stdout, stderr }
}

pub fn guarded(cmd: Command) -> Run {
    guarded_with(cmd, None)
}

pub fn dp_sim(args: &[&str]) -> Run {
    guarded(dp_sim_command(args))
}

/// Exit `code`, `error: ` on stderr naming every needle, nothing on stdout.
pub fn refused(args: &[&str], code: i32, needles: &[&str]) -> Run {
    let r = dp_sim(args);
    check_refused(args, &r, code, needles);
    r
}

pub fn check_refused(args: &[&str], r: &Run, code: i32, needles: &[&str]) {
    assert_eq!(r.code, Some(code), "{args:?}: exit code; stderr: {}", r.stderr);
    assert!(r.stderr.starts_with("error: "), "{args:?}: stderr `{}`", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "{args:?}: stderr `{}` lacks `{n}`", r.stderr);
    }
    assert!(r.stdout.is_empty(), "{args:?}: stdout `{}`", r.stdout());
}

pub fn p(path: &Path) -> String {
    path.to_string_lossy().into_owned()
}

/// A file holding [`SENTINEL`].
pub fn sentinel(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, SENTINEL).expect("write sentinel");
    path
}

pub fn assert_intact(path: &Path) {
    let now = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(now, SENTINEL, "{} was changed", path.display());
}

/// The names in `dir`, sorted (to see that no temporary file is left behind).
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

pub fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("summary")).expect("summary is JSON")
}

/// The `t` column of a CSV.
pub fn csv_times(path: &Path) -> Vec<f64> {
    std::fs::read_to_string(path)
        .expect("csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().and_then(|t| t.parse().ok()).expect("t"))
        .collect()
}

/// No number of more than 20 digits in a message.
pub fn assert_compact(text: &str) {
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run <= 20, "a long number in `{text}`");
    }
}
