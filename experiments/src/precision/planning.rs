//! The planning decisions of f32 maps (f32 GEMM, f32 storage) against the f64 maps the planners
//! use, in one warehouse world: RRT*'s information validity (`metric >= eps_FIM` at a camera
//! pose) over uniform collision-free states, and the trajectory optimisation of the paper's
//! settings run with either map.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use fif_core::field::{BuildOptions, FactorScalar};
use fif_core::{Field, GemmPrecision, Lattice, Metric};
use fif_plan::objective::{InformationObjective, ObjectiveMap};
use fif_plan::trajopt::{InfoTerm, optimize_trajectory};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};

use super::Row;
use super::sim::median_max;
use crate::harness::config::{self, resolve};
use crate::harness::{HarnessError, Result};
use crate::layout::Layout;
use crate::planning::{
    LatticeSelection, MapBuildSpec, MapVariant, Objective, PlanningMap, WarehouseSelector,
    factor_kind, variant_model,
};
use crate::worlds::Worlds;
use crate::{rrt, trajopt};

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// What the planning cases share: both planners' configs and worlds, and the lattice selection
/// of the f32 builds (computed on first use).
pub struct PlanSetup {
    part: super::config::PlanningPart,
    rrt: rrt::Config,
    trajopt: trajopt::Config,
    rrt_worlds: Worlds,
    trajopt_worlds: Worlds,
    spec: MapBuildSpec,
    selection: OnceLock<std::result::Result<(Lattice, LatticeSelection), String>>,
}

impl PlanSetup {
    /// Loads the planners' configs (with their quick overlays in a quick run).
    pub fn new(config: &super::Config, layout: &Layout, quick: bool) -> Result<Self> {
        let part = config.planning.clone();
        let rrt: rrt::Config = config::load(&resolve(&part.rrt_config), quick, &[])?.config;
        let trajopt: trajopt::Config =
            config::load(&resolve(&part.trajopt_config), quick, &[])?.config;
        rrt.check()?;
        trajopt.check()?;
        let variants = part
            .variants
            .iter()
            .map(|v| MapVariant::parse(v).map_err(err))
            .collect::<Result<Vec<_>>>()?;
        let cond = part.condition.clone();
        let one = |source: &crate::worlds::WorldSource, spec: MapBuildSpec| {
            let mut source = source.clone();
            source.conditions = vec![cond.clone()];
            source.landmark_sets = vec![part.landmark_set.clone()];
            Worlds::new(
                &source,
                layout,
                variants.clone(),
                BTreeMap::from([(cond.clone(), spec)]),
            )
        };
        let spec = rrt.build_for(&cond)?;
        let tspec = trajopt.build_for(&cond)?;
        let same = |a: &MapBuildSpec, b: &MapBuildSpec| {
            (
                a.region_min,
                a.region_max,
                a.resolution,
                a.gp_samples,
                a.view_cone_deg,
                a.distance,
            ) == (
                b.region_min,
                b.region_max,
                b.resolution,
                b.gp_samples,
                b.view_cone_deg,
                b.distance,
            )
        };
        if !same(&spec, &tspec) {
            return Err(err(format!(
                "the RRT* and trajectory-optimisation fields of '{cond}' differ (region, \
                 resolution or selection): one f32 field cannot stand for both"
            )));
        }
        Ok(Self {
            rrt_worlds: one(&rrt.worlds, spec.clone()),
            trajopt_worlds: one(&trajopt.worlds, tspec),
            part,
            rrt,
            trajopt,
            spec,
            selection: OnceLock::new(),
        })
    }

    /// The files the planning rows depend on besides this config: the planners' configs and
    /// the landmark set.
    pub fn inputs(config: &super::Config, layout: &Layout) -> Vec<PathBuf> {
        let p = &config.planning;
        vec![
            resolve(&p.rrt_config),
            resolve(&p.trajopt_config),
            layout.landmark_set(&p.condition, &p.landmark_set),
        ]
    }
}

/// The planners' lattice and the landmarks each of its points admits (computed once).
fn selection<'a>(
    s: &'a PlanSetup,
    world: &crate::planning::PlanningWorld,
) -> Result<&'a (Lattice, LatticeSelection)> {
    let spec = &s.spec;
    s.selection
        .get_or_init(|| {
            let lattice = Lattice::new(spec.region_min, spec.region_max, spec.resolution)
                .map_err(|e| e.to_string())?;
            let selector = WarehouseSelector::new(world, spec);
            Ok((
                lattice,
                LatticeSelection::compute(&lattice, &world.landmarks, selector),
            ))
        })
        .as_ref()
        .map_err(err)
}

/// The field of `variant` in `S` with `gemm` over the planners' lattice and selection.
fn build<S: FactorScalar>(
    variant: &MapVariant,
    s: &PlanSetup,
    world: &crate::planning::PlanningWorld,
    gemm: GemmPrecision,
) -> Result<Field<S>> {
    let spec = &s.spec;
    let (lattice, selection) = selection(s, world)?;
    let model = variant_model(variant, spec)
        .map_err(err)?
        .ok_or_else(|| err(format!("{}: not a field", variant.label())))?;
    let kind = factor_kind(variant.metric().unwrap_or(Metric::Det));
    let options = BuildOptions {
        gemm,
        ..BuildOptions::default()
    };
    Ok(Field::<S>::build(
        model,
        kind,
        *lattice,
        &world.landmarks,
        selection,
        options,
    )?)
}

/// `map`'s objective with the f32 field in place of its own.
fn with_f32(map: &PlanningMap, field: Field<f32>) -> Objective {
    InformationObjective::new(
        ObjectiveMap::FieldF32(Box::new(field)),
        map.variant.metric(),
        map.objective.epsilon,
    )
}

/// The rows of `variant` in `precision` (`f32-storage` or `f32`): one for the RRT* validity,
/// one per trajectory setting.
pub fn run(variant_label: &str, precision: &str, s: &PlanSetup) -> Result<Vec<Row>> {
    let variant = MapVariant::parse(variant_label).map_err(err)?;
    let (cond, lm) = (&s.part.condition, &s.part.landmark_set);
    let rwm = s.rrt_worlds.get(cond, lm)?;
    let m64 = rwm.map(&variant)?;
    let gemm = match precision {
        "f32" => GemmPrecision::F32,
        _ => GemmPrecision::F64,
    };
    // The selection is shared by every build: not part of the timed one.
    selection(s, &rwm.world)?;
    let t = std::time::Instant::now();
    let field = build::<f32>(&variant, s, &rwm.world, gemm)?;
    let build_s = t.elapsed().as_secs_f64();
    let bytes = field.factor_bytes() as f64;
    let o32 = with_f32(m64, field.clone());
    let mut rows = vec![validity(&variant, precision, s, &rwm.world, m64, &o32)?];
    rows[0].build_s = build_s;
    rows[0].bytes = bytes;
    rows[0].reference_bytes = m64.bytes as f64;
    let twm = s.trajopt_worlds.get(cond, lm)?;
    let t64 = twm.map(&variant)?;
    let t32 = with_f32(t64, field);
    // The optimiser's own sensitivity: the f64 field with its threshold moved by 1e-7
    // (relative), a change of the size of f32 rounding.
    let f64_field = build::<f64>(&variant, s, &twm.world, GemmPrecision::F64)?;
    let nudged = InformationObjective::new(
        ObjectiveMap::Field(Box::new(f64_field)),
        variant.metric(),
        t64.objective.epsilon * (1.0 + 1e-7),
    );
    rows.extend(trajectories(
        &variant, precision, s, &twm.world, t64, &t32, &nudged,
    )?);
    Ok(rows)
}

/// RRT*'s information validity of both maps at uniform collision-free states.
fn validity(
    variant: &MapVariant,
    precision: &str,
    s: &PlanSetup,
    world: &crate::planning::PlanningWorld,
    m64: &PlanningMap,
    o32: &Objective,
) -> Result<Row> {
    let cond = &s.part.condition;
    let settings = s.rrt.settings(cond)?;
    let bounds = s.rrt.rrt_for(cond, 0)?;
    let mount = rrt::run::mount(&s.rrt);
    let mut rng = rand::rngs::StdRng::seed_from_u64(s.part.state_seed);
    let (mut free, mut flips, mut admitted) = (0u64, 0u64, 0u64);
    let mut diffs = Vec::new();
    for _ in 0..s.part.states {
        let p = Vector3::new(
            rng.random_range(bounds.bounds_min[0]..=bounds.bounds_max[0]),
            rng.random_range(bounds.bounds_min[1]..=bounds.bounds_max[1]),
            rng.random_range(bounds.bounds_min[2]..=bounds.bounds_max[2]),
        );
        let yaw = rng.random_range(0.0..std::f64::consts::TAU);
        if world.scene.signed_distance(&p) <= settings.robot_radius {
            continue;
        }
        free += 1;
        let camera = mount.camera_pose_level(&p, yaw);
        let (a, b) = (m64.objective.admits(&camera), o32.admits(&camera));
        flips += u64::from(a != b);
        admitted += u64::from(a);
        diffs.push((o32.ratio(&camera) - m64.objective.ratio(&camera)).abs());
    }
    let mut row = super::Row::new("rrt", &variant.label(), precision);
    row.setting = "uniform states".into();
    row.states = free;
    row.admitted_f64 = admitted;
    row.flips = flips;
    (row.ratio_diff_median, row.ratio_diff_max) = median_max(&diffs);
    Ok(row)
}

/// The paper's trajectory settings optimised with both maps.
fn trajectories(
    variant: &MapVariant,
    precision: &str,
    s: &PlanSetup,
    world: &crate::planning::PlanningWorld,
    t64: &PlanningMap,
    o32: &Objective,
    nudged: &Objective,
) -> Result<Vec<Row>> {
    let cfg = &s.trajopt;
    let mount = trajopt::run::mount(cfg);
    let g = cfg.optimizer.gravity;
    let mut rows = Vec::new();
    for sg in &cfg.settings(&s.part.condition)?.configurations {
        let solve = |o: &Objective| {
            let metric = |p: &fif_core::Pose| o.value_with_gradient(p);
            let info = InfoTerm::new(o.epsilon, &metric).map_err(err)?;
            optimize_trajectory(
                &sg.problem(),
                &cfg.optimizer,
                mount,
                &world.scene,
                Some(info),
            )
            .map_err(|e| err(format!("{} / {}: {e}", variant.label(), sg.name)))
        };
        let (a, b, c) = (solve(&t64.objective)?, solve(o32)?, solve(nudged)?);
        let sa = a
            .trajectory
            .samples(cfg.output_dt, &mount, g)
            .map_err(err)?;
        let shift = |x: &fif_plan::trajopt::TrajOptResult| -> Result<f64> {
            let sx = x
                .trajectory
                .samples(cfg.output_dt, &mount, g)
                .map_err(err)?;
            Ok(sa
                .iter()
                .zip(&sx)
                .map(|(p, q)| (p.position - q.position).norm())
                .fold(0.0f64, f64::max))
        };
        let mut row = super::Row::new("trajopt", &variant.label(), precision);
        row.setting = sg.name.clone();
        row.max_position_diff_m = shift(&b)?;
        row.nudged_shift_m = shift(&c)?;
        row.cost_rel_diff =
            (b.final_cost.total - a.final_cost.total).abs() / a.final_cost.total.abs();
        row.iterations_f64 = a.iterations as u64;
        row.iterations_f32 = b.iterations as u64;
        rows.push(row);
    }
    Ok(rows)
}
