//! The incremental config (`experiments/config/incremental.toml`, quick overlay
//! `incremental.quick.toml`).

use fif_scene::Condition;
use serde::{Deserialize, Serialize};

use crate::MapName;
use crate::harness::{HarnessError, Result};

/// The lane centres (`y`, m) the exploration flies in each scene condition.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lanes {
    /// The dense warehouse's aisles and open-area rows.
    pub dense: Vec<f64>,
    /// The paper-like warehouse's lanes.
    #[serde(rename = "paper-like")]
    pub paper_like: Vec<f64>,
}

/// Parameters of the exploration replay (Sec. VI-C, `subsec:inc_update`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Seed of the warehouse.
    pub scene_seed: u64,
    /// Scene conditions, one case each (`dense`, `paper-like`).
    pub conditions: Vec<String>,
    /// Lanes per condition.
    pub lanes: Lanes,
    /// The lanes run between these `x` (m).
    pub x_range: [f64; 2],
    /// Mean flight height (m).
    pub height: f64,
    /// Spacing of the path's poses (m).
    pub step: f64,
    /// Seed of the path's wobble.
    pub path_seed: u64,
    /// Replay only the first this many poses (0: all).
    pub max_steps: usize,
    /// Candidate landmarks on textured surfaces per condition.
    pub landmarks: usize,
    /// Their seed.
    pub landmark_seed: u64,
    /// A landmark is observed from this distance range (m), in the image, unoccluded.
    pub observe_distance: [f64; 2],
    /// The field model in the paper's notation (an information field: `G-I-70`, `Q-I-0.5`).
    pub map: String,
    /// Lattice spacing (m).
    pub resolution: f64,
    /// Lattice offset (m): points at `origin + resolution * g`.
    pub origin: [f64; 3],
    /// Points per block side.
    pub block_size: usize,
    /// Blocks within this distance of the camera are allocated (m).
    pub allocation_radius: f64,
    /// Only blocks whose points reach into this height band are allocated (m).
    pub height_band: [f64; 2],
    /// The field's landmark selection: view cone half-angle about the landmark's view direction.
    pub view_cone_deg: f64,
    /// ... and admitted distances (m).
    pub distance: [f64; 2],
    /// Headings tried for the best-yaw metric.
    pub yaws: usize,
    /// Future poses at which the metric is recorded each step.
    pub lookahead: usize,
    /// Every this many steps (and at the last) the field is rebuilt from scratch, timed and compared.
    pub rebuild_every: usize,
    /// Every this many steps (and at the last) the top-view grid is recorded (a GIF frame).
    pub frame_every: usize,
    /// Moments of the top-view sequence, as fractions of the replay (snapped to frames).
    pub moments: Vec<f64>,
}

impl Config {
    /// The conditions, parsed.
    pub fn conditions(&self) -> Result<Vec<Condition>> {
        self.conditions
            .iter()
            .map(|c| {
                Condition::parse(c).ok_or_else(|| {
                    HarnessError::Experiment(format!(
                        "condition '{c}': expected dense or paper-like"
                    ))
                })
            })
            .collect()
    }

    /// The lanes of `condition`.
    pub fn lanes_of(&self, condition: Condition) -> &[f64] {
        match condition {
            Condition::Dense => &self.lanes.dense,
            Condition::PaperLike => &self.lanes.paper_like,
        }
    }

    /// What serde cannot check: names parse, the map is an information field, ranges are sane.
    pub fn check(&self) -> Result<()> {
        self.conditions()?;
        let name: MapName = self.map.parse().map_err(HarnessError::Experiment)?;
        if name.kind() != Some(fif_core::FactorKind::Information) {
            return Err(format!(
                "{}: the log det needs an information field (V-I-x)",
                self.map
            )
            .into());
        }
        let positive = [
            self.step,
            self.resolution,
            self.allocation_radius,
            self.height,
        ];
        if positive.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err("step, resolution, allocation_radius and height must be > 0".into());
        }
        if self.yaws == 0 || self.rebuild_every == 0 || self.frame_every == 0 {
            return Err("yaws, rebuild_every and frame_every must be >= 1".into());
        }
        if self.moments.iter().any(|m| !(0.0..=1.0).contains(m)) {
            return Err("moments are fractions in [0, 1]".into());
        }
        Ok(())
    }
}
