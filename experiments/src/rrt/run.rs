//! One RRT* run: plan from the configuration's start to its goal with the map's information
//! threshold in the state validity, write the run's files, return its row.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use fif_core::PointCloudMap;
use fif_plan::esdf::Esdf;
use fif_plan::rrt_star::{RrtStarResult, plan};
use fif_plan::{CameraMount, InformationValidity, path_clearance};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::config::{Config, StartGoal};
use super::files;
use crate::harness::{HarnessError, Result};
use crate::layout::{Layout, RunKey};
use crate::planning::{MapVariant, PlanningMap, WarehouseSelector, condition};
use crate::worlds::{WorldMaps, Worlds};

/// The state validity of the experiment (fif-plan's clearance-then-information validity).
pub type Validity<'a> = InformationValidity<'a, PointCloudMap<WarehouseSelector>>;

/// One run's record (a row of `summary.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Scene condition.
    pub condition: String,
    /// Start/goal configuration.
    pub config: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// Sampler seed.
    pub seed: u64,
    /// Whether a path reached the goal (the paper's X where not).
    pub found: bool,
    /// Path cost (inf without a path).
    pub cost: f64,
    /// Path length (m; NaN without a path).
    pub length_m: f64,
    /// Iterations (samples drawn).
    pub iterations: u64,
    /// Planning time (s).
    pub time_s: f64,
    /// Time of the first solution (s; NaN without one).
    pub first_solution_s: f64,
    /// Tree vertices at the end.
    pub vertices: u64,
    /// Tree edges at the end.
    pub edges: u64,
    /// Edges checked for validity.
    pub edges_checked: u64,
    /// Information queries (states that passed the clearance check).
    pub info_queries: u64,
    /// Mean time per information query (us).
    pub info_query_us: f64,
    /// Share of the information queries the threshold refused (NaN for No Info).
    pub info_active_fraction: f64,
    /// The information term never refused a state: the run is a geometry-only plan.
    pub inert: bool,
    /// The threshold `eps_FIM` on the map's scale.
    pub epsilon: f64,
    /// Metric / threshold at the start.
    pub start_info_ratio: f64,
    /// Metric / threshold at the goal.
    pub goal_info_ratio: f64,
    /// Exact clearance of the path (m; NaN without a path).
    pub min_clearance_m: f64,
    /// The map's bytes (0 for No Info; the point cloud's landmarks and view directions).
    pub map_bytes: u64,
    /// The clearance ESDF's bytes.
    pub esdf_bytes: u64,
    /// Whether the landmarks were a stand-in set.
    pub stand_in: bool,
    /// Why planning did not start (e.g. an invalid start), else empty.
    pub note: String,
}

/// What every run shares: the worlds and one ESDF per condition, made on first use.
pub struct Setup {
    /// The worlds.
    pub worlds: Worlds,
    esdfs: BTreeMap<String, OnceLock<std::result::Result<Arc<Esdf>, String>>>,
}

impl Setup {
    /// The set-up of `config` with landmark files from `layout`.
    pub fn new(config: &Config, layout: &Layout) -> Result<Self> {
        let variants = MapVariant::parse_all(&config.maps).map_err(HarnessError::Experiment)?;
        let mut specs = BTreeMap::new();
        let mut esdfs = BTreeMap::new();
        for c in &config.worlds.conditions {
            specs.insert(c.clone(), config.build_for(c)?);
            esdfs.insert(c.clone(), OnceLock::new());
        }
        Ok(Self {
            worlds: Worlds::new(&config.worlds, layout, variants, specs),
            esdfs,
        })
    }

    /// The clearance ESDF of `cond` over its planning band (inflated by the radius).
    pub fn esdf(&self, config: &Config, cond: &str, world: &WorldMaps) -> Result<Arc<Esdf>> {
        let slot = self
            .esdfs
            .get(cond)
            .ok_or_else(|| HarnessError::Experiment(format!("no condition '{cond}'")))?;
        slot.get_or_init(|| {
            let c = config.settings(cond).map_err(|e| e.to_string())?;
            let r = c.robot_radius + config.esdf_resolution;
            let (lo, hi) = (c.bounds_min, c.bounds_max);
            let emin = [lo[0] - r, lo[1] - r, lo[2] - r];
            let emax = [hi[0] + r, hi[1] + r, hi[2] + r];
            Esdf::from_scene(
                &world.world.scene,
                emin,
                emax,
                config.esdf_resolution,
                c.robot_radius + 1.0,
            )
            .map(Arc::new)
            .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(HarnessError::Experiment)
    }
}

/// The camera mount of the experiment.
pub fn mount(config: &Config) -> CameraMount {
    CameraMount {
        t_bc: Vector3::new(config.camera_offset_m, 0.0, 0.0),
        ..CameraMount::default()
    }
}

/// The start/goal configuration of `key`.
pub fn start_goal<'a>(config: &'a Config, key: &RunKey) -> Result<&'a StartGoal> {
    config
        .settings(&key.condition)?
        .configurations
        .iter()
        .find(|c| c.name == key.config)
        .ok_or_else(|| HarnessError::Experiment(format!("no configuration '{}'", key.config)))
}

/// Runs the case `key` and writes its folder under `layout`.
pub fn run(key: &RunKey, config: &Config, setup: &Setup, layout: &Layout) -> Result<Vec<Row>> {
    condition(&key.condition).map_err(HarnessError::Experiment)?;
    let wm = setup.worlds.get(&key.condition, &key.landmarks)?;
    let esdf = setup.esdf(config, &key.condition, &wm)?;
    let map = wm.map(&key.map)?;
    let settings = config.settings(&key.condition)?;
    let sg = start_goal(config, key)?;
    let rrt = config.rrt_for(&key.condition, key.seed.unwrap_or(0))?;
    let validity = Validity::new(&esdf, settings.robot_radius, &map.objective, mount(config));
    let (start, goal) = sg.states();
    let (start, goal) = (
        validity.localizable_yaw(start),
        validity.localizable_yaw(goal),
    );
    let window_s = config.tree_window_fraction * rrt.time_budget_s.unwrap_or(f64::INFINITY);
    let dir = layout.run_dir(key);
    let (result, note) = match plan(&rrt, &validity, start, goal) {
        Ok(r) => (r, String::new()),
        // An invalid start (e.g. not localizable for this map) is a result, not a failure of
        // the experiment.
        Err(e) => (no_plan(), e.to_string()),
    };
    files::write(&dir, &result, &validity, window_s, config.view_spacing_m)
        .map_err(HarnessError::Experiment)?;
    let mut row = record(key, &result, &validity, &wm, map, &esdf, sg);
    row.note = note;
    // No Info has no information term: its refused share is NaN in the table, "-" here.
    let refused = if row.info_active_fraction.is_nan() {
        "-".to_string()
    } else {
        format!("{:.1} %", 100.0 * row.info_active_fraction)
    };
    println!(
        "{}: found {} cost {:.2} vertices {} in {:.1} s, information refused {refused} of states",
        key.id(),
        row.found,
        row.cost,
        row.vertices,
        row.time_s,
    );
    Ok(vec![row])
}

/// The row of a finished run.
fn record(
    key: &RunKey,
    result: &RrtStarResult,
    validity: &Validity<'_>,
    wm: &WorldMaps,
    map: &PlanningMap,
    esdf: &Esdf,
    sg: &StartGoal,
) -> Row {
    let path = result.path.clone().unwrap_or_default();
    let length: f64 = path
        .windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum();
    // Exact clearance of the final path (analytic signed distance, every 5 cm).
    let min_clear = path_clearance(&path, 0.05, |p| wm.world.scene.signed_distance(p));
    let (n_info, info_us) = validity.info_queries();
    let active = match key.map {
        MapVariant::NoInfo => f64::NAN,
        _ => validity.info_active_fraction(),
    };
    let (start, goal) = sg.states();
    Row {
        condition: key.condition.clone(),
        config: key.config.clone(),
        landmarks: key.landmarks.clone(),
        map: key.map.label(),
        seed: key.seed.unwrap_or(0),
        found: result.path.is_some(),
        cost: result.cost,
        length_m: if path.is_empty() { f64::NAN } else { length },
        iterations: result.iterations,
        time_s: result.elapsed_s,
        first_solution_s: result.first_solution.map_or(f64::NAN, |f| f.1),
        vertices: result.tree.len() as u64,
        edges: result.tree.edge_count() as u64,
        edges_checked: result.history.last().map_or(0, |r| r.edges_checked),
        info_queries: n_info,
        info_query_us: info_us,
        info_active_fraction: active,
        inert: active == 0.0,
        epsilon: map.objective.epsilon,
        start_info_ratio: validity.info_ratio(&start),
        goal_info_ratio: validity.info_ratio(&goal),
        min_clearance_m: if path.is_empty() { f64::NAN } else { min_clear },
        map_bytes: map.bytes as u64,
        esdf_bytes: esdf.memory_bytes() as u64,
        stand_in: wm.world.stand_in,
        note: String::new(),
    }
}

/// The result of a run that could not start.
fn no_plan() -> RrtStarResult {
    RrtStarResult {
        path: None,
        cost: f64::INFINITY,
        iterations: 0,
        elapsed_s: 0.0,
        first_solution: None,
        validity_queries: 0,
        tree: Default::default(),
        history: Vec::new(),
    }
}
