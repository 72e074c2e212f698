//! The bridge's error type: every failure names what it was doing and, for files, the path.

/// Why a COLMAP step could not run.
#[derive(Debug, thiserror::Error)]
pub enum ColmapError {
    /// No Python venv was found.
    #[error(
        "no Python venv with pycolmap found (looked at: {searched}); run `just setup` (creates .venv with pycolmap==4.2.1) or set FIF_VENV to a venv"
    )]
    NoVenv {
        /// The places looked at.
        searched: String,
    },
    /// The venv exists but `import pycolmap` failed.
    #[error(
        "venv {venv}: cannot import pycolmap ({why}); run `just setup` to install pycolmap==4.2.1"
    )]
    NoPycolmap {
        /// The venv.
        venv: String,
        /// Python's message.
        why: String,
    },
    /// The venv was made by another Python than the embedded one.
    #[error(
        "venv {venv} is for Python {venv_version} but this binary embeds Python {embedded}; recreate it with `just setup`"
    )]
    VersionMismatch {
        /// The venv.
        venv: String,
        /// Its version (pyvenv.cfg).
        venv_version: String,
        /// The embedded interpreter's version.
        embedded: String,
    },
    /// A call into the bridge module raised.
    #[error("pycolmap {step}: {why}")]
    Python {
        /// The step (`mapping`, `registration`, ...).
        step: String,
        /// The Python exception.
        why: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {why}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        why: String,
    },
    /// A view could not be rendered.
    #[error("rendering {path}: {why}")]
    Render {
        /// The image file.
        path: String,
        /// Why.
        why: String,
    },
    /// The inputs are inconsistent or a parameter is out of its domain.
    #[error("invalid {what} = {value}: {why}")]
    InvalidParameter {
        /// The parameter.
        what: String,
        /// Its value.
        value: String,
        /// Why.
        why: String,
    },
}

/// `Result` with [`ColmapError`].
pub type Result<T, E = ColmapError> = std::result::Result<T, E>;

pub(crate) fn io_err(path: &std::path::Path, e: impl std::fmt::Display) -> ColmapError {
    ColmapError::Io {
        path: path.display().to_string(),
        why: e.to_string(),
    }
}
