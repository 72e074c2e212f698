//! Sec. VI-B "Trajectory Optimization": perception-aware trajectory optimisation in the warehouse
//! with each map variant (No Info, PC-det/trace, GP-det/trace, Quad-det/trace-0.5/0.8) as the
//! information potential (eq. `info_pot_cost`, threshold from 200 landmarks at 0.3-1.0 m), for
//! each landmark set (r2-a20, r1-a30) and each start/goal configuration (top, middle, bottom,
//! side): 5 segments, 10 s, minimum snap / yaw acceleration, collision potential, L-BFGS for at
//! most 100 iterations (`fif_plan::trajopt`).
//!
//! Per run it writes, under `<out>/<config>/<landmarks>/<map-slug>/`: `traj_poses.csv` (the
//! CAMERA poses every 0.1 s, `tx,ty,tz,qw,qx,qy,qz`, for rendering and COLMAP localisation),
//! `body.{csv,parquet}` (t, x, y, z, yaw, the map's metric over its threshold, the clearance),
//! `initial_body.{csv,parquet}` (the closed-form initial guess), `iterations.{csv,parquet}` (the
//! per-iteration log) and `done.json` (the run's config hash and summary row: a rerun with the
//! same config skips it). `summary.{csv,parquet}` has one row per run;
//! `traj_aver_iter_times.{csv,parquet}` is Table `tb:traj_aver_iter_times` (mean iterations and
//! time per map and landmark set). Figures: `traj_opt_viz` (top view of every map's trajectory
//! for the first configuration), `traj_opt_viz_<config>` per configuration, and
//! `traj_opt_convergence` (cost over iterations).

use std::path::Path;
use std::time::Instant;

use clap::Parser;
use fif_experiments::planning::{
    LandmarkSet, MapBuildSpec, MapVariant, PlanningMap, PlanningWorld, build_planning_maps,
    config_hash,
};
use fif_experiments::{CommonArgs, load_config, run, write_summary};
use fif_plan::CameraMount;
use fif_plan::trajopt::{
    FlatState, InfoTerm, TrajOptParams, TrajOptResult, TrajProblem, optimize_trajectory,
};
use fif_report::table::Values;
use fif_report::top_view::{Heading, TopView, top_view};
use fif_report::{RunInfo, Series, Table, line_chart};
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A start/goal configuration: rest states `[x, y, z, yaw_deg]`, optional joint positions for
/// the initial guess.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartGoal {
    name: String,
    start: [f64; 4],
    goal: [f64; 4],
    #[serde(default)]
    via: Vec<[f64; 3]>,
}

impl StartGoal {
    fn problem(&self) -> TrajProblem {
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

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    /// Seed of `Scene::warehouse`.
    scene_seed: u64,
    /// Map variants (labels of `MapVariant::PAPER`).
    maps: Vec<String>,
    /// Landmark sets.
    landmark_sets: Vec<LandmarkSet>,
    /// Use `PlanningWorld::stand_in` when a landmark file is missing (announced in stdout and
    /// run.json); otherwise a missing file is an error.
    allow_stand_in: bool,
    /// Landmarks of the stand-in set.
    stand_in_landmarks: usize,
    /// Seed of the stand-in set.
    stand_in_seed: u64,
    /// How the maps are built and thresholded (threshold: 200 landmarks at 0.3-1.0 m).
    build: MapBuildSpec,
    /// Camera centre ahead of the body origin along body x (m; original 0.3).
    camera_offset_m: f64,
    /// Optimisation parameters (segments, duration, weights, potentials, solver).
    optimizer: TrajOptParams,
    /// Wall-time cap per point-cloud run (s; none: uncapped like the original).
    point_cloud_time_limit_s: Option<f64>,
    /// Interval of the written camera poses and body samples (s).
    output_dt: f64,
    /// Start/goal configurations.
    configurations: Vec<StartGoal>,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            scene_seed: 0,
            maps: MapVariant::PAPER.map(String::from).to_vec(),
            landmark_sets: vec![
                LandmarkSet {
                    name: "r2-a20".into(),
                    path: "results/warehouse/r2-a20.csv".into(),
                },
                LandmarkSet {
                    name: "r1-a30".into(),
                    path: "results/warehouse/r1-a30.csv".into(),
                },
            ],
            allow_stand_in: false,
            stand_in_landmarks: 3000,
            stand_in_seed: 1,
            build: MapBuildSpec {
                threshold_m: 200,
                threshold_depth: (0.3, 1.0),
                ..MapBuildSpec::default()
            },
            camera_offset_m: 0.3,
            optimizer: TrajOptParams::default(),
            point_cloud_time_limit_s: None,
            output_dt: 0.1,
            configurations: default_configurations(),
        }
    }
}

/// Our warehouse's four problems (shelf rows at y in `[4,5]`, `[8,9]`, `[12,13]`, `[16,17]` from x = 6 to
/// 44; open area y > 19; the x = 50 wall is plain): each 12-16 m, at 2-2.5 m height.
fn default_configurations() -> Vec<StartGoal> {
    let sg = |name: &str, start: [f64; 4], goal: [f64; 4]| StartGoal {
        name: name.into(),
        start,
        goal,
        via: Vec::new(),
    };
    vec![
        // Along the open area near the y = 30 wall.
        sg("top", [6.0, 26.5, 2.0, 0.0], [21.0, 25.5, 2.5, 0.0]),
        // Down the aisle between shelf rows 2 and 3 (y in [9, 12]).
        sg("middle", [12.0, 10.5, 2.0, 0.0], [26.0, 10.5, 2.0, 0.0]),
        // Between the y = 0 wall and the first shelf row (y in [0, 4]).
        sg("bottom", [8.0, 2.0, 2.0, 0.0], [22.0, 2.0, 2.0, 0.0]),
        // Along the plain x = 50 end wall, past the shelf ends (x = 44).
        sg("side", [47.0, 4.0, 2.0, 90.0], [47.0, 17.0, 2.5, 90.0]),
    ]
}

/// One summary row (also stored in `done.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Row {
    config: String,
    landmarks: String,
    map: String,
    iterations: u64,
    evaluations: u64,
    time_s: f64,
    time_per_iteration_ms: f64,
    time_per_evaluation_ms: f64,
    termination: String,
    initial_total: f64,
    initial_collision: f64,
    initial_information: f64,
    total: f64,
    position_dynamics: f64,
    yaw_dynamics: f64,
    collision: f64,
    information: f64,
    epsilon: f64,
    length_m: f64,
    min_clearance_m: f64,
    /// Fraction of the 0.1 s samples whose metric (of this map) reaches its threshold (none for
    /// No Info; an Option so that done.json round-trips, JSON has no NaN).
    above_threshold: Option<f64>,
    note: String,
}

#[derive(Debug, Serialize, Deserialize)]
struct Done {
    hash: String,
    row: Row,
}

fn fe(e: fif_report::ReportError) -> String {
    e.to_string()
}

/// Body samples `(t, x, y, z, yaw)` with the metric ratio and the clearance.
fn write_body(
    dir: &Path,
    stem: &str,
    samples: &[fif_plan::trajopt::TrajectorySample],
    map: &PlanningMap,
    world: &PlanningWorld,
) -> Result<Option<f64>, String> {
    let ratio: Vec<f64> = samples
        .iter()
        .map(|s| {
            if map.objective.epsilon > 0.0 {
                map.objective
                    .value(&s.camera)
                    .map(|v| v / map.objective.epsilon)
                    .unwrap_or(f64::NAN)
            } else {
                f64::NAN
            }
        })
        .collect();
    let col = |f: &dyn Fn(&fif_plan::trajopt::TrajectorySample) -> f64| {
        Values::F64(samples.iter().map(f).collect())
    };
    Table::new(vec![
        ("t", col(&|s| s.t)),
        ("x", col(&|s| s.position.x)),
        ("y", col(&|s| s.position.y)),
        ("z", col(&|s| s.position.z)),
        ("yaw", col(&|s| s.yaw)),
        ("info_over_threshold", Values::F64(ratio.clone())),
        (
            "clearance_m",
            col(&|s| world.scene.signed_distance(&s.position)),
        ),
    ])
    .map_err(fe)?
    .write(dir, stem)
    .map_err(fe)?;
    let n = ratio.iter().filter(|r| **r >= 1.0).count();
    Ok((map.objective.epsilon > 0.0).then(|| n as f64 / samples.len().max(1) as f64))
}

/// Runs one optimisation and writes its files.
fn run_one(
    cfg: &Config,
    sg: &StartGoal,
    world: &PlanningWorld,
    map: &PlanningMap,
    mount: CameraMount,
    dir: &Path,
) -> Result<Row, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut params = cfg.optimizer;
    if matches!(map.variant, MapVariant::PointCloud(_)) {
        params.lbfgs.max_time_s = cfg.point_cloud_time_limit_s;
    }
    let metric = |p: &fif_core::Pose| map.objective.value_with_gradient(p);
    let info = match map.variant {
        MapVariant::NoInfo => None,
        _ => Some(InfoTerm::new(map.objective.epsilon, &metric).map_err(|e| e.to_string())?),
    };
    let problem = sg.problem();
    let r: TrajOptResult = optimize_trajectory(&problem, &params, mount, &world.scene, info)
        .map_err(|e| format!("{} / {} / {}: {e}", sg.name, world.name, map.label()))?;
    let g = params.gravity;
    let samples = r
        .trajectory
        .samples(cfg.output_dt, &mount, g)
        .map_err(|e| e.to_string())?;
    let poses: Vec<fif_core::Pose> = samples.iter().map(|s| s.camera).collect();
    fif_sim::files::write_poses(&dir.join("traj_poses.csv"), &poses).map_err(|e| e.to_string())?;
    let above = write_body(dir, "body", &samples, map, world)?;
    let initial = r
        .initial
        .samples(cfg.output_dt, &mount, g)
        .map_err(|e| e.to_string())?;
    write_body(dir, "initial_body", &initial, map, world)?;
    let log = &r.log;
    Table::new(vec![
        (
            "iteration",
            Values::U64(log.iter().map(|l| l.iteration as u64).collect()),
        ),
        ("cost", Values::F64(log.iter().map(|l| l.cost).collect())),
        (
            "gradient_norm",
            Values::F64(log.iter().map(|l| l.gradient_norm).collect()),
        ),
        ("step", Values::F64(log.iter().map(|l| l.step).collect())),
        (
            "step_norm",
            Values::F64(log.iter().map(|l| l.step_norm).collect()),
        ),
        (
            "evaluations",
            Values::U64(log.iter().map(|l| l.evaluations as u64).collect()),
        ),
        (
            "elapsed_s",
            Values::F64(log.iter().map(|l| l.elapsed_s).collect()),
        ),
    ])
    .map_err(fe)?
    .write(dir, "iterations")
    .map_err(fe)?;
    let c = r.final_cost;
    Ok(Row {
        config: sg.name.clone(),
        landmarks: world.name.clone(),
        map: map.label(),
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
        epsilon: map.objective.epsilon,
        length_m: r.trajectory.length(1000),
        min_clearance_m: r.trajectory.min_clearance(&world.scene, 0.02),
        above_threshold: above,
        note: String::new(),
    })
}

fn read_xy(dir: &Path, stem: &str) -> Vec<[f64; 2]> {
    let Ok(t) = Table::read_csv(&dir.join(format!("{stem}.csv"))) else {
        return Vec::new();
    };
    match (t.f64_column("x"), t.f64_column("y")) {
        (Ok(x), Ok(y)) => x.into_iter().zip(y).map(|(a, b)| [a, b]).collect(),
        _ => Vec::new(),
    }
}

fn read_col(dir: &Path, stem: &str, name: &str) -> Vec<f64> {
    Table::read_csv(&dir.join(format!("{stem}.csv")))
        .and_then(|t| t.f64_column(name))
        .unwrap_or_default()
}

/// The paper's Fig. `traj_opt_viz` panel for one configuration: every map's trajectory (and the
/// initial guess) over the obstacles in the flight band and the landmarks, with camera headings
/// every second.
fn viz(
    stem: &Path,
    out: &Path,
    sg: &StartGoal,
    world: &PlanningWorld,
    variants: &[MapVariant],
) -> Result<(), String> {
    let run_dir = |v: &MapVariant| out.join(&sg.name).join(&world.name).join(v.slug());
    let pad = 5.0;
    let (s, g) = (sg.start, sg.goal);
    let mut lo = [s[0].min(g[0]) - pad, s[1].min(g[1]) - pad];
    let mut hi = [s[0].max(g[0]) + pad, s[1].max(g[1]) + pad];
    for v in variants {
        for p in read_xy(&run_dir(v), "body") {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k] - 1.0);
                hi[k] = hi[k].max(p[k] + 1.0);
            }
        }
    }
    let (x0, x1) = (lo[0].max(-0.5), hi[0].min(50.5));
    let (y0, y1) = (lo[1].max(-0.5), hi[1].min(30.5));
    let mut view = TopView::new(
        &format!(
            "Optimised trajectories, {} / {} (0.1 s samples)",
            sg.name, world.name
        ),
        [x0, x1],
        [y0, y1],
    );
    let zmax = s[2].max(g[2]) + 1.5;
    let zmin = s[2].min(g[2]) - 1.5;
    view.obstacles = world
        .scene
        .boxes()
        .iter()
        .filter(|b| b.max[2] > zmin && b.min[2] < zmax)
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    view.landmarks = world
        .landmarks
        .iter()
        .filter(|p| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1)
        .map(|p| [p.x, p.y])
        .collect();
    if let Some(v) = variants.first() {
        let p = read_xy(&run_dir(v), "initial_body");
        if !p.is_empty() {
            view.paths.push(("initial guess".into(), p));
        }
    }
    for v in variants {
        let dir = run_dir(v);
        let p = read_xy(&dir, "body");
        if p.is_empty() {
            continue;
        }
        let yaw = read_col(&dir, "body", "yaw");
        let k = view.paths.len();
        for (q, y) in p.iter().zip(&yaw).step_by(10) {
            view.headings.push(Heading {
                path: k,
                from: *q,
                to: [q[0] + 0.8 * y.cos(), q[1] + 0.8 * y.sin()],
            });
        }
        view.paths.push((v.label(), p));
    }
    view.markers = vec![
        ("start".into(), [s[0], s[1]]),
        ("goal".into(), [g[0], g[1]]),
    ];
    top_view(stem, &view).map_err(fe)?;
    Ok(())
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.configurations.truncate(1);
            cfg.landmark_sets.truncate(1);
            cfg.maps = ["No Info", "GP-det", "Quad-trace-0.5"]
                .map(String::from)
                .to_vec();
            cfg.build.resolution = cfg.build.resolution.max(1.0);
            cfg.build.threshold_sets = cfg.build.threshold_sets.min(20);
            cfg.stand_in_landmarks = cfg.stand_in_landmarks.min(600);
        }
        cfg.optimizer.validate().map_err(|e| e.to_string())?;
        if !(cfg.output_dt.is_finite() && cfg.output_dt > 0.0) {
            return Err(format!("output_dt = {}: must be > 0", cfg.output_dt));
        }
        if !cfg.camera_offset_m.is_finite() {
            return Err(format!(
                "camera_offset_m = {}: must be finite",
                cfg.camera_offset_m
            ));
        }
        if cfg.configurations.is_empty() {
            return Err("no start/goal configurations".into());
        }
        for sg in &cfg.configurations {
            fif_plan::trajopt::TrajectoryCost::new(
                &sg.problem(),
                &cfg.optimizer,
                CameraMount::default(),
                &fif_scene::SceneBuilder::new().build(),
                None,
            )
            .map_err(|e| format!("configuration '{}': {e}", sg.name))?;
        }
        let variants = MapVariant::parse_all(&cfg.maps)?;
        let t0 = Instant::now();
        let mut info = RunInfo::start("trajopt", &cfg, cfg.build.seed, args.quick);
        let out = args.out_dir("planning/trajopt");
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        let mount = CameraMount {
            t_bc: Vector3::new(cfg.camera_offset_m, 0.0, 0.0),
            ..CameraMount::default()
        };

        // Worlds (landmark sets).
        let (worlds, stand_ins) = PlanningWorld::load_sets(
            cfg.scene_seed,
            &cfg.landmark_sets,
            cfg.allow_stand_in
                .then_some((cfg.stand_in_landmarks, cfg.stand_in_seed)),
        )?;
        if let serde_json::Value::Object(m) = &mut info.config {
            m.insert("stand_in_used".into(), serde_json::json!(stand_ins));
        }

        let total = cfg.configurations.len() * worlds.len() * variants.len();
        let pb = fif_experiments::progress(total, "trajopt");
        let mut rows: Vec<Row> = Vec::new();
        for world in &worlds {
            let maps = build_planning_maps(world, &variants, &cfg.build, &|m| {
                println!("[{}] {m}", world.name)
            })?;
            for sg in &cfg.configurations {
                // Independent runs of one configuration in parallel (the maps are Sync).
                let results: Vec<Result<Row, String>> = maps
                    .par_iter()
                    .map(|map| {
                        let dir = out
                            .join(&sg.name)
                            .join(&world.name)
                            .join(map.variant.slug());
                        let hash = config_hash(&(
                            &cfg.optimizer,
                            &cfg.build,
                            cfg.scene_seed,
                            cfg.camera_offset_m,
                            cfg.output_dt,
                            cfg.point_cloud_time_limit_s,
                            sg,
                            &world.name,
                            world.landmarks.len(),
                            map.label(),
                            args.quick,
                        ));
                        let done_path = dir.join("done.json");
                        if let Some(done) = std::fs::read_to_string(&done_path)
                            .ok()
                            .and_then(|t| serde_json::from_str::<Done>(&t).ok())
                            .filter(|d| d.hash == hash)
                        {
                            println!(
                                "{} / {} / {}: done before, skipped",
                                sg.name,
                                world.name,
                                map.label()
                            );
                            pb.inc(1);
                            return Ok(done.row);
                        }
                        let row = run_one(&cfg, sg, world, map, mount, &dir)?;
                        println!(
                            "{} / {} / {}: {} iterations ({}) in {:.2} s ({:.1} ms/iteration), \
                             cost {:.4e} -> {:.4e}, clearance {:.2} m, above threshold {:.0} %",
                            row.config,
                            row.landmarks,
                            row.map,
                            row.iterations,
                            row.termination,
                            row.time_s,
                            row.time_per_iteration_ms,
                            row.initial_total,
                            row.total,
                            row.min_clearance_m,
                            100.0 * row.above_threshold.unwrap_or(f64::NAN)
                        );
                        let done = Done {
                            hash,
                            row: row.clone(),
                        };
                        fif_report::table::write_atomic(
                            &done_path,
                            serde_json::to_string_pretty(&done)
                                .map_err(|e| e.to_string())?
                                .as_bytes(),
                        )
                        .map_err(fe)?;
                        pb.inc(1);
                        Ok(row)
                    })
                    .collect();
                for r in results {
                    rows.push(r?);
                }
            }
        }
        pb.finish_and_clear();

        // Summary.
        let s = |f: &dyn Fn(&Row) -> String| Values::Str(rows.iter().map(f).collect());
        let x = |f: &dyn Fn(&Row) -> f64| Values::F64(rows.iter().map(f).collect());
        let u = |f: &dyn Fn(&Row) -> u64| Values::U64(rows.iter().map(f).collect());
        let mut summary = Table::new(vec![
            ("config", s(&|r| r.config.clone())),
            ("landmarks", s(&|r| r.landmarks.clone())),
            ("map", s(&|r| r.map.clone())),
            ("iterations", u(&|r| r.iterations)),
            ("evaluations", u(&|r| r.evaluations)),
            ("time_s", x(&|r| r.time_s)),
            ("time_per_iteration_ms", x(&|r| r.time_per_iteration_ms)),
            ("time_per_evaluation_ms", x(&|r| r.time_per_evaluation_ms)),
            ("termination", s(&|r| r.termination.clone())),
            ("initial_total", x(&|r| r.initial_total)),
            ("initial_collision", x(&|r| r.initial_collision)),
            ("initial_information", x(&|r| r.initial_information)),
            ("total", x(&|r| r.total)),
            ("position_dynamics", x(&|r| r.position_dynamics)),
            ("yaw_dynamics", x(&|r| r.yaw_dynamics)),
            ("collision", x(&|r| r.collision)),
            ("information", x(&|r| r.information)),
            ("epsilon", x(&|r| r.epsilon)),
            ("length_m", x(&|r| r.length_m)),
            ("min_clearance_m", x(&|r| r.min_clearance_m)),
            (
                "above_threshold",
                x(&|r| r.above_threshold.unwrap_or(f64::NAN)),
            ),
            (
                "stand_in",
                s(&|r| stand_ins.contains(&r.landmarks).to_string()),
            ),
        ])
        .map_err(fe)?;
        write_summary(&mut summary, &out, 3)?;

        // Table tb:traj_aver_iter_times: mean iterations and time per map and landmark set.
        let (mut a_map, mut a_lm, mut a_it, mut a_t, mut a_ms, mut a_n) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        for world in &worlds {
            for v in &variants {
                let sel: Vec<&Row> = rows
                    .iter()
                    .filter(|r| r.landmarks == world.name && r.map == v.label())
                    .collect();
                if sel.is_empty() {
                    continue;
                }
                a_map.push(v.label());
                a_lm.push(world.name.clone());
                a_it.push(mean(
                    &sel.iter().map(|r| r.iterations as f64).collect::<Vec<_>>(),
                ));
                a_t.push(mean(&sel.iter().map(|r| r.time_s).collect::<Vec<_>>()));
                a_ms.push(mean(
                    &sel.iter()
                        .map(|r| r.time_per_iteration_ms)
                        .collect::<Vec<_>>(),
                ));
                a_n.push(sel.len() as u64);
            }
        }
        let mut aver = Table::new(vec![
            ("map", Values::Str(a_map)),
            ("landmarks", Values::Str(a_lm)),
            ("mean_iterations", Values::F64(a_it)),
            ("mean_time_s", Values::F64(a_t)),
            ("mean_time_per_iteration_ms", Values::F64(a_ms)),
            ("runs", Values::U64(a_n)),
        ])
        .map_err(fe)?;
        aver.write(&out, "traj_aver_iter_times").map_err(fe)?;
        println!("tb:traj_aver_iter_times\n{}", aver.to_markdown(3));

        // Figures.
        if let Some(world) = worlds.first() {
            for (i, sg) in cfg.configurations.iter().enumerate() {
                viz(
                    &args.figures.join(format!("traj_opt_viz_{}", sg.name)),
                    &out,
                    sg,
                    world,
                    &variants,
                )?;
                if i == 0 {
                    viz(
                        &args.figures.join("traj_opt_viz"),
                        &out,
                        sg,
                        world,
                        &variants,
                    )?;
                    let series: Vec<Series> = variants
                        .iter()
                        .map(|v| {
                            let dir = out.join(&sg.name).join(&world.name).join(v.slug());
                            let c = read_col(&dir, "iterations", "cost");
                            let c0 = c.first().copied().unwrap_or(1.0).abs().max(1e-300);
                            Series {
                                name: v.label(),
                                points: c
                                    .iter()
                                    .enumerate()
                                    .map(|(k, y)| (k as f64, y / c0))
                                    .collect(),
                            }
                        })
                        .collect();
                    line_chart(
                        &args.figures.join("traj_opt_convergence"),
                        &format!(
                            "Trajectory optimisation cost over iterations, {} / {}",
                            sg.name, world.name
                        ),
                        "L-BFGS iteration",
                        "cost / initial cost",
                        &series,
                    )
                    .map_err(fe)?;
                }
            }
        }
        if !stand_ins.is_empty() {
            println!(
                "WARNING: stand-in landmark sets were used for {stand_ins:?}; see run.json \
                 (config.stand_in_used)"
            );
        }
        info.finish(&out, t0).map_err(fe)
    })
}
