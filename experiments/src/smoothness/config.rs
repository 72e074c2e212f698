//! The smoothness config (`experiments/config/smoothness.toml`, quick overlay
//! `smoothness.quick.toml`).

use fif_core::Metric;
use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};

/// Parameters of Fig. `cont_motion_info`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Uniform landmarks in the paper's box.
    pub landmarks: usize,
    /// Their seed.
    pub landmark_seed: u64,
    /// Rotation step (deg).
    pub rotation_step_deg: f64,
    /// Poses of the rotation.
    pub rotation_poses: usize,
    /// Poses of the translation.
    pub translation_poses: usize,
    /// Maps in the paper's notation (`PC` is the exact point cloud).
    pub maps: Vec<String>,
    /// Metrics (`det`, `mineig`, `trace`).
    pub metrics: Vec<String>,
}

impl Config {
    /// The metrics, parsed.
    pub fn metrics(&self) -> Result<Vec<Metric>> {
        self.metrics
            .iter()
            .map(|m| {
                m.parse::<Metric>()
                    .map_err(|e| HarnessError::Experiment(e.to_string()))
            })
            .collect()
    }

    /// Every map and metric must parse.
    pub fn check(&self) -> Result<()> {
        self.metrics()?;
        for m in &self.maps {
            m.parse::<crate::MapName>()?;
        }
        Ok(())
    }
}
