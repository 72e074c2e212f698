//! Errors across the boundary: the core's errors become Python exceptions with the CLI's
//! messages (`FieldFileError` for malformed field files, `FileNotFoundError` for missing files,
//! `MemoryError` for an allocation the machine refuses, `ValueError` for everything else about
//! the input). Nothing panics across the boundary.

use fif_core::FifError;
use pyo3::exceptions::{PyFileNotFoundError, PyMemoryError, PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _fif,
    FieldFileError,
    PyValueError,
    "A field file is malformed, edited, truncated or of another format version."
);

/// The Python exception for a core error.
pub fn to_py(e: FifError) -> PyErr {
    match &e {
        FifError::FieldFile { .. } => FieldFileError::new_err(e.to_string()),
        FifError::Io { why, .. } if why.contains("No such file") => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        FifError::Io { .. } => PyOSError::new_err(e.to_string()),
        FifError::OutOfMemory { .. } => PyMemoryError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` with `msg`.
pub fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}
