//! `dp-sim`: headless runs of DP Lab scenarios (see `dp-sim --help`).
//!
//! Errors print as `error: …` on stderr. Exit status: 0 success (also when the reader of stdout
//! goes away), 1 the run diverged or an output could not be written, 2 bad usage or configuration,
//! 128 + the signal when SIGINT, SIGTERM or SIGHUP stopped a run.

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use clap::Parser;
    let code = match dp_lab::cli::Cli::try_parse() {
        Err(e) => dp_lab::cli::report_clap(&e),
        Ok(cli) => match dp_lab::cli::run(cli) {
            Ok(()) => 0,
            Err(failure) => {
                if let Some(e) = failure.error() {
                    dp_lab::cli::say(&format!("error: {e:#}"));
                }
                failure.exit_code()
            }
        },
    };
    std::process::exit(code);
}

/// The CLI is native only. On wasm32 this binary is empty, so that `cargo clippy --bins --target
/// wasm32-unknown-unknown` and the wasm test builds (which build every binary) work.
#[cfg(target_arch = "wasm32")]
fn main() {}
