//! `dp-sim capability` under hostile options: directions out of range or not a number, a dynamic
//! rose whose runs multiply past the work cap, outputs that clash; each refused naming the option,
//! with nothing written.

use super::*;

#[test]
fn directions_out_of_range_are_refused_naming_the_option() {
    for bad in ["0", "-3", "361", "99999999999999999999"] {
        let r = dp_sim(&["capability", "--directions", bad]);
        assert_eq!(r.code, Some(2), "--directions {bad}: {}", r.stderr);
        assert!(r.stderr.contains("--directions"), "{}", r.stderr);
        assert!(r.stderr.len() < 400, "{}", r.stderr);
    }
}

#[test]
fn a_dynamic_rose_past_the_work_cap_is_refused_before_any_run() {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = sentinel(dir.path(), "rose.csv");
    let csv_s = p(&csv);
    let args = [
        "capability",
        "--dynamic",
        "--directions",
        "360",
        "--set",
        "capability.run_s=100000",
        "--set",
        "dt=0.001",
        "--set",
        "estimator.h=4",
        "--set",
        "wave.noise_hold=0.1",
        "--csv",
        &csv_s,
    ];
    let r = refused(&args, 2, &["--dynamic", "--directions", "capability.run_s"]);
    assert!(r.stderr.len() < 500, "{}", r.stderr);
    assert_intact(&csv);
}

#[test]
fn the_same_file_for_csv_and_json_is_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = sentinel(dir.path(), "rose.out");
    let out_s = p(&out);
    let r = dp_sim(&["capability", "--csv", &out_s, "--json", &out_s]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert_intact(&out);
}

#[test]
fn bad_capability_keys_name_the_key_and_the_bound() {
    refused(&["capability", "--set", "capability.footprint_m=-1"], 2, &["capability.footprint_m", "0.1"]);
    refused(&["capability", "--set", "thrusters.failed=0"], 2, &["thrusters.failed", "[1, 6]"]);
    refused(&["capability", "--set", "thrusters.failed=2,2"], 2, &["thrusters.failed", "once"]);
    refused(&["capability", "--set", r#"thrusters.failures=[[5, 1, "melted"]]"#], 2, &["thrusters.failures"]);
    refused(
        &["capability", "--set", r#"thrusters.failures=[[5, 1, "off"], [1, 2, "off"]]"#],
        2,
        &["time order"],
    );
}
