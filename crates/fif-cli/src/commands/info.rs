//! `fif info`: a field file's header, after the file is fully checked (checksum included).

use std::path::PathBuf;

use clap::Args;
use fif_core::io::{AnyField, read_field_header};

use crate::util::CliResult;

/// `fif info` arguments.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// A field file.
    pub field: PathBuf,
}

/// Runs `fif info`.
pub fn run(a: InfoArgs) -> CliResult<()> {
    // The full load verifies the checksum over header and factors: an edited header is refused
    // here as everywhere else.
    AnyField::load(&a.field).map_err(|e| e.to_string())?;
    let header = read_field_header(&a.field).map_err(|e| e.to_string())?;
    crate::output::print_line(&serde_json::to_string_pretty(&header).map_err(|e| e.to_string())?)?;
    Ok(())
}
