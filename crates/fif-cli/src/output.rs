//! Opening outputs: an output must not be one of the command's inputs (by file identity, so a
//! symlink or another spelling of the same path is caught), and it is opened before any work so a
//! missing folder fails at once. Writing goes through the one atomic writer,
//! [`fif_core::atomic::AtomicFile`].

use std::path::Path;

use fif_core::atomic::{AtomicFile, is_same_file};

use crate::util::{CliResult, shown};

/// Refuses `out` when it is the same file as one of `inputs` (given as `(option, path)`).
pub fn check_distinct(out: &Path, inputs: &[(&str, Option<&Path>)]) -> CliResult<()> {
    for (option, input) in inputs {
        if let Some(input) = input
            && is_same_file(out, input)
        {
            return Err(format!(
                "--out {} is the same file as {option} {}: refusing to overwrite an input",
                shown(out),
                shown(input)
            ));
        }
    }
    Ok(())
}

/// Checks `out` against `inputs`, then opens it (see [`fif_core::atomic`]).
pub fn open_output(out: &Path, inputs: &[(&str, Option<&Path>)]) -> CliResult<AtomicFile> {
    check_distinct(out, inputs)?;
    AtomicFile::create(out).map_err(|e| format!("--out: {e}"))
}

/// Writes `f` through `write` and commits it; I/O errors name the output.
pub fn finish(
    mut f: AtomicFile,
    write: impl FnOnce(&mut AtomicFile) -> std::io::Result<()>,
) -> CliResult<()> {
    let name = f.shown().to_string();
    write(&mut f).map_err(|e| format!("{name}: {e}"))?;
    f.commit().map_err(|e| e.to_string())
}

/// Prints a summary line: on standard output, or on standard error when the data itself goes to
/// standard output (`--out -`).
pub fn say(out: &Path, msg: &str) -> CliResult<()> {
    if out.as_os_str() == "-" {
        eprintln!("{msg}");
        Ok(())
    } else {
        print_line(msg)
    }
}

/// Prints `text` and a line break on standard output, flushed: a closed or full standard output
/// (`fif info f | head -0`, `> /dev/full`) is an error naming it, not a panic (`println!` panics).
pub fn print_line(text: &str) -> CliResult<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .map_err(|e| format!("standard output: {e}"))
}
