//! Panics: a command that runs in parallel falls back to one thread when no worker thread can be
//! started (a process or address-space limit), instead of panicking in rayon's global pool.

use std::process::Command;

use super::*;

/// Threads cannot start: every new thread asks for an 8 GiB stack (`RUST_MIN_STACK`) under a
/// 4 GiB address-space limit; the main thread is not affected.
#[cfg(unix)]
#[test]
fn a_sweep_without_worker_threads_runs_on_one_and_says_so() {
    let mut c = Command::new("sh");
    c.args(["-c", "ulimit -v 4194304 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_dp-sim")]);
    c.env("RUST_MIN_STACK", "8589934592");
    c.args(["sweep", "--omega", "0.3,0.455", "--mode", "astatic", "--set", "t_end=30"]);
    let r = guarded(c);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(
        r.stderr.contains("cannot start worker threads") && r.stderr.contains("one thread"),
        "{}",
        r.stderr
    );
    let out = r.stdout();
    assert!(out.starts_with("omega_radps,mode,"), "{out}");
    assert_eq!(out.lines().count(), 3, "a header and a row per ω: {out}");

    // The same sweep with threads gives the same numbers.
    let free = dp_sim(&["sweep", "--omega", "0.3,0.455", "--mode", "astatic", "--set", "t_end=30"]);
    assert_eq!(free.code, Some(0), "{}", free.stderr);
    assert_eq!(free.stdout(), out);
}

/// The CSV pipeline's threads cannot start either: `run --csv` refuses with a message naming the
/// option (exit 1), keeps the old file and leaves no temporary file.
#[cfg(unix)]
#[test]
fn a_csv_without_its_threads_is_a_clean_error() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = sentinel(dir.path(), "out.csv");
    let before = names(dir.path());
    let mut c = Command::new("sh");
    c.args(["-c", "ulimit -v 4194304 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_dp-sim")]);
    c.env("RUST_MIN_STACK", "8589934592");
    c.args(["run", "--set", "t_end=10", "--csv", &p(&csv)]);
    let r = guarded(c);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.starts_with("error: writing --csv"), "{}", r.stderr);
    assert_intact(&csv);
    assert_eq!(names(dir.path()), before);
}
