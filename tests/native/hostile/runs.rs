//! Hostile runs: fit windows, the run length and tuning failures.

use super::*;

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
