//! The real core compiled to wasm32, in a browser (`wasm-pack test --headless --chrome`): the
//! tuning identities, the whole `paper1` run against the native golden file, and errors that stay
//! errors (no panic) in wasm. The same cases run in Node.js from `tests/wasm_core_node.rs`.
#![cfg(target_arch = "wasm32")]

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

include!("wasm_shared/core_cases.rs");
