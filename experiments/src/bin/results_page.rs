//! Generates `results/README.md` from the experiments' summaries (see
//! [`fif_experiments::page`]: one section per experiment, from a registry).

use std::path::PathBuf;

use clap::Parser;

/// Arguments.
#[derive(Parser, Debug)]
struct Args {
    /// The results folder.
    #[arg(long, default_value = "results")]
    results: PathBuf,
}

fn main() -> std::process::ExitCode {
    fif_experiments::run(|| fif_experiments::page::write(&Args::parse().results))
}
