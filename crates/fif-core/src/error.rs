//! The one error type of the core.

/// Everything that can go wrong in the core. Every variant names what was wrong and its value.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum FifError {
    /// A query position lies outside the field's box.
    #[error("position ({x}, {y}, {z}) is outside the field box [{min:?}, {max:?}]")]
    OutsideField {
        /// x of the query.
        x: f64,
        /// y of the query.
        y: f64,
        /// z of the query.
        z: f64,
        /// box minimum.
        min: [f64; 3],
        /// box maximum.
        max: [f64; 3],
    },
    /// A query position lies in a block a block-sparse field has not allocated.
    #[error("position ({x}, {y}, {z}) is not covered by the field's allocated blocks")]
    NotCovered {
        /// x of the query.
        x: f64,
        /// y of the query.
        y: f64,
        /// z of the query.
        z: f64,
    },
    /// A quaternion's norm is too far from 1.
    #[error("quaternion (qw,qx,qy,qz) = ({w}, {x}, {y}, {z}) has norm {norm}, not 1 within {tol}")]
    NonUnitQuaternion {
        /// w
        w: f64,
        /// x
        x: f64,
        /// y
        y: f64,
        /// z
        z: f64,
        /// its norm
        norm: f64,
        /// the tolerance
        tol: f64,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// which value.
        what: String,
        /// the value.
        value: f64,
    },
    /// A parameter is out of its valid range.
    #[error("invalid {what}: {value} ({why})")]
    InvalidParameter {
        /// which parameter.
        what: String,
        /// its value, printed.
        value: String,
        /// why it is invalid.
        why: String,
    },
    /// No landmarks where at least one is needed.
    #[error("the landmark set is empty")]
    EmptyLandmarks,
    /// The FIM is singular or not positive definite where the metric needs it.
    #[error("degenerate FIM: {why} (det = {det}, smallest eigenvalue = {min_eig})")]
    DegenerateFim {
        /// what failed.
        why: String,
        /// its determinant.
        det: f64,
        /// its smallest eigenvalue.
        min_eig: f64,
    },
    /// The map cannot answer this query (e.g. a full FIM from a trace field).
    #[error("{0}")]
    Unsupported(String),
    /// The GP sample covariance could not be factorised.
    #[error(
        "GP kernel matrix is not positive definite (n_samples = {n_samples}, length_scale = {length_scale}, variance = {variance}, noise = {noise})"
    )]
    GpNotPositiveDefinite {
        /// N_s.
        n_samples: usize,
        /// l.
        length_scale: f64,
        /// sigma_f^2.
        variance: f64,
        /// sigma_n^2.
        noise: f64,
    },
    /// A field file is malformed or of another version.
    #[error("field file {path}: {why}")]
    FieldFile {
        /// the file.
        path: String,
        /// what is wrong.
        why: String,
    },
    /// An allocation an argument asks for overflows or exceeds the memory budget.
    #[error(
        "{what} needs {bytes} bytes, over the memory budget of {budget} bytes (raise it with --memory-budget, or ask for less)"
    )]
    MemoryBudget {
        /// what would be allocated.
        what: String,
        /// the bytes it needs (or how it overflows).
        bytes: String,
        /// the budget.
        budget: String,
    },
    /// A long computation was stopped through its cancel flag (e.g. Ctrl-C in Python).
    #[error("{what} was cancelled")]
    Cancelled {
        /// what was stopped.
        what: String,
    },
    /// The allocator refused memory that the budget allowed.
    #[error("out of memory allocating {bytes} bytes for {what}")]
    OutOfMemory {
        /// what was allocated.
        what: String,
        /// how many bytes.
        bytes: usize,
    },
    /// An I/O error, with the file it concerns.
    #[error("{path}: {why}")]
    Io {
        /// the file.
        path: String,
        /// the OS error.
        why: String,
    },
}

/// Short alias.
pub type Result<T> = std::result::Result<T, FifError>;

/// Checks that `value` is finite, naming it otherwise.
pub fn ensure_finite(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FifError::NotFinite {
            what: what.to_string(),
            value,
        })
    }
}
