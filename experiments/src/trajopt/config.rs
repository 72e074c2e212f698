//! The parameters of the trajectory optimisation (`experiments/config/trajopt.toml`).

use std::collections::BTreeMap;

use fif_plan::trajopt::{FlatState, TrajOptParams, TrajProblem};
use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};
use crate::planning::{MapBuildSpec, MapVariant};
use crate::worlds::{WorldSource, build_in, settings_of};

/// A start/goal configuration: rest states `[x, y, z, yaw_deg]`, optional joint positions for
/// the initial guess.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartGoal {
    /// Its name (`top`, `middle`, `bottom`, `side`, `random-<k>`).
    pub name: String,
    /// Start state.
    pub start: [f64; 4],
    /// Goal state.
    pub goal: [f64; 4],
    /// Joint positions of the initial guess.
    #[serde(default)]
    pub via: Vec<[f64; 3]>,
}

impl StartGoal {
    /// The optimisation problem.
    pub fn problem(&self) -> TrajProblem {
        let s = |v: [f64; 4]| FlatState {
            position: [v[0], v[1], v[2]],
            yaw: v[3].to_radians(),
        };
        TrajProblem {
            start: s(self.start),
            goal: s(self.goal),
            via: self.via.clone(),
        }
    }
}

/// Seeded random start/goal pairs in free space (issue 16: the paper's four settings alone give
/// four trajectories per variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomPairs {
    /// How many.
    pub count: usize,
    /// Seed of the sampler.
    pub seed: u64,
    /// Straight-line distance between start and goal (m).
    pub length_m: [f64; 2],
    /// Height band of both ends (m).
    pub z: [f64; 2],
    /// Smallest clearance of both ends from every obstacle (m).
    pub clearance_m: f64,
}

/// What depends on the scene condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionSettings {
    /// Field region, lower corner (m).
    pub region_min: [f64; 3],
    /// Field region, upper corner (m).
    pub region_max: [f64; 3],
    /// The paper's four settings placed in this warehouse.
    pub configurations: Vec<StartGoal>,
    /// The random pairs.
    pub random_pairs: RandomPairs,
}

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Conditions and landmark sets.
    pub worlds: WorldSource,
    /// Map variants (labels of `MapVariant::PAPER`).
    pub maps: Vec<String>,
    /// Camera centre ahead of the body origin along body x (m; original 0.3).
    pub camera_offset_m: f64,
    /// Wall-time cap per point-cloud run (s; none: uncapped like the original).
    pub point_cloud_time_limit_s: Option<f64>,
    /// Interval of the written camera poses and body samples (s).
    pub output_dt: f64,
    /// How the maps are built and thresholded (threshold: 200 landmarks at 0.3-1.0 m; the region
    /// comes from the condition).
    pub build: MapBuildSpec,
    /// Optimisation parameters (segments, duration, weights, potentials, solver).
    pub optimizer: TrajOptParams,
    /// Per condition.
    pub condition: BTreeMap<String, ConditionSettings>,
}

impl Config {
    /// What serde cannot check.
    pub fn check(&self) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        self.worlds.check(&self.condition)?;
        MapVariant::parse_all(&self.maps).map_err(HarnessError::Experiment)?;
        self.optimizer
            .validate()
            .map_err(|e| HarnessError::Experiment(e.to_string()))?;
        if !(self.output_dt.is_finite() && self.output_dt > 0.0) {
            return bad(format!("output_dt = {}: must be > 0", self.output_dt));
        }
        if !self.camera_offset_m.is_finite() {
            return bad(format!(
                "camera_offset_m = {}: must be finite",
                self.camera_offset_m
            ));
        }
        for (name, c) in &self.condition {
            let r = &c.random_pairs;
            if !(r.length_m[0] > 0.0 && r.length_m[0] <= r.length_m[1] && r.z[0] <= r.z[1]) {
                return bad(format!(
                    "condition.{name}.random_pairs: length_m {:?} / z {:?} are not ranges",
                    r.length_m, r.z
                ));
            }
        }
        Ok(())
    }

    /// The condition's settings.
    pub fn settings(&self, condition: &str) -> Result<&ConditionSettings> {
        settings_of(&self.condition, condition)
    }

    /// The build spec of `condition` (its field region).
    pub fn build_for(&self, condition: &str) -> Result<MapBuildSpec> {
        let c = self.settings(condition)?;
        Ok(build_in(&self.build, c.region_min, c.region_max))
    }
}
