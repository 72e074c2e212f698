//! One trajectory optimisation: the configuration's problem with the map's information potential
//! (eq. `info_pot_cost`), its files (`traj_poses.csv`: CAMERA poses every `output_dt`, for
//! rendering and COLMAP localization; `body` and `initial_body`: t, x, y, z, yaw, the metric
//! over its threshold, the clearance; `iterations`: the solver's log) and its row.

use std::collections::BTreeMap;
use std::path::Path;

use fif_plan::CameraMount;
use fif_plan::trajopt::{InfoTerm, TrajOptResult, TrajectorySample, optimize_trajectory};
use fif_report::Table;
use fif_report::table::Values;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::config::{Config, StartGoal};
use super::pairs::random_pairs;
use crate::harness::{HarnessError, Result};
use crate::layout::{Layout, RunKey};
use crate::planning::{MapVariant, PlanningMap, condition};
use crate::worlds::{WorldMaps, Worlds};

/// One run's record (a row of `summary.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Scene condition.
    pub condition: String,
    /// Start/goal configuration.
    pub config: String,
    /// `paper` (one of the paper's four settings) or `random` (a seeded pair).
    pub kind: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// L-BFGS iterations.
    pub iterations: u64,
    /// Cost evaluations.
    pub evaluations: u64,
    /// Optimisation time (s).
    pub time_s: f64,
    /// Per iteration (ms).
    pub time_per_iteration_ms: f64,
    /// Per cost evaluation (ms).
    pub time_per_evaluation_ms: f64,
    /// Why the solver stopped.
    pub termination: String,
    /// Initial total cost.
    pub initial_total: f64,
    /// Initial collision cost.
    pub initial_collision: f64,
    /// Initial information cost.
    pub initial_information: f64,
    /// Final total cost.
    pub total: f64,
    /// Final position dynamics cost.
    pub position_dynamics: f64,
    /// Final yaw dynamics cost.
    pub yaw_dynamics: f64,
    /// Final collision cost.
    pub collision: f64,
    /// Final information cost.
    pub information: f64,
    /// The information term was zero before and after: the run is the geometry-only one.
    pub inert: bool,
    /// The threshold on the map's scale.
    pub epsilon: f64,
    /// Trajectory length (m).
    pub length_m: f64,
    /// Exact clearance (m).
    pub min_clearance_m: f64,
    /// Share of the `output_dt` samples whose metric reaches its threshold (NaN for No Info).
    pub above_threshold: f64,
    /// Whether the landmarks were a stand-in set.
    pub stand_in: bool,
}

/// What every run shares: the worlds (made on first use).
pub struct Setup {
    /// The worlds.
    pub worlds: Worlds,
}

impl Setup {
    /// The set-up of `config` with landmark files from `layout`.
    pub fn new(config: &Config, layout: &Layout) -> Result<Self> {
        let variants = MapVariant::parse_all(&config.maps).map_err(HarnessError::Experiment)?;
        let mut specs = BTreeMap::new();
        for c in &config.worlds.conditions {
            specs.insert(c.clone(), config.build_for(c)?);
        }
        Ok(Self {
            worlds: Worlds::new(&config.worlds, layout, variants, specs),
        })
    }
}

/// The configurations of `cond`: the paper's four, then the random pairs.
pub fn configurations(config: &Config, cond: &str) -> Result<Vec<StartGoal>> {
    let s = config.settings(cond)?;
    let scene = fif_scene::Scene::warehouse_with(
        config.worlds.scene_seed,
        condition(cond).map_err(HarnessError::Experiment)?,
    );
    let lo = [s.region_min[0] + 1.0, s.region_min[1] + 1.0];
    let hi = [s.region_max[0] - 1.0, s.region_max[1] - 1.0];
    let mut all = s.configurations.clone();
    all.extend(random_pairs(&scene, &s.random_pairs, lo, hi));
    Ok(all)
}

/// The camera mount of the experiment.
pub fn mount(config: &Config) -> CameraMount {
    CameraMount {
        t_bc: Vector3::new(config.camera_offset_m, 0.0, 0.0),
        ..CameraMount::default()
    }
}

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// Runs the case `key` and writes its folder under `layout`.
pub fn run(key: &RunKey, config: &Config, setup: &Setup, layout: &Layout) -> Result<Vec<Row>> {
    let wm = setup.worlds.get(&key.condition, &key.landmarks)?;
    let map = wm.map(&key.map)?;
    let sg = configurations(config, &key.condition)?
        .into_iter()
        .find(|c| c.name == key.config)
        .ok_or_else(|| err(format!("no configuration '{}'", key.config)))?;
    let mut params = config.optimizer;
    if matches!(map.variant, MapVariant::PointCloud(_)) {
        params.lbfgs.max_time_s = config.point_cloud_time_limit_s;
    }
    let metric = |p: &fif_core::Pose| map.objective.value_with_gradient(p);
    let info = match map.variant {
        MapVariant::NoInfo => None,
        _ => Some(InfoTerm::new(map.objective.epsilon, &metric).map_err(err)?),
    };
    let m = mount(config);
    let r = optimize_trajectory(&sg.problem(), &params, m, &wm.world.scene, info)
        .map_err(|e| err(format!("{}: {e}", key.id())))?;
    let dir = layout.run_dir(key);
    let above = write_files(&dir, config, &r, m, map, &wm)?;
    let row = record(key, &sg, &r, map, &wm, above);
    println!(
        "{}: {} iterations ({}) in {:.2} s, information {:.3e} -> {:.3e}{}",
        key.id(),
        row.iterations,
        row.termination,
        row.time_s,
        row.initial_information,
        row.information,
        if row.inert { " (inert)" } else { "" }
    );
    Ok(vec![row])
}

fn write_files(
    dir: &Path,
    config: &Config,
    r: &TrajOptResult,
    m: CameraMount,
    map: &PlanningMap,
    wm: &WorldMaps,
) -> Result<f64> {
    std::fs::create_dir_all(dir).map_err(|e| err(format!("{}: {e}", dir.display())))?;
    let g = config.optimizer.gravity;
    let samples = r.trajectory.samples(config.output_dt, &m, g).map_err(err)?;
    let poses: Vec<fif_core::Pose> = samples.iter().map(|s| s.camera).collect();
    fif_sim::files::write_poses(&dir.join(crate::layout::TRAJ_POSES), &poses).map_err(err)?;
    let above = write_body(dir, "body", &samples, map, wm)?;
    let initial = r.initial.samples(config.output_dt, &m, g).map_err(err)?;
    write_body(dir, "initial_body", &initial, map, wm)?;
    let log = &r.log;
    let u = |f: &dyn Fn(usize) -> u64| Values::U64((0..log.len()).map(f).collect());
    let x = |f: &dyn Fn(usize) -> f64| Values::F64((0..log.len()).map(f).collect());
    Table::new(vec![
        ("iteration", u(&|i| log[i].iteration as u64)),
        ("cost", x(&|i| log[i].cost)),
        ("gradient_norm", x(&|i| log[i].gradient_norm)),
        ("step", x(&|i| log[i].step)),
        ("step_norm", x(&|i| log[i].step_norm)),
        ("evaluations", u(&|i| log[i].evaluations as u64)),
        ("elapsed_s", x(&|i| log[i].elapsed_s)),
    ])
    .map_err(err)?
    .write(dir, "iterations")
    .map_err(err)?;
    Ok(above)
}

/// Body samples with the metric ratio and the clearance; returns the share at or above the
/// threshold (NaN for No Info).
fn write_body(
    dir: &Path,
    stem: &str,
    samples: &[TrajectorySample],
    map: &PlanningMap,
    wm: &WorldMaps,
) -> Result<f64> {
    let eps = map.objective.epsilon;
    let ratio: Vec<f64> = samples
        .iter()
        .map(|s| match eps > 0.0 {
            true => map.objective.value(&s.camera).map_or(f64::NAN, |v| v / eps),
            false => f64::NAN,
        })
        .collect();
    let col = |f: &dyn Fn(&TrajectorySample) -> f64| Values::F64(samples.iter().map(f).collect());
    Table::new(vec![
        ("t", col(&|s| s.t)),
        ("x", col(&|s| s.position.x)),
        ("y", col(&|s| s.position.y)),
        ("z", col(&|s| s.position.z)),
        ("yaw", col(&|s| s.yaw)),
        ("info_over_threshold", Values::F64(ratio.clone())),
        (
            "clearance_m",
            col(&|s| wm.world.scene.signed_distance(&s.position)),
        ),
    ])
    .map_err(err)?
    .write(dir, stem)
    .map_err(err)?;
    let n = ratio.iter().filter(|r| **r >= 1.0).count();
    Ok(match eps > 0.0 {
        true => n as f64 / samples.len().max(1) as f64,
        false => f64::NAN,
    })
}

fn record(
    key: &RunKey,
    sg: &StartGoal,
    r: &TrajOptResult,
    map: &PlanningMap,
    wm: &WorldMaps,
    above: f64,
) -> Row {
    let c = r.final_cost;
    let has_info = !matches!(key.map, MapVariant::NoInfo);
    Row {
        condition: key.condition.clone(),
        config: key.config.clone(),
        kind: if sg.name.starts_with("random-") {
            "random"
        } else {
            "paper"
        }
        .into(),
        landmarks: key.landmarks.clone(),
        map: key.map.label(),
        iterations: r.iterations as u64,
        evaluations: r.evaluations as u64,
        time_s: r.time_s,
        time_per_iteration_ms: 1e3 * r.time_s / r.iterations.max(1) as f64,
        time_per_evaluation_ms: 1e3 * r.time_s / r.evaluations.max(1) as f64,
        termination: r.termination.name().into(),
        initial_total: r.initial_cost.total,
        initial_collision: r.initial_cost.collision,
        initial_information: r.initial_cost.information,
        total: c.total,
        position_dynamics: c.position_dynamics,
        yaw_dynamics: c.yaw_dynamics,
        collision: c.collision,
        information: c.information,
        inert: has_info && r.initial_cost.information == 0.0 && c.information == 0.0,
        epsilon: map.objective.epsilon,
        length_m: r.trajectory.length(1000),
        min_clearance_m: r.trajectory.min_clearance(&wm.world.scene, 0.02),
        above_threshold: above,
        stand_in: wm.world.stand_in,
    }
}
