//! The native run of `paper1` at checkpoint times, pinned in `tests/golden/paper1_checkpoints.json`,
//! and of the irregular-sea preset `jonswap` in `tests/golden/jonswap_checkpoints.json`.
//! The same file is checked by the wasm32 build in a browser and in Node.js (`tests/wasm_shared/`), so both
//! targets are held to the same numbers. `UPDATE_GOLDEN=1 cargo test --test native golden::` rewrites it.

use dp_lab::sim::ScenarioConfig;
use dp_lab::sim::golden::{Checkpoints, GOLDEN_TIMES, checkpoints};

fn check_against_file(config: ScenarioConfig, file: &str) {
    let name = config.name.clone();
    let got = checkpoints(config, &GOLDEN_TIMES).expect("run");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(file, serde_json::to_string_pretty(&got).expect("json") + "\n").expect("write golden");
    }
    let want: Checkpoints =
        serde_json::from_str(&std::fs::read_to_string(file).expect("golden file")).expect("parse");
    let diff = got.max_relative_difference(&want).expect("same checkpoints");
    // Native against native: the same binary arithmetic, so this should be exactly 0.
    assert!(diff <= 1e-12, "{name} drifted from the golden file by {diff:e} (relative)");
}

#[test]
fn paper1_checkpoints_match_the_golden_file() {
    check_against_file(
        ScenarioConfig::paper1(),
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/paper1_checkpoints.json"),
    );
}

#[test]
fn jonswap_checkpoints_match_the_golden_file() {
    check_against_file(
        ScenarioConfig::jonswap(),
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/jonswap_checkpoints.json"),
    );
}
