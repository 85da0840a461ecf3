//! `dp-sim`: headless runs of DP Lab scenarios (see `dp-sim --help`).

fn main() {
    use clap::Parser;
    let cli = dp_lab::cli::Cli::parse();
    if let Err(e) = dp_lab::cli::run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}
