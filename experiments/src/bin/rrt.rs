//! Sec. VI-B "RRT*": perception-aware RRT* in the warehouse with each map variant of Table
//! `tb:rrt_fail_rate` (No Info, PC-det/trace, GP-det/trace, Quad-det/trace-0.5/0.8) as the
//! information-threshold part of the state validity, for each landmark set (r2-a20, r1-a30) and
//! each start/goal configuration (bottom, diagonal, top).
//!
//! Validity of a state (position, yaw) = ESDF clearance > robot radius AND
//! `metric(T_WB T_BC) >= eps_FIM` (Sec. V-B; 10 landmarks at 1-3 m). Per run it writes, under
//! `<out>/<config>/<landmarks>/<map-slug>/`: `path_poses.csv` (the final path's vertices as
//! CAMERA poses, `tx,ty,tz,qw,qx,qy,qz`, for rendering and COLMAP localisation),
//! `body_path.{csv,parquet}` (x, y, z, yaw), `growth.{csv,parquet}` (vertices/edges/best cost
//! over time), `tree.{csv,parquet}` (the vertices added in the first `tree_window_fraction` of
//! the budget, for Fig. `rrt_vert_top`) and `done.json` (the run's config hash and summary row:
//! a rerun with the same config skips it). `summary.{csv,parquet}` has one row per run,
//! including the mean time per information query (the paper's efficiency claim, Fig.
//! `rrt_vert_edges`); `memory.{csv,parquet}` compares the fields' bytes with the ESDF's
//! (Table `tb:plan_sim_spec`).

use std::path::Path;
use std::time::Instant;

use clap::Parser;
use fif_core::PointCloudMap;
use fif_experiments::planning::{
    LandmarkSet, MapBuildSpec, MapVariant, PlanningMap, PlanningWorld, WarehouseSelector,
    build_planning_maps, config_hash,
};
use fif_experiments::{CommonArgs, load_config, run, write_summary};
use fif_plan::CameraMount;
use fif_plan::esdf::Esdf;
use fif_plan::rrt_star::{RrtStarConfig, RrtStarResult, State, plan};
use fif_plan::{InformationValidity, path_clearance};
use fif_report::table::Values;
use fif_report::top_view::{Heading, TopView, top_view};
use fif_report::{RunInfo, Series, Table, line_chart};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A start/goal configuration: states as `[x, y, z, yaw_deg]`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartGoal {
    name: String,
    start: [f64; 4],
    goal: [f64; 4],
}

impl StartGoal {
    fn states(&self) -> (State, State) {
        let s = |v: [f64; 4]| State::new(v[0], v[1], v[2], v[3].to_radians());
        (s(self.start), s(self.goal))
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
    /// How the maps are built and thresholded.
    build: MapBuildSpec,
    /// Camera centre ahead of the body origin along body x (m; original 0.3).
    camera_offset_m: f64,
    /// Clearance (m) required from the ESDF.
    robot_radius: f64,
    /// ESDF voxel size (m) for the planner's clearance checks.
    esdf_resolution: f64,
    /// Start/goal configurations.
    configurations: Vec<StartGoal>,
    /// RRT* parameters (bounds, steering, cost weight, stop rule, seed).
    rrt: RrtStarConfig,
    /// Fraction of the time budget whose vertices are kept in `tree.csv`.
    tree_window_fraction: f64,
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
            build: MapBuildSpec::default(),
            camera_offset_m: 0.3,
            robot_radius: 0.8,
            esdf_resolution: 0.2,
            configurations: vec![
                StartGoal {
                    name: "bottom".into(),
                    start: [3.0, 2.0, 2.0, 0.0],
                    goal: [47.0, 2.5, 2.0, 180.0],
                },
                StartGoal {
                    name: "diagonal".into(),
                    start: [3.0, 2.0, 2.0, 0.0],
                    goal: [46.0, 26.0, 2.0, 180.0],
                },
                StartGoal {
                    name: "top".into(),
                    start: [3.0, 26.0, 2.0, 0.0],
                    goal: [47.0, 26.0, 2.0, 180.0],
                },
            ],
            rrt: RrtStarConfig {
                bounds_min: [1.2, 1.2, 1.0],
                bounds_max: [48.8, 28.8, 3.0],
                time_budget_s: Some(15.0),
                max_iterations: None,
                record_every: 200,
                ..RrtStarConfig::default()
            },
            tree_window_fraction: 0.1,
        }
    }
}

/// The state validity of the experiment (fif-plan's clearance-then-information validity).
type Validity<'a> = InformationValidity<'a, PointCloudMap<WarehouseSelector>>;

/// One summary row (also stored in `done.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Row {
    config: String,
    landmarks: String,
    map: String,
    found: bool,
    #[serde(with = "float")]
    cost: f64,
    #[serde(with = "float")]
    length_m: f64,
    iterations: u64,
    #[serde(with = "float")]
    time_s: f64,
    #[serde(with = "float")]
    first_solution_s: f64,
    vertices: u64,
    edges: u64,
    edges_checked: u64,
    info_queries: u64,
    #[serde(with = "float")]
    info_query_us: f64,
    #[serde(with = "float")]
    epsilon: f64,
    #[serde(with = "float")]
    start_info_ratio: f64,
    #[serde(with = "float")]
    goal_info_ratio: f64,
    #[serde(with = "float")]
    min_clearance_m: f64,
    note: String,
}

/// JSON has no inf/NaN (serde_json writes `null`): such floats are stored as strings.
mod float {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_str(&v.to_string())
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum F {
        N(f64),
        S(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match F::deserialize(d)? {
            F::N(v) => Ok(v),
            F::S(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

#[derive(Debug, Serialize, Deserialize)]
struct Done {
    hash: String,
    row: Row,
}

fn fe(e: fif_report::ReportError) -> String {
    e.to_string()
}

fn slug(s: &str) -> String {
    s.to_lowercase().replace([' ', '/'], "-")
}

/// Writes the run's files and returns its row.
#[allow(clippy::too_many_arguments)]
fn write_run(
    dir: &Path,
    result: &RrtStarResult,
    validity: &Validity<'_>,
    world: &PlanningWorld,
    sg: &StartGoal,
    map: &PlanningMap,
    window_s: f64,
) -> Result<Row, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = result.path.clone().unwrap_or_default();
    let poses: Vec<fif_core::Pose> = path
        .iter()
        .map(|s| validity.mount().camera_pose_level(&s.position, s.yaw))
        .collect();
    fif_sim::files::write_poses(&dir.join("path_poses.csv"), &poses).map_err(|e| e.to_string())?;
    let col = |f: &dyn Fn(&State) -> f64| path.iter().map(f).collect::<Vec<f64>>();
    Table::new(vec![
        ("i", Values::U64((0..path.len() as u64).collect())),
        ("x", Values::F64(col(&|s| s.position.x))),
        ("y", Values::F64(col(&|s| s.position.y))),
        ("z", Values::F64(col(&|s| s.position.z))),
        ("yaw", Values::F64(col(&|s| s.yaw))),
    ])
    .map_err(fe)?
    .write(dir, "body_path")
    .map_err(fe)?;
    let h = &result.history;
    Table::new(vec![
        (
            "iteration",
            Values::U64(h.iter().map(|r| r.iteration).collect()),
        ),
        (
            "elapsed_s",
            Values::F64(h.iter().map(|r| r.elapsed_s).collect()),
        ),
        (
            "vertices",
            Values::U64(h.iter().map(|r| r.vertices as u64).collect()),
        ),
        (
            "edges",
            Values::U64(h.iter().map(|r| r.edges as u64).collect()),
        ),
        (
            "edges_checked",
            Values::U64(h.iter().map(|r| r.edges_checked).collect()),
        ),
        (
            "best_cost",
            Values::F64(h.iter().map(|r| r.best_cost).collect()),
        ),
    ])
    .map_err(fe)?
    .write(dir, "growth")
    .map_err(fe)?;
    let t = &result.tree;
    let keep: Vec<usize> = (0..t.len()).filter(|&i| t.added_s[i] <= window_s).collect();
    Table::new(vec![
        (
            "vertex",
            Values::U64(keep.iter().map(|&i| i as u64).collect()),
        ),
        (
            "x",
            Values::F64(keep.iter().map(|&i| t.states[i].position.x).collect()),
        ),
        (
            "y",
            Values::F64(keep.iter().map(|&i| t.states[i].position.y).collect()),
        ),
        (
            "z",
            Values::F64(keep.iter().map(|&i| t.states[i].position.z).collect()),
        ),
        (
            "yaw",
            Values::F64(keep.iter().map(|&i| t.states[i].yaw).collect()),
        ),
        (
            "parent",
            Values::U64(
                keep.iter()
                    .map(|&i| t.parents[i].unwrap_or(i) as u64)
                    .collect(),
            ),
        ),
        (
            "added_s",
            Values::F64(keep.iter().map(|&i| t.added_s[i]).collect()),
        ),
    ])
    .map_err(fe)?
    .write(dir, "tree")
    .map_err(fe)?;
    let (n_info, info_us) = validity.info_queries();
    let length: f64 = path
        .windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum();
    // Exact clearance of the final path (analytic signed distance, every 5 cm).
    let min_clear = path_clearance(&path, 0.05, |p| world.scene.signed_distance(p));
    let (start, goal) = sg.states();
    let last = h.last();
    Ok(Row {
        config: sg.name.clone(),
        landmarks: world.name.clone(),
        map: map.label(),
        found: result.path.is_some(),
        cost: result.cost,
        length_m: if path.is_empty() { f64::NAN } else { length },
        iterations: result.iterations,
        time_s: result.elapsed_s,
        first_solution_s: result.first_solution.map_or(f64::NAN, |f| f.1),
        vertices: result.tree.len() as u64,
        edges: result.tree.edge_count() as u64,
        edges_checked: last.map_or(0, |r| r.edges_checked),
        info_queries: n_info,
        info_query_us: info_us,
        epsilon: map.objective.epsilon,
        start_info_ratio: validity.info_ratio(&start),
        goal_info_ratio: validity.info_ratio(&goal),
        min_clearance_m: if path.is_empty() { f64::NAN } else { min_clear },
        note: String::new(),
    })
}

/// Reads `(x, y)` columns of `dir/stem.csv` (empty when missing).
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

fn base_view(title: &str, world: &PlanningWorld, z_band: [f64; 2], landmarks: bool) -> TopView {
    let mut v = TopView::new(title, [0.0, 50.0], [0.0, 30.0]);
    v.obstacles = world
        .scene
        .boxes()
        .iter()
        .filter(|b| b.max[2] > z_band[0] && b.min[2] < z_band[1])
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    if landmarks {
        v.landmarks = world.landmarks.iter().map(|p| [p.x, p.y]).collect();
    }
    v
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let mut cfg: Config = load_config(args.config.as_deref())?;
        if args.quick {
            cfg.configurations.truncate(1);
            cfg.landmark_sets.truncate(1);
            cfg.maps = ["No Info", "PC-det", "GP-det"].map(String::from).to_vec();
            cfg.rrt.time_budget_s = Some(cfg.rrt.time_budget_s.unwrap_or(4.0).min(4.0));
            cfg.build.resolution = cfg.build.resolution.max(1.0);
            cfg.build.threshold_sets = cfg.build.threshold_sets.min(20);
            cfg.stand_in_landmarks = cfg.stand_in_landmarks.min(600);
        }
        if !(cfg.robot_radius.is_finite() && cfg.robot_radius >= 0.0) {
            return Err(format!("robot_radius = {}: must be >= 0", cfg.robot_radius));
        }
        if !(0.0..=1.0).contains(&cfg.tree_window_fraction) {
            return Err(format!(
                "tree_window_fraction = {}: must be in [0, 1]",
                cfg.tree_window_fraction
            ));
        }
        cfg.rrt.validate().map_err(|e| e.to_string())?;
        let variants = MapVariant::parse_all(&cfg.maps)?;
        let t0 = Instant::now();
        let mut info = RunInfo::start("rrt", &cfg, cfg.rrt.seed, args.quick);
        let out = args.out_dir("planning/rrt");
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        let mount = CameraMount {
            t_bc: Vector3::new(cfg.camera_offset_m, 0.0, 0.0),
            ..CameraMount::default()
        };
        let budget = cfg.rrt.time_budget_s.unwrap_or(f64::INFINITY);
        let window_s = cfg.tree_window_fraction * budget;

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

        // The clearance ESDF over the planning band (inflated by the radius).
        let scene = worlds
            .first()
            .map(|w| w.scene.clone())
            .ok_or("no landmark sets configured")?;
        let r = cfg.robot_radius + cfg.esdf_resolution;
        let (bmin, bmax) = (cfg.rrt.bounds_min, cfg.rrt.bounds_max);
        let emin = [bmin[0] - r, bmin[1] - r, bmin[2] - r];
        let emax = [bmax[0] + r, bmax[1] + r, bmax[2] + r];
        let te = Instant::now();
        let esdf = Esdf::from_scene(
            &scene,
            emin,
            emax,
            cfg.esdf_resolution,
            cfg.robot_radius + 1.0,
        )
        .map_err(|e| e.to_string())?;
        println!(
            "ESDF {:?} voxels at {} m: {:.1} MB, built in {:.1} s",
            esdf.dims(),
            cfg.esdf_resolution,
            esdf.memory_bytes() as f64 / 1e6,
            te.elapsed().as_secs_f64()
        );

        let total = cfg.configurations.len() * worlds.len() * variants.len();
        let pb = fif_experiments::progress(total, "rrt");
        let mut rows: Vec<Row> = Vec::new();
        let mut mem_rows: Vec<(String, String, f64, u64)> = Vec::new();
        for world in &worlds {
            let maps = build_planning_maps(world, &variants, &cfg.build, &|m| {
                println!("[{}] {m}", world.name)
            })?;
            for m in &maps {
                mem_rows.push((
                    world.name.clone(),
                    m.label(),
                    cfg.build.resolution,
                    m.bytes as u64,
                ));
            }
            for sg in &cfg.configurations {
                let (start, goal) = sg.states();
                for map in &maps {
                    let dir = out
                        .join(&sg.name)
                        .join(&world.name)
                        .join(map.variant.slug());
                    let hash = config_hash(&(
                        &cfg,
                        &sg.name,
                        &world.name,
                        map.label(),
                        args.quick,
                        world.landmarks.len(),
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
                        rows.push(done.row);
                        pb.inc(1);
                        continue;
                    }
                    let validity = Validity::new(&esdf, cfg.robot_radius, &map.objective, mount);
                    let (start, goal) = (
                        validity.localizable_yaw(start),
                        validity.localizable_yaw(goal),
                    );
                    let row = match plan(&cfg.rrt, &validity, start, goal) {
                        Ok(result) => {
                            write_run(&dir, &result, &validity, world, sg, map, window_s)?
                        }
                        Err(e) => {
                            // An invalid start (e.g. not localizable for this map) is a
                            // result, not a failure of the experiment.
                            let empty = RrtStarResult {
                                path: None,
                                cost: f64::INFINITY,
                                iterations: 0,
                                elapsed_s: 0.0,
                                first_solution: None,
                                validity_queries: 0,
                                tree: Default::default(),
                                history: Vec::new(),
                            };
                            let mut row = write_run(&dir, &empty, &validity, world, sg, map, 0.0)?;
                            row.note = e.to_string().replace(',', ";");
                            row
                        }
                    };
                    println!(
                        "{} / {} / {}: found {} cost {:.2} vertices {} in {:.1} s, {:.2} us per info query{}",
                        row.config,
                        row.landmarks,
                        row.map,
                        row.found,
                        row.cost,
                        row.vertices,
                        row.time_s,
                        row.info_query_us,
                        if row.note.is_empty() {
                            String::new()
                        } else {
                            format!(" ({})", row.note)
                        }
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
                    rows.push(row);
                    pb.inc(1);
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
            ("found", s(&|r| r.found.to_string())),
            ("cost", x(&|r| r.cost)),
            ("length_m", x(&|r| r.length_m)),
            ("iterations", u(&|r| r.iterations)),
            ("time_s", x(&|r| r.time_s)),
            ("first_solution_s", x(&|r| r.first_solution_s)),
            ("vertices", u(&|r| r.vertices)),
            ("edges", u(&|r| r.edges)),
            ("edges_checked", u(&|r| r.edges_checked)),
            ("info_queries", u(&|r| r.info_queries)),
            ("info_query_us", x(&|r| r.info_query_us)),
            ("epsilon", x(&|r| r.epsilon)),
            ("start_info_ratio", x(&|r| r.start_info_ratio)),
            ("goal_info_ratio", x(&|r| r.goal_info_ratio)),
            ("min_clearance_m", x(&|r| r.min_clearance_m)),
            (
                "stand_in",
                s(&|r| stand_ins.contains(&r.landmarks).to_string()),
            ),
            ("note", s(&|r| r.note.clone())),
        ])
        .map_err(fe)?;
        write_summary(&mut summary, &out, 3)?;

        // Table tb:plan_sim_spec: field bytes vs ESDF bytes.
        let whole =
            Esdf::memory_bytes_for([0.0; 3], [50.0, 30.0, 9.0], 0.1).map_err(|e| e.to_string())?;
        mem_rows.push((
            "-".into(),
            "ESDF 0.1 m (whole warehouse)".into(),
            0.1,
            whole as u64,
        ));
        mem_rows.push((
            "-".into(),
            "ESDF (planning band)".into(),
            cfg.esdf_resolution,
            esdf.memory_bytes() as u64,
        ));
        for w in &worlds {
            mem_rows.push((
                w.name.clone(),
                "landmarks (count)".into(),
                0.0,
                w.landmarks.len() as u64,
            ));
        }
        Table::new(vec![
            (
                "landmarks",
                Values::Str(mem_rows.iter().map(|r| r.0.clone()).collect()),
            ),
            (
                "map",
                Values::Str(mem_rows.iter().map(|r| r.1.clone()).collect()),
            ),
            (
                "voxel_m",
                Values::F64(mem_rows.iter().map(|r| r.2).collect()),
            ),
            ("bytes", Values::U64(mem_rows.iter().map(|r| r.3).collect())),
        ])
        .map_err(fe)?
        .write(&out, "memory")
        .map_err(fe)?;

        // Figures.
        let z_band = [bmin[2] - cfg.robot_radius, bmax[2] + cfg.robot_radius];
        if let (Some(sg), Some(world)) = (cfg.configurations.first(), worlds.first()) {
            let run_dir = |sg: &StartGoal, w: &PlanningWorld, v: &MapVariant| {
                out.join(&sg.name).join(&w.name).join(v.slug())
            };
            // rrt_vert_edges: tree size over time (log10), one line per map.
            let mut vert = Vec::new();
            let mut checked = Vec::new();
            for v in &variants {
                let dir = run_dir(sg, world, v);
                let t = read_col(&dir, "growth", "elapsed_s");
                let n = read_col(&dir, "growth", "vertices");
                let c = read_col(&dir, "growth", "edges_checked");
                let log = |a: &[f64]| -> Vec<(f64, f64)> {
                    t.iter()
                        .zip(a)
                        .filter(|(_, y)| **y > 0.0)
                        .map(|(x, y)| (*x, y.log10()))
                        .collect()
                };
                vert.push(Series {
                    name: v.label(),
                    points: log(&n),
                });
                checked.push(Series {
                    name: v.label(),
                    points: log(&c),
                });
            }
            line_chart(
                &args.figures.join("rrt_vert_edges"),
                &format!(
                    "RRT* tree vertices (edges = vertices - 1), {} / {}",
                    sg.name, world.name
                ),
                "planning time (s)",
                "log10 vertices",
                &vert,
            )
            .map_err(fe)?;
            line_chart(
                &args.figures.join("rrt_edges_checked"),
                &format!("RRT* edges checked, {} / {}", sg.name, world.name),
                "planning time (s)",
                "log10 edges checked",
                &checked,
            )
            .map_err(fe)?;
            // rrt_vert_top: the final paths of all maps for the first configuration.
            let (start, goal) = sg.states();
            let mut view = base_view(
                &format!("RRT* final paths, {} / {}", sg.name, world.name),
                world,
                z_band,
                true,
            );
            for v in &variants {
                let p = read_xy(&run_dir(sg, world, v), "body_path");
                if !p.is_empty() {
                    view.paths.push((v.label(), p));
                }
            }
            view.markers = vec![
                ("start".into(), [start.position.x, start.position.y]),
                ("goal".into(), [goal.position.x, goal.position.y]),
            ];
            top_view(&args.figures.join("rrt_vert_top"), &view).map_err(fe)?;
            // The paper's rrt_vert_top panels: early vertices of GP-det and PC-det.
            for w in &worlds {
                for label in ["GP-det", "PC-det"] {
                    let Some(v) = variants.iter().find(|v| v.label() == label) else {
                        continue;
                    };
                    let dir = run_dir(sg, w, v);
                    let pts = read_xy(&dir, "tree");
                    let parents = read_col(&dir, "tree", "parent");
                    let ids = read_col(&dir, "tree", "vertex");
                    let index: std::collections::HashMap<u64, usize> = ids
                        .iter()
                        .enumerate()
                        .map(|(k, &i)| (i as u64, k))
                        .collect();
                    let mut view = base_view(
                        &format!(
                            "RRT* vertices of the first {window_s:.1} s: {label} in {} ({})",
                            w.name, sg.name
                        ),
                        w,
                        z_band,
                        true,
                    );
                    view.edges = parents
                        .iter()
                        .enumerate()
                        .filter_map(|(k, &p)| index.get(&(p as u64)).map(|&j| [pts[j], pts[k]]))
                        .collect();
                    view.point_sets = vec![(format!("{label} vertices"), pts)];
                    view.markers = vec![
                        ("start".into(), [start.position.x, start.position.y]),
                        ("goal".into(), [goal.position.x, goal.position.y]),
                    ];
                    top_view(
                        &args.figures.join(format!(
                            "rrt_vert_top_{}_{}",
                            slug(&w.name),
                            slug(label)
                        )),
                        &view,
                    )
                    .map_err(fe)?;
                }
            }
            // rrt_r2_a20_top: GP-det and No Info paths of every configuration, with the camera
            // headings, over the first landmark set (r2-a20).
            let mut view = base_view(
                &format!("RRT* paths over the {} landmarks", world.name),
                world,
                z_band,
                true,
            );
            for sg in &cfg.configurations {
                let (s0, g0) = sg.states();
                view.markers
                    .push((format!("{} start", sg.name), [s0.position.x, s0.position.y]));
                view.markers
                    .push((format!("{} goal", sg.name), [g0.position.x, g0.position.y]));
                for label in ["GP-det", "No Info"] {
                    let Some(v) = variants.iter().find(|v| v.label() == label) else {
                        continue;
                    };
                    let dir = run_dir(sg, world, v);
                    let p = read_xy(&dir, "body_path");
                    let yaw = read_col(&dir, "body_path", "yaw");
                    let k = view.paths.len();
                    for (q, y) in p.iter().zip(&yaw) {
                        view.headings.push(Heading {
                            path: k,
                            from: *q,
                            to: [q[0] + 1.5 * y.cos(), q[1] + 1.5 * y.sin()],
                        });
                    }
                    if !p.is_empty() {
                        view.paths.push((format!("{label} ({})", sg.name), p));
                    }
                }
            }
            top_view(
                &args
                    .figures
                    .join(format!("rrt_{}_top", slug(&world.name).replace('-', "_"))),
                &view,
            )
            .map_err(fe)?;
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
