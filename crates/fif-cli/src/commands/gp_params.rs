//! `fif gp-params`: the shipped GP hyperparameter file for N_s.

use clap::Args;
use fif_core::GpParams;

use crate::util::CliResult;

/// `fif gp-params` arguments.
#[derive(Args, Debug)]
pub struct GpParamsArgs {
    /// N_s: 30, 50, 70, 100, 120 or 150.
    #[arg(long)]
    pub samples: usize,
}

/// Runs `fif gp-params`.
pub fn run(a: GpParamsArgs) -> CliResult<()> {
    let p = GpParams::shipped(a.samples).map_err(|e| e.to_string())?;
    crate::output::print_line(&serde_json::to_string_pretty(&p).map_err(|e| e.to_string())?)?;
    Ok(())
}
