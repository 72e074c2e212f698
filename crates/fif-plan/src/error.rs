//! The planning crate's error type.

use fif_core::FifError;

/// Why planning could not be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A parameter is out of its domain.
    #[error("invalid {what} = {value}: {why}")]
    InvalidParameter {
        /// The parameter.
        what: String,
        /// Its value.
        value: String,
        /// Why it is refused.
        why: String,
    },
    /// The information map failed (e.g. a pose outside the field).
    #[error(transparent)]
    Core(#[from] FifError),
}

/// `Result` with [`PlanError`].
pub type Result<T, E = PlanError> = std::result::Result<T, E>;
