//! The timing config (`experiments/config/timing.toml`, quick overlay `timing.quick.toml`).

use serde::{Deserialize, Serialize};

/// Parameters of Table `tb:sim_complexity`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Uniform landmarks in the paper's box.
    pub landmarks: usize,
    /// Their seed.
    pub landmark_seed: u64,
    /// Random query poses.
    pub poses: usize,
    /// Their seed.
    pub pose_seed: u64,
    /// Timed passes over the poses (at least 1).
    pub repetitions: usize,
    /// Maps in the paper's notation.
    pub maps: Vec<String>,
    /// Timed passes of each machine-limit kernel (the best is kept).
    pub limit_passes: usize,
    /// Total size of the triad's three arrays (MB; far above the caches).
    pub triad_mb: f64,
}
