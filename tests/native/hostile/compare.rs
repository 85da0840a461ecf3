//! `dp-sim compare` under hostile arms: too few or too many, malformed or repeated edits, values
//! out of bounds, work that multiplies past the cap with the arms; each refusal names the option,
//! is short, and leaves an existing `--json` target as it was.

use dp_lab::sim::scenario::validate::bounds::ARMS_MAX;

use super::*;

#[test]
fn bad_arms_are_refused_naming_the_option_and_leave_the_json_intact() {
    let dir = tempfile::tempdir().expect("tmp");
    let json = sentinel(dir.path(), "out.json");
    let before = names(dir.path());
    let j = p(&json);
    let long = format!("corrector.mode={}", "x".repeat(100_000));
    let many: Vec<String> = (0..=ARMS_MAX).map(|_| "--arm=corrector.mode=off".to_string()).collect();
    let mut too_many: Vec<&str> = vec!["compare", "--json", &j];
    too_many.extend(many.iter().map(String::as_str));
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["compare", "--json", &j, "--arm", "corrector.mode=off"], vec!["--arm", "2 to 16"]),
        (too_many, vec!["--arm", "2 to 16"]),
        (
            vec!["compare", "--json", &j, "--arm", "corrector.mode", "--arm", "corrector.mode=off"],
            vec!["--arm", "KEY=VALUE"],
        ),
        (
            vec!["compare", "--json", &j, "--arm", ";;", "--arm", "corrector.mode=off"],
            vec!["--arm", "KEY=VALUE"],
        ),
        (
            vec![
                "compare",
                "--json",
                &j,
                "--arm",
                "corrector.mode=off;corrector.mode=astatic",
                "--arm",
                "dt=0.1",
            ],
            vec!["--arm", "corrector.mode"],
        ),
        (
            vec!["compare", "--json", &j, "--arm", "controller.ki=-1,0,0", "--arm", "dt=0.1"],
            vec!["--arm", "controller.ki", "[0, 1e14]"],
        ),
        (vec!["compare", "--json", &j, "--arm", &long, "--arm", "dt=0.1"], vec!["--arm", "corrector.mode"]),
        (
            vec!["compare", "--json", &j, "--arm", "wave.omeag=0.3", "--arm", "dt=0.1"],
            vec!["--arm", "wave.omega"],
        ),
        (
            vec!["compare", "--json", &j, "--arm", "dt=0.1", "--arm", "dt=0.05", "--window", "10:5"],
            vec!["--window", "TO must be > FROM"],
        ),
    ];
    for (args, needles) in &cases {
        let r = refused(args, 2, needles);
        assert!(r.stderr.len() < 400, "{args:?}: {}", r.stderr);
        assert_compact(&r.stderr);
        assert_intact(&json);
    }
    assert_eq!(names(dir.path()), before);
}

#[test]
fn arms_whose_work_adds_past_the_cap_are_refused_before_any_runs() {
    // Each arm alone is within the cap (2e7 steps of 2.5e8), the sixteen together are not.
    let arms: Vec<String> = (0..16).map(|k| format!("--arm=seed={k}")).collect();
    let mut args = vec!["compare", "--set", "t_end=1e6"];
    args.extend(arms.iter().map(String::as_str));
    let r = refused(&args, 2, &["comparison would cost", "--arm", "t_end"]);
    assert_compact(&r.stderr);
}
