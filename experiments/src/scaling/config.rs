//! The scaling config (`experiments/config/scaling.toml`, quick overlay `scaling.quick.toml`).

use serde::{Deserialize, Serialize};

use crate::MapName;
use crate::harness::{HarnessError, Result};

/// Parameters of the scaling study: the paper's layout (landmarks uniform in the 10 x 10 x 5 m
/// box, the 9 x 9 x 4 m field region) with the landmark count and the lattice density swept.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Landmark counts of the landmark sweep (the sets are nested: each is a prefix of the
    /// largest, drawn once with `landmark_seed`).
    pub landmark_counts: Vec<usize>,
    /// The seed of the landmarks.
    pub landmark_seed: u64,
    /// Lattice subdivisions per metre of the landmark sweep's lattice (2: the paper's 0.5 m,
    /// 3249 points).
    pub landmark_sweep_subdivisions: usize,
    /// Landmarks of the lattice sweep (1000: the paper's).
    pub lattice_landmarks: usize,
    /// Lattice subdivisions per metre of the lattice sweep: resolution `1/k` m over the paper's
    /// region, `(9k + 1)^2 (4k + 1)` points (k = 2: 3249; k = 15: 1.13 million).
    pub lattice_subdivisions: Vec<usize>,
    /// Largest factor storage a build may allocate (MB; a larger field is recorded as refused,
    /// not built).
    pub memory_budget_mb: f64,
    /// Field maps in the paper's notation (the point cloud `PC` is always measured).
    pub maps: Vec<String>,
    /// Random query poses in 0.8x the field range.
    pub poses: usize,
    /// Their seed.
    pub pose_seed: u64,
    /// Poses along the trajectory (a diagonal of the pose box, turning once about the vertical).
    pub trajectory_poses: usize,
    /// Timed passes over each pose set (the median is reported).
    pub repetitions: usize,
    /// Threads of the builds (0: all cores).
    pub build_threads: usize,
    /// Threads of the batched queries (0: all cores; they run in parallel from
    /// `fif_core::batch::PARALLEL_MIN_POSES` poses). One-call-per-pose queries use one thread.
    pub batch_threads: usize,
}

impl Config {
    /// What serde cannot check: every map parses and is a field; sizes are positive.
    pub fn check(&self) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        for m in &self.maps {
            let name: MapName = m.parse().map_err(HarnessError::Experiment)?;
            if name.kind().is_none() {
                return bad(format!(
                    "{m}: `maps` lists fields; the point cloud is always run"
                ));
            }
        }
        if self.landmark_counts.is_empty() || self.landmark_counts.contains(&0) {
            return bad("landmark_counts must be non-empty and positive".into());
        }
        if self.lattice_subdivisions.contains(&0) || self.landmark_sweep_subdivisions == 0 {
            return bad("lattice subdivisions must be positive".into());
        }
        if self.poses == 0 || self.trajectory_poses < 2 || self.repetitions == 0 {
            return bad("poses, repetitions must be >= 1 and trajectory_poses >= 2".into());
        }
        if !(self.memory_budget_mb.is_finite() && self.memory_budget_mb > 0.0) {
            return bad("memory_budget_mb must be finite and > 0".into());
        }
        if self.lattice_landmarks == 0 {
            return bad("lattice_landmarks must be positive".into());
        }
        Ok(())
    }

    /// The memory budget in bytes.
    pub fn budget_bytes(&self) -> usize {
        (self.memory_budget_mb * 1e6) as usize
    }

    /// The most landmarks any case uses.
    pub fn max_landmarks(&self) -> usize {
        self.landmark_counts
            .iter()
            .copied()
            .chain(std::iter::once(self.lattice_landmarks))
            .max()
            .unwrap_or(1)
    }
}
