//! The error type of the GP hyperparameter fitter.

use fif_core::FifError;

/// Everything that can go wrong while fitting. Every variant names what was wrong and its value.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum GpFitError {
    /// An input (configuration, axes, targets, hyperparameter) is out of its valid range.
    #[error("invalid {what} = {value}: {why}")]
    InvalidInput {
        /// Which input.
        what: String,
        /// Its value, printed.
        value: String,
        /// Why it is invalid.
        why: String,
    },
    /// The kernel matrix `K = s2 K0 + noise I` could not be factorised even after the largest
    /// jitter of the jitter policy ([`crate::MAX_RELATIVE_JITTER`] times its mean diagonal).
    #[error(
        "kernel matrix not positive definite (length_scale = {length_scale}, variance = {variance}, noise = {noise}) even with jitter {max_jitter:e}"
    )]
    NotPositiveDefinite {
        /// `l`.
        length_scale: f64,
        /// `s2`.
        variance: f64,
        /// The fixed noise variance.
        noise: f64,
        /// The largest jitter tried (absolute).
        max_jitter: f64,
    },
    /// No starting point gave a finite likelihood: nothing to optimise.
    #[error("no valid fit: {0}")]
    NoValidFit(String),
    /// An error of the core (parameter validation, atomic file writing).
    #[error(transparent)]
    Core(#[from] FifError),
    /// Serialising the parameters failed.
    #[error("cannot serialise: {0}")]
    Serialize(String),
}

/// Short alias.
pub type Result<T> = std::result::Result<T, GpFitError>;

/// An [`GpFitError::InvalidInput`] from its parts.
pub(crate) fn invalid(what: &str, value: impl ToString, why: &str) -> GpFitError {
    GpFitError::InvalidInput {
        what: what.to_string(),
        value: value.to_string(),
        why: why.to_string(),
    }
}
