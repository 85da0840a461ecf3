//! `dp-sim` under hostile input, black-box: one test per kind of problem found by an adversarial
//! run (resources, outputs, stdout, windows, run length, messages, tuning failures, one
//! configuration path). Every run goes through [`guarded`]: no hang (a hang guard, not a timing
//! assertion), no panic, and files that existed before are checked afterwards.
//!
//! Tests marked `// needs core: …` state the intended behaviour of changes the core is getting
//! (`ScenarioConfig::from_layers`, more validation); they fail until then.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;

/// Longer than any of these runs on a loaded 2-core machine: only a hang reaches it.
const HANG_GUARD: Duration = Duration::from_secs(60);

const SENTINEL: &str = "SENTINEL: this file existed before and must survive\n";

#[derive(Debug)]
struct Run {
    code: Option<i32>,
    stdout: Vec<u8>,
    stderr: String,
}

impl Run {
    fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.stdout).into_owned()
    }
}

fn dp_sim_command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dp-sim"));
    c.args(args);
    c
}

/// Runs `cmd` with stdout piped (unless `stdout` is given) and stderr piped; kills it and fails
/// the test if it is still running after [`HANG_GUARD`]. Asserts that it did not panic.
fn guarded_with(mut cmd: Command, stdout: Option<Stdio>) -> Run {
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

fn guarded(cmd: Command) -> Run {
    guarded_with(cmd, None)
}

fn dp_sim(args: &[&str]) -> Run {
    guarded(dp_sim_command(args))
}

/// Exit `code`, `error: ` on stderr naming every needle, nothing on stdout.
fn refused(args: &[&str], code: i32, needles: &[&str]) -> Run {
    let r = dp_sim(args);
    check_refused(args, &r, code, needles);
    r
}

fn check_refused(args: &[&str], r: &Run, code: i32, needles: &[&str]) {
    assert_eq!(r.code, Some(code), "{args:?}: exit code; stderr: {}", r.stderr);
    assert!(r.stderr.starts_with("error: "), "{args:?}: stderr `{}`", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "{args:?}: stderr `{}` lacks `{n}`", r.stderr);
    }
    assert!(r.stdout.is_empty(), "{args:?}: stdout `{}`", r.stdout());
}

fn p(path: &Path) -> String {
    path.to_string_lossy().into_owned()
}

/// A file holding [`SENTINEL`].
fn sentinel(dir: &Path, name: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, SENTINEL).expect("write sentinel");
    path
}

fn assert_intact(path: &Path) {
    let now = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(now, SENTINEL, "{} was changed", path.display());
}

/// The names in `dir`, sorted (to see that no temporary file is left behind).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("summary")).expect("summary is JSON")
}

/// The `t` column of a CSV.
fn csv_times(path: &Path) -> Vec<f64> {
    std::fs::read_to_string(path)
        .expect("csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().and_then(|t| t.parse().ok()).expect("t"))
        .collect()
}

/// No number of more than 20 digits in a message.
fn assert_compact(text: &str) {
    let mut run = 0;
    for c in text.chars() {
        run = if c.is_ascii_digit() { run + 1 } else { 0 };
        assert!(run <= 20, "a long number in `{text}`");
    }
}

// --- 1. resources ----------------------------------------------------------------------------

#[test]
fn config_files_are_bounded_regular_utf8_files() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let out = sentinel(d, "out.csv");
    let big = d.join("big.toml");
    std::fs::write(&big, "# padding\n".repeat(110_000)).expect("write");
    let latin1 = d.join("latin1.toml");
    std::fs::write(&latin1, b"name = \"caf\xe9\"\n").expect("write");
    let mut cases: Vec<(PathBuf, &str)> = vec![
        (PathBuf::from("/dev/zero"), "character device"),
        (d.to_path_buf(), "directory"),
        (big, "1 MiB"),
        (latin1, "UTF-8"),
    ];
    #[cfg(unix)]
    {
        let link = d.join("zero.toml");
        std::os::unix::fs::symlink("/dev/zero", &link).expect("symlink");
        cases.push((link, "character device"));
        // A FIFO with no writer: opening it would block forever.
        let fifo = d.join("fifo.toml");
        if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
            cases.push((fifo, "FIFO"));
        }
    }
    for (path, what) in &cases {
        let path = p(path);
        for cmd in ["run", "config"] {
            let mut args = vec![cmd, "--config", &path];
            if cmd == "run" {
                args.extend(["--csv", out.to_str().expect("utf8")]);
            }
            refused(&args, 2, &["--config", &path, what]);
        }
    }
    assert_intact(&out);
}

// --- 2. outputs --------------------------------------------------------------------------------

#[test]
fn outputs_never_clash_with_each_other_or_the_config_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    std::fs::create_dir(d.join("sub")).expect("mkdir");
    let cfg = d.join("s.toml");
    std::fs::write(&cfg, SENTINEL.replace("SENTINEL", "# SENTINEL")).expect("write");
    let cfg_text = std::fs::read_to_string(&cfg).expect("read");
    let x = sentinel(d, "x.out");
    let hard = d.join("hard.out");
    std::fs::hard_link(&cfg, &hard).expect("hard link");
    let x_hard = d.join("x_hard.out");
    std::fs::hard_link(&x, &x_hard).expect("hard link");
    let (cfg_s, x_s, hard_s, x_hard_s) = (p(&cfg), p(&x), p(&hard), p(&x_hard));
    let x_other_spelling = p(&d.join("sub/../x.out"));
    let new = p(&d.join("new.out"));
    let mut cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["--csv", &x_s, "--summary", &x_s], vec!["--csv", "--summary", "same file"]),
        (vec!["--csv", &x_s, "--summary", &x_other_spelling], vec!["--csv", "--summary", "same file"]),
        (vec!["--csv", &x_s, "--summary", &x_hard_s], vec!["--csv", "--summary", "same file"]),
        (vec!["--csv", &new, "--summary", &new], vec!["--csv", "--summary", "same file"]),
        (vec!["--config", &cfg_s, "--csv", &cfg_s], vec!["--csv", "--config"]),
        (vec!["--config", &cfg_s, "--summary", &cfg_s], vec!["--summary", "--config"]),
        (vec!["--config", &cfg_s, "--csv", &hard_s], vec!["--csv", "--config"]),
    ];
    #[cfg(unix)]
    let link = {
        let link = d.join("link.out");
        std::os::unix::fs::symlink(&cfg, &link).expect("symlink");
        p(&link)
    };
    #[cfg(unix)]
    cases.push((vec!["--config", &cfg_s, "--summary", &link], vec!["--summary", "--config"]));
    for (extra, needles) in &cases {
        let mut args = vec!["run", "--set", "t_end=1"];
        args.extend(extra.iter().copied());
        refused(&args, 2, needles);
    }
    assert_intact(&x);
    assert_eq!(std::fs::read_to_string(&cfg).expect("read"), cfg_text, "the config file survives");
    assert!(!d.join("new.out").exists(), "a refused run creates nothing");
}

#[test]
fn a_rejected_run_leaves_existing_outputs_alone() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let (csv, summary) = (sentinel(d, "out.csv"), sentinel(d, "out.json"));
    let (csv_s, summary_s) = (p(&csv), p(&summary));
    let before = names(d);
    let bad: [&[&str]; 6] = [
        &["--set", "estimator.h=4.01"],
        &["--set", "corrector.mode=sometimes"],
        &["--window", "0:5000"],
        &["--every", "0"],
        &["--scenario", "paper3"],
        // The initial tuning fails: N is ill-conditioned far above the corrector poles.
        &["--set", "corrector.mode=fixed", "--set", "corrector.fixed_omega=1e13"],
    ];
    for extra in bad {
        let mut args = vec!["run", "--csv", &csv_s, "--summary", &summary_s];
        args.extend(extra);
        let r = dp_sim(&args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert_intact(&csv);
        assert_intact(&summary);
        assert_eq!(names(d), before, "{args:?}: no file created, none left behind");
    }
}

#[test]
fn outputs_must_be_regular_files() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = p(dir.path());
    refused(
        &["run", "--set", "t_end=1", "--csv", "/dev/full"],
        2,
        &["--csv", "/dev/full", "not a regular file"],
    );
    refused(&["run", "--set", "t_end=1", "--summary", &d], 2, &["--summary", &d, "not a regular file"]);
    refused(
        &["run", "--set", "t_end=1", "--csv", "/nonexistent/dir/o.csv"],
        2,
        &["--csv", "/nonexistent/dir"],
    );
}

/// A file-size limit (`ulimit -f`, SIGXFSZ ignored) makes the CSV's writes fail as on a full disk.
#[cfg(unix)]
#[test]
fn a_write_error_names_the_file_and_keeps_the_old_one() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let csv = sentinel(d, "out.csv");
    let before = names(d);
    let mut cmd = Command::new("sh");
    cmd.args(["-c", "trap '' XFSZ; ulimit -f 8 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_dp-sim")]);
    cmd.args(["run", "--set", "t_end=100", "--csv", &p(&csv)]);
    let r = guarded(cmd);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.starts_with("error: writing --csv"), "{}", r.stderr);
    assert!(r.stderr.contains("out.csv"), "{}", r.stderr);
    assert_intact(&csv);
    assert_eq!(names(d), before, "the temporary file is removed");
}

#[test]
fn a_diverging_run_keeps_its_csv_rows_and_writes_a_failed_summary() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path();
    let (csv, summary) = (sentinel(d, "out.csv"), sentinel(d, "out.json"));
    let r = dp_sim(&[
        "run",
        "--set",
        "controller.kp=[[2.13e11,0,0],[0,9.9e10,0],[0,0,4.49e13]]",
        "--set",
        "t_end=200",
        "--csv",
        &p(&csv),
        "--summary",
        &p(&summary),
    ]);
    assert_eq!(r.code, Some(1), "a diverged run exits 1: {}", r.stderr);
    for n in ["error: ", "diverged at t =", "exceeds", "out.csv", "stops at t ="] {
        assert!(r.stderr.contains(n), "stderr `{}` lacks `{n}`", r.stderr);
    }
    let s = json(&summary);
    assert_eq!(s["status"], "diverged");
    let error = s["error"].as_str().expect("error");
    assert!(error.contains("diverged at t =") && error.contains("exceeds"), "{error}");
    let times = csv_times(&csv);
    assert!(!times.is_empty() && times.len() < 4000, "{} rows", times.len());
    assert_eq!(s["csv_last_t"].as_f64(), times.last().copied());
    assert_eq!(s["rows"].as_u64(), Some(times.len() as u64));
    assert!(times.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn a_successful_summary_says_ok() {
    let dir = tempfile::tempdir().expect("tmp");
    let (csv, summary) = (dir.path().join("o.csv"), dir.path().join("o.json"));
    let r =
        dp_sim(&["run", "--set", "t_end=5", "--every", "7", "--csv", &p(&csv), "--summary", &p(&summary)]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stderr, "");
    let s = json(&summary);
    assert_eq!(s["status"], "ok");
    assert!(s["error"].is_null());
    assert!(s["last_tuning_error"].is_null());
    assert_eq!(s["tuning_failures"], 0);
    let times = csv_times(&csv);
    assert_eq!(times.len(), 15, "rows 0, 7, …, 98 of 100");
    assert_eq!(s["csv_last_t"].as_f64(), times.last().copied());
    #[cfg(unix)]
    {
        // The rename keeps File::create's permissions, not the temporary file's 0600.
        use std::os::unix::fs::PermissionsExt;
        let probe = dir.path().join("probe");
        std::fs::write(&probe, "").expect("write");
        let mode = |f: &Path| std::fs::metadata(f).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&csv), mode(&probe));
        assert_eq!(mode(&summary), mode(&probe));
    }
}

// --- 3. stdout ---------------------------------------------------------------------------------

const PRINTING: [&[&str]; 5] =
    [&["keys"], &["scenarios"], &["config"], &["config", "--scenario", "paper2"], &["--help"]];

#[test]
fn a_closed_stdout_is_a_quiet_success() {
    for args in PRINTING {
        // The reader is gone before dp-sim writes anything: every write is EPIPE.
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let r = guarded_with(dp_sim_command(args), Some(Stdio::from(writer)));
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        assert_eq!(r.stderr, "", "{args:?}");
    }
}

#[test]
fn a_full_stdout_is_an_error() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    for args in PRINTING {
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
        let r = guarded_with(dp_sim_command(args), Some(Stdio::from(full)));
        assert_eq!(r.code, Some(1), "{args:?}: {}", r.stderr);
        assert!(r.stderr.starts_with("error: writing to stdout"), "{args:?}: {}", r.stderr);
    }
}

// --- 4. windows --------------------------------------------------------------------------------

#[test]
fn windows_are_checked_by_the_window_parser() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = sentinel(dir.path(), "out.csv");
    for w in [
        "-10:100", "nan:100", "0:inf", "-inf:5", "100:100", "300:200", "0:1e300", "0:1000.5", "abc", "1:2:3",
        ":",
    ] {
        for args in [
            vec!["run", "--window", w],
            vec!["run", "--csv", csv.to_str().expect("utf8"), &format!("--window={w}")],
        ] {
            let r = refused(&args, 2, &["--window", w]);
            assert!(!r.stderr.contains("unexpected argument"), "{}", r.stderr);
            assert!(r.stderr.len() < 200, "short: {}", r.stderr);
            assert_compact(&r.stderr);
        }
    }
    assert_intact(&csv);
    let help = dp_sim(&["run", "--help"]);
    assert!(help.stdout().contains("half-open [FROM, TO)"), "{}", help.stdout());
}

#[test]
fn windows_are_half_open() {
    let dir = tempfile::tempdir().expect("tmp");
    let summary = dir.path().join("s.json");
    let r = dp_sim(&[
        "run",
        "--set",
        "t_end=20",
        "--window",
        "0:10",
        "--window",
        "10:20",
        "--summary",
        &p(&summary),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let s = json(&summary);
    // 400 samples t = 0, 0.05, …, 19.95: 200 in [0, 10), 200 in [10, 20); t = 10 only in the second.
    assert_eq!(s["windows"][0]["samples"], 200);
    assert_eq!(s["windows"][1]["samples"], 200);
}

// --- 5. run length -----------------------------------------------------------------------------

#[test]
fn a_run_never_goes_past_t_end() {
    let dir = tempfile::tempdir().expect("tmp");
    let (csv, summary) = (dir.path().join("o.csv"), dir.path().join("o.json"));
    let r = dp_sim(&["run", "--set", "t_end=10.03", "--csv", &p(&csv), "--summary", &p(&summary)]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "one note: {}", r.stderr);
    for n in ["t_end = 10.03 s", "dt = 0.05 s", "stops at t = 10 s"] {
        assert!(r.stderr.contains(n), "stderr `{}` lacks `{n}`", r.stderr);
    }
    let s = json(&summary);
    assert_eq!(s["steps"], 200);
    assert!(s["t_sim_s"].as_f64().expect("t") <= 10.03);
    let times = csv_times(&csv);
    assert_eq!(times.len(), 200);
    assert!(times.last().copied().expect("rows") < 10.0);

    // A whole number of steps: no note.
    let r = dp_sim(&["run", "--set", "t_end=10", "--summary", &p(&summary)]);
    assert_eq!((r.code, r.stderr.as_str()), (Some(0), ""));
    assert_eq!(json(&summary)["steps"], 200);
}

// --- 6. messages -------------------------------------------------------------------------------

#[test]
fn messages_are_short_name_the_option_and_print_numbers_compactly() {
    let long = "x".repeat(5000);
    let long_window = format!("{long}:1");
    let cases: [(&[&str], &[&str]); 7] = [
        (&["run", "--set", "t_end=1e300"], &["t_end", "1e7"]),
        (&["run", "--set", "t_end=-1e-300"], &["t_end"]),
        (&["run", "--window", "0:1e300"], &["--window", "t_end = 1000 s"]),
        (&["run", "--window", &long_window], &["--window", "…"]),
        (&["run", "--set", &long], &["--set", "KEY=VALUE", "…"]),
        (&["run", "--every", "-1"], &["--every"]),
        (&["config", "--config", "/nonexistent/x.toml"], &["--config", "/nonexistent/x.toml"]),
    ];
    for (args, needles) in cases {
        let r = dp_sim(args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        for n in needles {
            assert!(r.stderr.contains(n), "{args:?}: stderr `{}` lacks `{n}`", r.stderr);
        }
        assert!(r.stderr.len() < 400, "{args:?}: {} bytes of stderr", r.stderr.len());
        assert_compact(&r.stderr);
    }
}

// needs core: numbers in the core's messages (TuningError prints ω with `{}`) and the values it
// echoes are compact.
#[test]
fn the_cores_messages_are_compact_too() {
    let long = format!("seed={}", "9x".repeat(2500));
    let cases: [&[&str]; 2] = [
        &["config", "--set", "corrector.mode=fixed", "--set", "corrector.fixed_omega=1e300"],
        &["config", "--set", &long],
    ];
    for args in cases {
        let r = dp_sim(args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(r.stderr.len() < 400, "{args:?}: {} bytes of stderr", r.stderr.len());
        assert_compact(&r.stderr);
    }
}

// --- 7. tuning failures ------------------------------------------------------------------------

#[test]
fn a_notch_that_cannot_be_tuned_is_a_configuration_error() {
    // Far above the corrector's poles the tuning is ill-conditioned; validation bounds the notch
    // frequency, so such a run never starts (and `config` refuses it as `run` does).
    let args = ["--set", "corrector.mode=fixed", "--set", "corrector.fixed_omega=1e13"];
    for cmd in ["run", "config"] {
        let mut a = vec![cmd];
        a.extend(args);
        refused(&a, 2, &["corrector.fixed_omega", "must be in [0.01, 10] rad/s", "(got 1e13)"]);
    }
}

// --- 8. one configuration path -----------------------------------------------------------------

#[test]
fn config_rejects_what_run_rejects_with_the_same_message() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, "[wave]\nnoize = 1\n").expect("write");
    let file = p(&file);
    let cases: [&[&str]; 6] = [
        &["--set", "estimator.h=4.01"],
        &["--set", "estimator.prefilter"],
        &["--config", &file],
        &["--scenario", "paper3"],
        &["--set", "corrector.mode=fixed", "--set", "corrector.fixed_omega=1e13"],
        &["--set", "dt=nan"],
    ];
    for extra in cases {
        let run: Vec<&str> = ["run"].into_iter().chain(extra.iter().copied()).collect();
        let config: Vec<&str> = ["config"].into_iter().chain(extra.iter().copied()).collect();
        let (a, b) = (dp_sim(&run), dp_sim(&config));
        check_refused(&run, &a, 2, &[]);
        check_refused(&config, &b, 2, &[]);
        assert_eq!(a.stderr, b.stderr, "{extra:?}");
    }
}

#[test]
fn a_toml_syntax_error_names_the_file_and_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("broken.toml");
    std::fs::write(&file, "t_end = 20\n[wave\n").expect("write");
    refused(&["config", "--config", &p(&file)], 2, &["--config", "broken.toml", "line 2"]);
}

// needs core: from_layers reports type errors with the dotted key and the file line.
#[test]
fn a_wrong_type_in_a_file_names_the_key_and_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("long.toml");
    std::fs::write(&file, "t_end = \"long\"\n").expect("write");
    refused(&["run", "--config", &p(&file)], 2, &["long.toml", "t_end", "line 1"]);
}

// needs core: from_layers names the dotted key of duplicated keys, wrong array lengths and
// wrong types.
#[test]
fn bad_keys_in_a_file_are_named_with_their_dotted_key() {
    let dir = tempfile::tempdir().expect("tmp");
    let cases = [
        ("[wave]\namplitude = [1, 2, 3]\namplitude = [1, 2, 3]\n", "wave.amplitude"),
        ("[wave]\namplitude = [1, 2]\n", "wave.amplitude"),
        ("[estimator]\nprefilter = 3\n", "estimator.prefilter"),
        ("[corrector]\nswitch_time = \"soon\"\n", "corrector.switch_time"),
    ];
    for (i, (text, key)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("{i}.toml"));
        std::fs::write(&file, text).expect("write");
        refused(&["config", "--config", &p(&file)], 2, &["--config", key]);
    }
}

// needs core: validation once at the end (ScenarioConfig::from_layers).
#[test]
fn the_order_of_set_options_does_not_matter() {
    let a = dp_sim(&["config", "--set", "estimator.w_hi=0.9", "--set", "estimator.h=3"]);
    let b = dp_sim(&["config", "--set", "estimator.h=3", "--set", "estimator.w_hi=0.9"]);
    assert_eq!((a.code, b.code), (Some(0), Some(0)), "{} / {}", a.stderr, b.stderr);
    assert_eq!(a.stdout, b.stdout);
}

// needs core: validation bounds dt (and so the estimator's delay line) before anything is allocated.
#[cfg(unix)]
#[test]
fn a_tiny_dt_is_refused_by_validation() {
    for cmd in ["run", "config"] {
        // A 4 GiB address-space limit: if validation lets it through, the allocation fails fast
        // instead of taking the machine's memory.
        let mut c = Command::new("sh");
        c.args(["-c", "ulimit -v 4194304 && exec \"$0\" \"$@\"", env!("CARGO_BIN_EXE_dp-sim")]);
        c.args([cmd, "--set", "dt=1e-9", "--set", "t_end=1e-9"]);
        let r = guarded(c);
        assert_eq!(r.code, Some(2), "{cmd}: {}", r.stderr);
        assert!(r.stderr.starts_with("error: ") && r.stderr.contains("dt"), "{cmd}: {}", r.stderr);
    }
}

// needs core: validation bounds the set-point heading.
#[test]
fn an_absurd_heading_setpoint_is_refused() {
    let r = refused(&["run", "--set", "setpoints=[[0,0,0,1e300]]", "--set", "t_end=1"], 2, &["setpoints"]);
    assert_compact(&r.stderr);
}

// needs core: order independence of any distinct --set keys (ScenarioConfig::from_layers).
fn pool() -> Vec<(&'static str, Vec<&'static str>)> {
    // Mostly values that are valid or not depending on the others (w_hi·h < π, w_lo < w_init <
    // w_hi, h a multiple of dt), and a few invalid whatever the rest.
    vec![
        ("t_end", vec!["300", "20", "nan"]),
        ("dt", vec!["0.05", "0.1", "0.04", "0.07"]),
        ("estimator.h", vec!["3", "4", "2", "4.01"]),
        ("estimator.w_hi", vec!["0.9", "1.2", "0.5"]),
        ("estimator.w_lo", vec!["0.1", "0.55", "0.8"]),
        ("estimator.w_init", vec!["0.5", "0.85", "0.3"]),
        ("corrector.mode", vec!["off", "dynamical", "sometimes"]),
        ("wave.omega", vec!["0.3", "20"]),
        ("wave.noise", vec!["0.2", "-0.5"]),
        ("seed", vec!["7", "x"]),
        ("setpoints", vec!["[[0,1,2,3]]", "[[5,0,0,0],[1,0,0,0]]"]),
    ]
}

fn set_sequences() -> impl Strategy<Value = Vec<String>> {
    let n = pool().len();
    proptest::sample::subsequence((0..n).collect::<Vec<_>>(), 1..=6)
        .prop_flat_map(|keys| {
            let pool = pool();
            keys.into_iter()
                .map(|k| {
                    let (key, values) = pool[k].clone();
                    proptest::sample::select(values).prop_map(move |v| format!("{key}={v}"))
                })
                .collect::<Vec<_>>()
        })
        // Any key may come first.
        .prop_shuffle()
}

proptest! {
    // Each case spawns two processes: few cases, and a fixed seed so that every run checks the same.
    #![proptest_config(ProptestConfig {
        cases: 24,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(6),
        ..ProptestConfig::default()
    })]

    #[test]
    fn config_does_not_depend_on_the_order_of_set_options(sets in set_sequences()) {
        let args = |order: &[String]| {
            let mut a = vec!["config".to_string()];
            for s in order {
                a.push("--set".into());
                a.push(s.clone());
            }
            a
        };
        let forward = args(&sets);
        let reversed: Vec<String> = sets.iter().rev().cloned().collect();
        let backward = args(&reversed);
        let run = |a: &[String]| dp_sim(&a.iter().map(String::as_str).collect::<Vec<_>>());
        let (f, b) = (run(&forward), run(&backward));
        prop_assert_eq!(f.code, b.code, "{:?}: {} / {}", sets, f.stderr, b.stderr);
        prop_assert_eq!(f.stdout, b.stdout, "{:?}", sets);
    }
}
