//! `fif`: build, query and inspect Fisher Information Fields from the command line.
//!
//! A thin layer over `fif-core` and `fif-sim`: argument parsing, file formats, progress bars and
//! one-line errors. Every failure exits non-zero with one line naming the file, row and field.

mod commands;
mod eval;
mod util;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Fisher Information Field: how well can a camera at a 6-DoF pose localize against the
/// landmarks, in constant time.
#[derive(Parser)]
#[command(name = "fif", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build a field from a landmark file and save it.
    Build(commands::BuildArgs),
    /// Evaluate FIMs and metrics at poses: directly, or through a lattice or a saved field.
    Eval(eval::EvalArgs),
    /// Print a field file's header.
    Info(commands::InfoArgs),
    /// Write simulated landmark or pose files.
    #[command(subcommand)]
    Simulate(commands::SimulateCommand),
    /// The information threshold epsilon of Sec. V-B for a map and metric.
    Threshold(commands::ThresholdArgs),
    /// Print the shipped GP hyperparameter file for N_s.
    GpParams(commands::GpParamsArgs),
    /// Fit the GP hyperparameters (marginal likelihood, sigmoid visibility) and write the file.
    FitGp(commands::FitGpArgs),
    /// Render RGB and depth PNGs of a procedural scene at the poses of a pose file.
    Render(commands::RenderArgs),
    /// The small default job: simulate the paper's landmarks, build a field, query it against
    /// the point cloud, print a summary.
    Demo(commands::DemoArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Build(a) => commands::build(a),
        Command::Eval(a) => eval::eval(a),
        Command::Info(a) => commands::info(a),
        Command::Simulate(c) => commands::simulate(c),
        Command::Threshold(a) => commands::threshold(a),
        Command::GpParams(a) => commands::gp_params(a),
        Command::FitGp(a) => commands::fit_gp(a),
        Command::Render(a) => commands::render(a),
        Command::Demo(a) => commands::demo(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fif: error: {e}");
            ExitCode::from(2)
        }
    }
}
