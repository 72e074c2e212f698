//! `fif`: build, query and inspect Fisher Information Fields from the command line.
//!
//! A thin layer over `fif-core` and `fif-sim`: argument parsing and validation (`args`), outputs
//! that never overwrite an input (`output`), the memory budget (`memory`), one file per
//! subcommand (`commands`). Every failure exits with status 2 and one line naming the file, row,
//! option and value; nothing panics on input.

// The doc comments are clap's --help text, whose `<placeholders>` rustdoc would read as HTML.
#![allow(rustdoc::invalid_html_tags)]

mod args;
mod commands;
mod memory;
mod output;
mod util;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use commands::{Ctx, build, demo, eval, fit_gp, gp_params, info, render, simulate, threshold};

/// Fisher Information Field: how well can a camera at a 6-DoF pose localize against the
/// landmarks, in constant time.
#[derive(Parser)]
#[command(name = "fif", version, about, long_about = None)]
struct Cli {
    /// Most bytes one allocation that an argument asks for may take (field factors, simulated
    /// sets): a number of bytes or with K, M, G, T (x 1024^k). Default: half of physical memory.
    #[arg(long, global = true, value_parser = memory::parse_size)]
    memory_budget: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build a field from a landmark file and save it.
    Build(build::BuildArgs),
    /// Evaluate FIMs and metrics at poses: directly, or through a lattice or a saved field.
    Eval(eval::EvalArgs),
    /// Print a field file's header (after checking the whole file).
    Info(info::InfoArgs),
    /// Write simulated landmark or pose files.
    #[command(subcommand)]
    Simulate(simulate::SimulateCommand),
    /// The information threshold epsilon of Sec. V-B for a map and metric.
    Threshold(threshold::ThresholdArgs),
    /// Print the shipped GP hyperparameter file for N_s.
    GpParams(gp_params::GpParamsArgs),
    /// Fit the GP hyperparameters (marginal likelihood, sigmoid visibility) and write the file.
    FitGp(fit_gp::FitGpArgs),
    /// Render RGB and depth PNGs of a procedural scene at the poses of a pose file.
    Render(render::RenderArgs),
    /// The small default job: simulate the paper's landmarks, build a field, query it against
    /// the point cloud, print a summary.
    Demo(demo::DemoArgs),
}

/// Parses the command line; a usage error is one line on stderr and exit status 2 (help and
/// version print as usual).
fn parse() -> Result<Cli, ExitCode> {
    match Cli::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) if !e.use_stderr() => {
            // Help and version: their text must reach standard output, or it is an error.
            match output::print_line(e.render().to_string().trim_end()) {
                Ok(()) => Err(ExitCode::SUCCESS),
                Err(why) => {
                    eprintln!("fif: error: {why}");
                    Err(ExitCode::from(2))
                }
            }
        }
        Err(e) => {
            let text = e.render().to_string();
            let line = text
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("bad arguments");
            let line = line.strip_prefix("error: ").unwrap_or(line);
            eprintln!("fif: error: {line} (fif --help)");
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    let cli = match parse() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let ctx = Ctx {
        budget: cli.memory_budget.unwrap_or_else(memory::default_budget),
    };
    let result = match cli.command {
        Command::Build(a) => build::run(a, ctx),
        Command::Eval(a) => eval::run(a, ctx),
        Command::Info(a) => info::run(a),
        Command::Simulate(c) => simulate::run(c, ctx),
        Command::Threshold(a) => threshold::run(a, ctx),
        Command::GpParams(a) => gp_params::run(a),
        Command::FitGp(a) => fit_gp::run(a),
        Command::Render(a) => render::run(a, ctx),
        Command::Demo(a) => demo::run(a, ctx),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fif: error: {e}");
            ExitCode::from(2)
        }
    }
}
