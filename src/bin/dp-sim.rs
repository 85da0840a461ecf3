//! `dp-sim`: headless runs of DP Lab scenarios (see `dp-sim --help`).

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use clap::Parser;
    let cli = dp_lab::cli::Cli::parse();
    if let Err(e) = dp_lab::cli::run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}

/// The CLI is native only. On wasm32 this binary is empty, so that `cargo clippy --bins --target
/// wasm32-unknown-unknown` and the wasm test builds (which build every binary) work.
#[cfg(target_arch = "wasm32")]
fn main() {}
