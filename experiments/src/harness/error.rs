//! The harness's error type: every failure names the file, the case or the argument concerned.

/// What can go wrong in a harness run.
#[derive(Debug)]
pub enum HarnessError {
    /// A command-line argument is malformed (`--shard 3/2`, an unknown `--only` case).
    Usage(String),
    /// A config file (or its quick overlay) cannot be read or does not fit the config type.
    Config {
        /// The file.
        path: String,
        /// Why.
        why: String,
    },
    /// File system.
    Io {
        /// The file or folder.
        path: String,
        /// The OS message.
        why: String,
    },
    /// A row type is not a flat record, or rows disagree on their fields.
    Table(String),
    /// The experiment itself failed (in `cases`, `run` or while writing its outputs).
    Experiment(String),
    /// One case failed.
    Case {
        /// The case's id.
        case: String,
        /// The experiment's message.
        why: String,
    },
}

impl std::fmt::Display for HarnessError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Usage(why) => write!(f, "usage: {why}"),
            Self::Config { path, why } => write!(f, "{path}: {why}"),
            Self::Io { path, why } => write!(f, "{path}: {why}"),
            Self::Table(why) => write!(f, "table: {why}"),
            Self::Experiment(why) => write!(f, "{why}"),
            Self::Case { case, why } => write!(f, "case {case}: {why}"),
        }
    }
}

impl std::error::Error for HarnessError {}

impl From<String> for HarnessError {
    fn from(why: String) -> Self {
        Self::Experiment(why)
    }
}

impl From<&str> for HarnessError {
    fn from(why: &str) -> Self {
        Self::Experiment(why.to_string())
    }
}

impl From<fif_report::ReportError> for HarnessError {
    fn from(e: fif_report::ReportError) -> Self {
        Self::Experiment(e.to_string())
    }
}

impl From<fif_core::FifError> for HarnessError {
    fn from(e: fif_core::FifError) -> Self {
        Self::Experiment(e.to_string())
    }
}

/// Short alias.
pub type Result<T> = std::result::Result<T, HarnessError>;

/// An I/O error on `path`.
pub(crate) fn io_error(path: &std::path::Path, e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Io {
        path: path.display().to_string(),
        why: e.to_string(),
    }
}
