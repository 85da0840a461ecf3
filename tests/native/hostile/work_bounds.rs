//! Work and disk that multiply past every single bound: the product steps × step cost × runs ×
//! windows is bounded, the CSV's size is estimated before anything is written, and a long run
//! reports its progress off a terminal too.

use dp_lab::sim::scenario::validate::bounds;

use super::*;

#[test]
fn a_run_whose_work_multiplies_past_the_cap_is_refused_naming_the_options() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = sentinel(dir.path(), "out.csv");
    let before = names(dir.path());
    // Each value is within its bound: 1000 components, dt = 1 ms, 10 000 s.
    let heavy = [
        "run",
        "--set",
        "wave.spectrum=jonswap",
        "--set",
        "wave.components=1000",
        "--set",
        "dt=0.001",
        "--set",
        "t_end=10000",
        "--set",
        "estimator.h=4",
        "--set",
        "wave.noise_hold=0.1",
        "--csv",
    ];
    let mut args = heavy.to_vec();
    let csv_s = p(&csv);
    args.push(&csv_s);
    let r = refused(&args, 2, &["t_end", "dt", "wave.components", "--allow-large"]);
    assert!(r.stderr.len() < 500, "{}", r.stderr);
    assert_compact(&r.stderr);
    assert_intact(&csv);
    assert_eq!(names(dir.path()), before);
}

#[test]
fn many_windows_are_refused_by_count_and_by_work() {
    let many: Vec<String> = (0..bounds::WINDOWS_MAX + 1).map(|i| format!("{i}:{}", i + 1)).collect();
    let mut args = vec!["run"];
    for w in &many {
        args.extend(["--window", w.as_str()]);
    }
    refused(&args, 2, &["--window", "at most"]);
}

#[test]
fn a_sweep_whose_runs_multiply_past_the_cap_is_refused() {
    let omegas: Vec<String> = (0..5000).map(|i| format!("{}", 0.1 + i as f64 * 1e-4)).collect();
    let list = omegas.join(",");
    let r = refused(&["sweep", "--omega", &list, "--mode", "astatic"], 2, &["--omega", "t_end", "sweep"]);
    assert!(r.stderr.len() < 500, "{}", r.stderr);
}

#[test]
fn a_csv_above_the_cap_needs_allow_large() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = dir.path().join("big.csv");
    // 2·10⁷ rows of about 740 bytes: 15 GB, above the 2 GB cap (and a light run of paper1's cost).
    let args = ["run", "--set", "t_end=1e6", "--csv", &p(&csv)];
    refused(&args, 2, &["--csv", "GB", "--every", "--allow-large"]);
    assert!(!csv.exists());
}

#[test]
fn a_csv_larger_than_the_free_space_is_refused_even_with_allow_large() {
    // A file system smaller than the CSV: /dev/shm (a RAM disk) when it is, else the temp dir.
    let dir = ["/dev/shm", "/tmp"]
        .iter()
        .filter_map(|d| tempfile::tempdir_in(d).ok())
        .find(|d| fs4::available_space(d.path()).is_ok_and(|free| free < 70_000_000_000));
    let Some(dir) = dir else {
        eprintln!("skipped: no file system here with less than 70 GB free");
        return;
    };
    let csv = dir.path().join("huge.csv");
    // 10⁸ rows of about 740 bytes: 74 GB.
    let args = ["run", "--set", "dt=0.1", "--set", "t_end=1e7", "--csv", &p(&csv), "--allow-large"];
    refused(&args, 2, &["--csv", "free"]);
    assert!(!csv.exists());
}

#[test]
fn a_long_run_off_a_terminal_reports_progress_on_stderr() {
    // The interval is set to 0 so that the lines come at every update (the test waits for none).
    let mut c = dp_sim_command(&["run", "--set", "t_end=100"]);
    c.env("DP_SIM_PROGRESS_SECONDS", "0");
    let r = guarded(c);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lines: Vec<&str> = r.stderr.lines().filter(|l| l.starts_with("progress: run ")).collect();
    assert!(lines.len() >= 2, "{}", r.stderr);
    assert!(lines.iter().any(|l| l.contains("of 2000 steps")), "{}", r.stderr);
    // Without the variable a short run is silent.
    let r = dp_sim(&["run", "--set", "t_end=100"]);
    assert_eq!((r.code, r.stderr.as_str()), (Some(0), ""));
}
