//! Localization of the planned motions (Sec. VI-B, Table `tb:rrt_fail_rate`, Fig.
//! `traj_opt_acc`): every camera pose a planner wrote (`path_poses.csv` of RRT*: the vertices of
//! the final path; `traj_poses.csv` of the trajectory optimisation: samples every 0.1 s) is
//! rendered in the warehouse and registered by COLMAP against the mapped model. A failure is a
//! view that is not registered or whose error exceeds 0.5 m / 10 deg.
//!
//! Resumable: each run's `localization.csv` is kept with the hash of its inputs and skipped
//! when they have not changed. Writes `results/planning/localization.csv` (one row per run),
//! `results/planning/failure_rates.md`, and cumulative error figures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Parser;
use fif_colmap::{RegistrationOptions, SfmModel, localize_views};
use fif_core::PinholeCamera;
use fif_experiments::planning::content_hash;
use fif_experiments::{CommonArgs, load_config, progress, run};
use fif_report::table::Values;
use fif_report::{RunInfo, Series, Table, cumulative, line_chart};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Config {
    model: PathBuf,
    runs: Vec<PathBuf>,
    scene_seed: u64,
    colmap_seed: u64,
    trajopt_stride: usize,
    max_position_m: f64,
    max_rotation_deg: f64,
    /// Summarise only the runs already localized (their cache is fresh) and skip the rest: for
    /// a partial table after an interrupted run.
    cached_only: bool,
    registration: RegistrationOptions,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            model: PathBuf::from("results/warehouse/model.json"),
            runs: vec![
                PathBuf::from("results/planning/rrt"),
                PathBuf::from("results/planning/trajopt"),
            ],
            scene_seed: 0,
            colmap_seed: 0,
            trajopt_stride: 10,
            max_position_m: 0.5,
            max_rotation_deg: 10.0,
            cached_only: false,
            registration: RegistrationOptions::default(),
        }
    }
}

/// A planned motion: `<root>/<config>/<landmarks>/<map>/{path,traj}_poses.csv`.
#[derive(Debug, Clone)]
struct PlannedRun {
    planner: String,
    config: String,
    landmarks: String,
    map: String,
    poses_file: PathBuf,
}

/// The `(config, landmarks, map slug)` of the planner's latest run (its `summary.csv`), or
/// None when it has no summary: stale run folders of an earlier, different run are left out.
fn latest_runs(root: &Path) -> Option<std::collections::HashSet<(String, String, String)>> {
    let t = Table::read_csv(&root.join("summary.csv")).ok()?;
    let (c, l, m) = (
        t.str_column("config").ok()?,
        t.str_column("landmarks").ok()?,
        t.str_column("map").ok()?,
    );
    Some(
        c.into_iter()
            .zip(l)
            .zip(m)
            .map(|((c, l), m)| (c, l, m.to_lowercase().replace(' ', "-")))
            .collect(),
    )
}

fn find_runs(root: &Path, out: &mut Vec<PlannedRun>) -> Result<(), String> {
    if !root.exists() {
        return Ok(());
    }
    let latest = latest_runs(root);
    let planner = root
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        for p in paths {
            if p.is_dir() {
                stack.push(p);
            } else if let Some(name) = p.file_name().and_then(|n| n.to_str())
                && (name == "path_poses.csv" || name == "traj_poses.csv")
            {
                let rel: Vec<String> = p
                    .parent()
                    .and_then(|d| d.strip_prefix(root).ok())
                    .map(|r| r.iter().map(|c| c.to_string_lossy().into_owned()).collect())
                    .unwrap_or_default();
                if rel.len() != 3 {
                    return Err(format!(
                        "{}: expected <config>/<landmarks>/<map>/{name} under {}",
                        p.display(),
                        root.display()
                    ));
                }
                let key = (rel[0].clone(), rel[1].clone(), rel[2].clone());
                if latest.as_ref().is_some_and(|set| !set.contains(&key)) {
                    continue;
                }
                out.push(PlannedRun {
                    planner: planner.clone(),
                    config: rel[0].clone(),
                    landmarks: rel[1].clone(),
                    map: rel[2].clone(),
                    poses_file: p,
                });
            }
        }
    }
    Ok(())
}

/// What `map_warehouse` writes to `results/warehouse/model.json`: where the model is cached.
#[derive(Debug, Deserialize)]
struct ModelPointer {
    dir: PathBuf,
    key: String,
}

/// Per-view results of one run, from its cache or fresh.
struct RunResult {
    registered: Vec<bool>,
    inliers: Vec<u64>,
    position_error: Vec<f64>,
    rotation_error: Vec<f64>,
}

impl RunResult {
    /// The authors' rule: not registered, or beyond the position / rotation thresholds.
    fn is_failure(&self, i: usize, cfg: &Config) -> bool {
        fif_colmap::register::is_failure(
            self.registered[i],
            self.position_error[i],
            self.rotation_error[i],
            cfg.max_position_m,
            cfg.max_rotation_deg,
        )
    }
}

/// The per-process folder of rendered query views. It is removed when the localization loop
/// ends, on an error too (an early `?` used to leave up to 25 MB of PNGs in the temp dir).
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn main() -> std::process::ExitCode {
    run(|| {
        let args = CommonArgs::parse();
        let cfg: Config = load_config(args.config.as_deref())?;
        let t0 = Instant::now();
        let info = RunInfo::start("plan_eval", &cfg, cfg.colmap_seed, args.quick);
        let out = args.out_dir("planning");
        let fe = |e: fif_report::ReportError| e.to_string();
        let mut runs = Vec::new();
        for r in &cfg.runs {
            find_runs(r, &mut runs)?;
        }
        if runs.is_empty() {
            return Err(format!(
                "no planned motions found under {} (run `just rrt` / `just trajopt` first)",
                cfg.runs
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let pointer = std::fs::read_to_string(&cfg.model).map_err(|e| {
            format!(
                "{}: {e} (run `just map-warehouse` first)",
                cfg.model.display()
            )
        })?;
        let model: ModelPointer = serde_json::from_str(&pointer)
            .map_err(|e| format!("{}: not a model pointer: {e}", cfg.model.display()))?;
        let model = SfmModel::load_cached(&model.dir, &model.key).ok_or_else(|| {
            format!(
                "{}: the model it names ({}) is missing or stale (run `just map-warehouse`)",
                cfg.model.display(),
                model.dir.display()
            )
        })?;
        let bridge = fif_colmap::open(cfg.colmap_seed).map_err(|e| e.to_string())?;
        let scene = Scene::warehouse(cfg.scene_seed);
        let camera = PinholeCamera::default();
        let reg_json = serde_json::to_string(&cfg.registration).map_err(|e| e.to_string())?;
        let pb = progress(runs.len(), "localizing");
        let scratch =
            Scratch(std::env::temp_dir().join(format!("fif-plan-eval-{}", std::process::id())));
        let mut rows: Vec<(PlannedRun, RunResult)> = Vec::new();
        for r in &runs {
            let text = std::fs::read(&r.poses_file)
                .map_err(|e| format!("{}: {e}", r.poses_file.display()))?;
            let stride = if r.planner == "trajopt" {
                cfg.trajopt_stride.max(1)
            } else {
                1
            };
            let key = content_hash(&[
                &text,
                model.key.as_bytes(),
                reg_json.as_bytes(),
                &(stride as u64).to_le_bytes(),
            ]);
            let dir = r.poses_file.parent().unwrap_or(Path::new("."));
            let cache = dir.join("localization.csv");
            let marker = dir.join("localization.key");
            let fresh = std::fs::read_to_string(&marker).ok().as_deref() == Some(key.as_str());
            // A planner that found no path writes a header only: no views to localize.
            let no_path = String::from_utf8_lossy(&text)
                .lines()
                .filter(|l| !l.trim().is_empty())
                .count()
                <= 1;
            let result = if no_path {
                RunResult {
                    registered: vec![],
                    inliers: vec![],
                    position_error: vec![],
                    rotation_error: vec![],
                }
            } else if cfg.cached_only && !(fresh && cache.exists()) {
                pb.inc(1);
                continue;
            } else if fresh && cache.exists() {
                let t = Table::read_csv(&cache).map_err(fe)?;
                RunResult {
                    registered: t
                        .f64_column("registered")
                        .map_err(fe)?
                        .iter()
                        .map(|v| *v > 0.5)
                        .collect(),
                    inliers: t
                        .f64_column("inliers")
                        .map_err(fe)?
                        .iter()
                        .map(|v| *v as u64)
                        .collect(),
                    position_error: t.f64_column("position_error_m").map_err(fe)?,
                    rotation_error: t.f64_column("rotation_error_deg").map_err(fe)?,
                }
            } else {
                let poses: Vec<_> = fif_sim::read_poses(&r.poses_file)
                    .map_err(|e| e.to_string())?
                    .into_iter()
                    .step_by(stride)
                    .collect();
                pb.set_message(format!("{}/{}/{}", r.config, r.landmarks, r.map));
                let regs = localize_views(
                    &bridge,
                    &model,
                    &scene,
                    &poses,
                    &camera,
                    &cfg.registration,
                    &scratch.0,
                    &|_, _| {},
                )
                .map_err(|e| format!("{}: {e}", r.poses_file.display()))?;
                let res = RunResult {
                    registered: regs.iter().map(|g| g.registered).collect(),
                    inliers: regs.iter().map(|g| g.num_inliers as u64).collect(),
                    position_error: regs.iter().map(|g| g.position_error_m).collect(),
                    rotation_error: regs.iter().map(|g| g.rotation_error_deg).collect(),
                };
                let n = regs.len();
                Table::new(vec![
                    (
                        "view",
                        Values::U64((0..n as u64).map(|i| i * stride as u64).collect()),
                    ),
                    (
                        "registered",
                        Values::U64(res.registered.iter().map(|&b| b as u64).collect()),
                    ),
                    ("inliers", Values::U64(res.inliers.clone())),
                    ("position_error_m", Values::F64(res.position_error.clone())),
                    (
                        "rotation_error_deg",
                        Values::F64(res.rotation_error.clone()),
                    ),
                ])
                .map_err(fe)?
                .write(dir, "localization")
                .map_err(fe)?;
                fif_core::io::write_atomic(&marker, key.as_bytes()).map_err(|e| e.to_string())?;
                res
            };
            rows.push((r.clone(), result));
            pb.inc(1);
        }
        pb.finish_and_clear();
        drop(scratch);

        // One row per run.
        let (mut planner, mut config, mut landmarks, mut map) = (vec![], vec![], vec![], vec![]);
        let (mut views, mut failures, mut rate, mut med_p, mut med_r) =
            (vec![], vec![], vec![], vec![], vec![]);
        for (r, res) in &rows {
            let n = res.registered.len();
            let fails = (0..n).filter(|&i| res.is_failure(i, &cfg)).count();
            planner.push(r.planner.clone());
            config.push(r.config.clone());
            landmarks.push(r.landmarks.clone());
            map.push(r.map.clone());
            views.push(n as u64);
            failures.push(fails as u64);
            rate.push(if n > 0 {
                100.0 * fails as f64 / n as f64
            } else {
                f64::NAN
            });
            let reg_p: Vec<f64> = (0..n)
                .filter(|&i| res.registered[i])
                .map(|i| res.position_error[i])
                .collect();
            let reg_r: Vec<f64> = (0..n)
                .filter(|&i| res.registered[i])
                .map(|i| res.rotation_error[i])
                .collect();
            med_p.push(fif_experiments::median_iqr(&reg_p).0);
            med_r.push(fif_experiments::median_iqr(&reg_r).0);
        }
        let mut summary = Table::new(vec![
            ("planner", Values::Str(planner)),
            ("config", Values::Str(config)),
            ("landmarks", Values::Str(landmarks)),
            ("map", Values::Str(map)),
            ("views", Values::U64(views)),
            ("failures", Values::U64(failures)),
            ("failure_rate_pct", Values::F64(rate)),
            ("median_position_error_m", Values::F64(med_p)),
            ("median_rotation_error_deg", Values::F64(med_r)),
        ])
        .map_err(fe)?;
        std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        summary.write(&out, "localization").map_err(fe)?;
        println!("{}", summary.to_markdown(3));

        // Cumulative error histograms per planner, one line per map (registered views; the
        // curves end below 100 % by the unregistered share).
        for planner in ["rrt", "trajopt"] {
            let (max_p, max_r, stem) = if planner == "rrt" {
                (1.0, 10.0, "rrt_loc_acc")
            } else {
                (0.5, 5.0, "traj_opt_acc")
            };
            let mut maps: Vec<String> = rows
                .iter()
                .filter(|(r, _)| r.planner == planner)
                .map(|(r, _)| r.map.clone())
                .collect();
            maps.sort();
            maps.dedup();
            if maps.is_empty() {
                continue;
            }
            for (what, max, label) in [
                ("pos", max_p, "position error (m)"),
                ("rot", max_r, "rotation error (deg)"),
            ] {
                let series: Vec<Series> = maps
                    .iter()
                    .map(|m| {
                        let mut v = Vec::new();
                        for (_, res) in rows
                            .iter()
                            .filter(|(r, _)| r.planner == planner && &r.map == m)
                        {
                            for i in 0..res.registered.len() {
                                let e = if what == "pos" {
                                    res.position_error[i]
                                } else {
                                    res.rotation_error[i]
                                };
                                v.push(if res.registered[i] { e } else { f64::INFINITY });
                            }
                        }
                        Series {
                            name: m.clone(),
                            points: cumulative(&v, max, 50),
                        }
                    })
                    .collect();
                line_chart(
                    &args.figures.join(format!("{stem}_{what}")),
                    &format!("{planner}: cumulative localization error"),
                    label,
                    "views (%)",
                    &series,
                )
                .map_err(fe)?;
            }
        }
        info.finish(&out, t0).map_err(fe)
    })
}
