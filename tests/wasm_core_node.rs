//! The core's wasm32 cases of `tests/wasm_core.rs`, in Node.js (`wasm-pack test --node`): no
//! `run_in_browser` here, so the browser run skips this file.
#![cfg(target_arch = "wasm32")]

include!("wasm_shared/core_cases.rs");
