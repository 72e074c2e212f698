//! The parameters of the RRT* experiment (`experiments/config/rrt.toml`, the single source).

use std::collections::BTreeMap;

use fif_plan::rrt_star::{RrtStarConfig, State};
use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};
use crate::planning::{MapBuildSpec, MapVariant};
use crate::worlds::{WorldSource, build_in, settings_of};

/// A start/goal configuration: body states as `[x, y, z, yaw_deg]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartGoal {
    /// Its name (`top`, `diagonal`, `bottom`).
    pub name: String,
    /// Start state.
    pub start: [f64; 4],
    /// Goal state.
    pub goal: [f64; 4],
}

impl StartGoal {
    /// The start and goal states (yaw in rad).
    pub fn states(&self) -> (State, State) {
        let s = |v: [f64; 4]| State::new(v[0], v[1], v[2], v[3].to_radians());
        (s(self.start), s(self.goal))
    }
}

/// What depends on the scene condition: the geometry the planner flies in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConditionSettings {
    /// Field region, lower corner (m).
    pub region_min: [f64; 3],
    /// Field region, upper corner (m).
    pub region_max: [f64; 3],
    /// Clearance (m) required from the ESDF.
    pub robot_radius: f64,
    /// Lower corner of the sampled positions (m; z is the height band).
    pub bounds_min: [f64; 3],
    /// Upper corner of the sampled positions (m).
    pub bounds_max: [f64; 3],
    /// The start/goal configurations.
    pub configurations: Vec<StartGoal>,
    /// This condition's sampler seeds, in place of the top-level `seeds` (a condition run with
    /// fewer repetitions to fit the time budget says so here).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<u64>>,
}

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Conditions and landmark sets.
    pub worlds: WorldSource,
    /// Map variants (labels of `MapVariant::PAPER`).
    pub maps: Vec<String>,
    /// Seeds of the sampler: one run per seed and (condition, configuration, landmarks, map),
    /// unless the condition names its own.
    pub seeds: Vec<u64>,
    /// Camera centre ahead of the body origin along body x (m; original 0.3).
    pub camera_offset_m: f64,
    /// ESDF voxel size (m) for the planner's clearance checks.
    pub esdf_resolution: f64,
    /// Fraction of the time budget whose vertices are kept in `tree.csv`.
    pub tree_window_fraction: f64,
    /// The camera poses localized along a path (`path_poses.csv`): its vertices and, on an
    /// edge longer than this (m), evenly spaced states at most this far apart.
    pub view_spacing_m: f64,
    /// How the maps are built and thresholded (the region comes from the condition).
    pub build: MapBuildSpec,
    /// RRT* parameters (bounds and seed come from the condition and the case).
    pub rrt: RrtStarConfig,
    /// Per condition.
    pub condition: BTreeMap<String, ConditionSettings>,
}

impl Config {
    /// What serde cannot check.
    pub fn check(&self) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        self.worlds.check(&self.condition)?;
        MapVariant::parse_all(&self.maps).map_err(HarnessError::Experiment)?;
        if self.seeds.is_empty() {
            return bad("seeds must not be empty".into());
        }
        if !(0.0..=1.0).contains(&self.tree_window_fraction) {
            return bad(format!(
                "tree_window_fraction = {}: must be in [0, 1]",
                self.tree_window_fraction
            ));
        }
        if !(self.view_spacing_m.is_finite() && self.view_spacing_m > 0.0) {
            return bad(format!(
                "view_spacing_m = {}: must be > 0",
                self.view_spacing_m
            ));
        }
        if !(self.esdf_resolution.is_finite() && self.esdf_resolution > 0.0) {
            return bad(format!(
                "esdf_resolution = {}: must be > 0",
                self.esdf_resolution
            ));
        }
        for (name, c) in &self.condition {
            if !(c.robot_radius.is_finite() && c.robot_radius >= 0.0) {
                return bad(format!(
                    "condition.{name}.robot_radius = {}: must be >= 0",
                    c.robot_radius
                ));
            }
            if c.configurations.is_empty() {
                return bad(format!("condition.{name}: no configurations"));
            }
            if c.seeds.as_ref().is_some_and(Vec::is_empty) {
                return bad(format!("condition.{name}.seeds must not be empty"));
            }
            self.rrt_for(name, 0)?
                .validate()
                .map_err(|e| HarnessError::Experiment(format!("condition.{name}: {e}")))?;
        }
        Ok(())
    }

    /// The condition's settings.
    pub fn settings(&self, condition: &str) -> Result<&ConditionSettings> {
        settings_of(&self.condition, condition)
    }

    /// The sampler seeds of `condition`: its own, else the top-level ones.
    pub fn seeds_of(&self, condition: &str) -> Result<&[u64]> {
        Ok(self
            .settings(condition)?
            .seeds
            .as_deref()
            .unwrap_or(&self.seeds))
    }

    /// The RRT* parameters of a run in `condition` with `seed`.
    pub fn rrt_for(&self, condition: &str, seed: u64) -> Result<RrtStarConfig> {
        let c = self.settings(condition)?;
        Ok(RrtStarConfig {
            bounds_min: c.bounds_min,
            bounds_max: c.bounds_max,
            seed,
            ..self.rrt.clone()
        })
    }

    /// The build spec of `condition` (its field region).
    pub fn build_for(&self, condition: &str) -> Result<MapBuildSpec> {
        let c = self.settings(condition)?;
        Ok(build_in(&self.build, c.region_min, c.region_max))
    }
}
