//! `--set` overrides the file: the README's workflow (`dp-sim config > my.toml`, then
//! `--config my.toml --set wave.omega=0.3`) works, a single value replacing the schedule it stands
//! for; the same key twice on the command line and a value with a pasted second line are refused
//! naming the key.

use dp_lab::sim::{ScenarioConfig, Schedule};

use super::*;

/// `dp-sim config > my.toml` into `dir`.
fn my_toml(dir: &Path, scenario: &str) -> PathBuf {
    let r = dp_sim(&["config", "--scenario", scenario]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let file = dir.join("my.toml");
    std::fs::write(&file, &r.stdout).expect("write my.toml");
    file
}

fn config_of(r: &Run) -> ScenarioConfig {
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    ScenarioConfig::from_toml(&r.stdout()).expect("config prints a valid scenario")
}

#[test]
fn the_readme_workflow_sets_one_value_over_a_full_file() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = p(&my_toml(dir.path(), "paper2"));
    let c =
        config_of(&dp_sim(&["config", "--scenario", "paper2", "--config", &file, "--set", "wave.omega=0.3"]));
    assert_eq!(c.wave.schedule, Schedule::constant(0.3), "the single value replaces the file's schedule");
    assert_eq!(c.wave.noise, 0.2, "the rest of the file stays");
    let c = config_of(&dp_sim(&["config", "--config", &file, "--set", "setpoint=1,2,3"]));
    assert_eq!(c.setpoints, Schedule::constant([1.0, 2.0, 3.0]));
    // The other way round: a --set schedule over a file's single value.
    std::fs::write(dir.path().join("one.toml"), "wave.omega = 0.5\n").expect("write");
    let one = p(&dir.path().join("one.toml"));
    let c = config_of(&dp_sim(&["config", "--config", &one, "--set", "wave.schedule=[[0,0.4],[10,0.6]]"]));
    assert_eq!(*c.wave.schedule.first(), 0.4);

    // And the run itself, as the README gives it.
    let summary = dir.path().join("s.json");
    let r = dp_sim(&[
        "run",
        "--config",
        &file,
        "--set",
        "wave.omega=0.3",
        "--set",
        "t_end=20",
        "--summary",
        &p(&summary),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(json(&summary)["final_w_true"].as_f64(), Some(0.3));
}

#[test]
fn a_key_set_twice_is_refused_naming_it() {
    for (a, b) in [("wave.noise=0.1", "wave.noise=0.2"), ("wave.noise=0.1", " wave.noise = 0.1")] {
        for cmd in ["run", "config"] {
            let r = refused(&[cmd, "--set", a, "--set", b], 2, &["--set", "wave.noise", "given twice"]);
            assert!(r.stderr.len() < 300, "{}", r.stderr);
        }
    }
    // A single value and the schedule it stands for, both on the command line: one of them.
    refused(&["config", "--set", "wave.omega=0.3", "--set", "wave.schedule=[[0,0.4]]"], 2, &["wave.omega"]);
}

#[test]
fn a_value_with_a_pasted_second_line_is_refused_not_cut() {
    for value in
        ["wave.schedule=[[0, 0.3]]\nx = 1", "wave.noise=0.1\n0.2", "name=lab\r\n", "wave.noise=0.1\u{7}"]
    {
        let r = refused(&["config", "--set", value], 2, &["--set", value.split('=').next().unwrap_or("")]);
        assert!(r.stderr.contains("one line"), "{}", r.stderr);
        assert!(
            !r.stderr.trim_end().contains('\n') && !r.stderr.contains('\u{7}'),
            "escaped: {:?}",
            r.stderr
        );
    }
}
