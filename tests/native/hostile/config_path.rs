//! One configuration path: `run` and `config` accept and refuse the same, files name key and
//! line, the order of options does not matter.

use std::process::Command;

use proptest::prelude::*;

use super::*;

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

// from_layers reports type errors with the dotted key and the file line.
#[test]
fn a_wrong_type_in_a_file_names_the_key_and_line() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("long.toml");
    std::fs::write(&file, "t_end = \"long\"\n").expect("write");
    refused(&["run", "--config", &p(&file)], 2, &["long.toml", "t_end", "line 1"]);
}

// from_layers names the dotted key of duplicated keys, wrong array lengths and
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

// validation once at the end (ScenarioConfig::from_layers).
#[test]
fn the_order_of_set_options_does_not_matter() {
    let a = dp_sim(&["config", "--set", "estimator.w_hi=0.9", "--set", "estimator.h=3"]);
    let b = dp_sim(&["config", "--set", "estimator.h=3", "--set", "estimator.w_hi=0.9"]);
    assert_eq!((a.code, b.code), (Some(0), Some(0)), "{} / {}", a.stderr, b.stderr);
    assert_eq!(a.stdout, b.stdout);
}

// validation bounds dt (and so the estimator's delay line) before anything is allocated.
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

// validation bounds the set-point heading.
#[test]
fn an_absurd_heading_setpoint_is_refused() {
    let r = refused(&["run", "--set", "setpoints=[[0,0,0,1e300]]", "--set", "t_end=1"], 2, &["setpoints"]);
    assert_compact(&r.stderr);
}

// order independence of any distinct --set keys (ScenarioConfig::from_layers).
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
