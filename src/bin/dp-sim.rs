//! `dp-sim`: headless runs of DP Lab scenarios (see `dp-sim --help`).
//!
//! Errors print as `error: …` on stderr. Exit status: 0 success (also when the reader of stdout
//! goes away), 1 the run diverged or an output could not be written, 2 bad usage or configuration,
//! 128 + the signal when SIGINT, SIGTERM or SIGHUP stopped a run.

/// The CLI is native only (`dp_lab::cli`); on wasm32 this binary is empty, so that `cargo clippy
/// --bins --target wasm32-unknown-unknown` and the wasm test builds (which build every binary)
/// work.
fn main() {
    #[cfg(not(target_arch = "wasm32"))]
    std::process::exit(dp_lab::cli::main());
}
