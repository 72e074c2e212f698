//! The parameters of the precision experiment (`experiments/config/precision.toml`).

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};

/// How a field is computed and stored.
pub const PRECISIONS: [&str; 3] = ["f64", "f32-storage", "f32"];

/// The planning part: which planners' configs, world and maps.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanningPart {
    /// The RRT* config (world, field spec, threshold, bounds, robot radius, camera mount).
    pub rrt_config: PathBuf,
    /// The trajectory-optimisation config (its threshold, optimiser and the paper's settings).
    pub trajopt_config: PathBuf,
    /// The scene condition.
    pub condition: String,
    /// The landmark set.
    pub landmark_set: String,
    /// Field variants compared (labels of `MapVariant::PAPER`; not No Info or the point cloud).
    pub variants: Vec<String>,
    /// Uniform states drawn for the RRT* validity comparison.
    pub states: usize,
    /// Their seed.
    pub state_seed: u64,
}

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Fields in the paper's notation (`G-I-70`, `Q-T-0.5`).
    pub maps: Vec<String>,
    /// Of [`PRECISIONS`]; `f64` (the reference) must be among them.
    pub precisions: Vec<String>,
    /// Landmarks of the paper's setting.
    pub landmarks: usize,
    /// Their seed.
    pub landmark_seed: u64,
    /// Random poses (errors and query times).
    pub poses: usize,
    /// Their seed.
    pub pose_seed: u64,
    /// Builds per case (the median is reported).
    pub build_repetitions: usize,
    /// Timed passes over the poses per query kind.
    pub repetitions: usize,
    /// Threads of the timed builds.
    pub build_threads: usize,
    /// The planning part.
    pub planning: PlanningPart,
}

impl Config {
    /// What serde cannot check.
    pub fn check(&self) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        if let Some(p) = self
            .precisions
            .iter()
            .find(|p| !PRECISIONS.contains(&p.as_str()))
        {
            return bad(format!("precisions: '{p}' is not one of {PRECISIONS:?}"));
        }
        if !self.precisions.iter().any(|p| p == "f64") {
            return bad("precisions must hold f64 (the reference)".into());
        }
        for m in &self.maps {
            let name: crate::MapName = m.parse().map_err(HarnessError::Experiment)?;
            if name.kind().is_none() {
                return bad(format!("maps: '{m}' is not a field"));
            }
        }
        if self.poses == 0 || self.build_repetitions == 0 || self.repetitions == 0 {
            return bad("poses, build_repetitions and repetitions must be > 0".into());
        }
        if self.build_threads == 0 {
            return bad("build_threads must be > 0 (per-core build times)".into());
        }
        for v in &self.planning.variants {
            let m = crate::planning::MapVariant::parse(v).map_err(HarnessError::Experiment)?;
            if !matches!(
                m,
                crate::planning::MapVariant::Gp(_) | crate::planning::MapVariant::Quad { .. }
            ) {
                return bad(format!("planning.variants: '{v}' is not a field variant"));
            }
        }
        if self.planning.states == 0 {
            return bad("planning.states must be > 0".into());
        }
        Ok(())
    }
}
