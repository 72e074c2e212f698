//! The registration protocol, compared on a fixed set of planned views (issue 16, item 2).
//!
//! Maps the warehouse with the survey of `experiments/config/map_warehouse.toml` (read from that
//! file; `threads` overridden, 1 by default: deterministic), renders the camera poses of four
//! committed planned motions (RRT* top/r2-a20 No Info and GP-det: every vertex of the final
//! path; trajectory optimisation bottom/r2-a20 No Info and GP-det: every 10th sample, 1 s, as
//! `plan_eval` localizes them), and registers every view with each matcher. Writes
//! `results/registration/matchers.csv` (one row per view and matcher) and
//! `results/registration/summary.{csv,md}` (mean / median inliers, failures at 25 / 30 / 35
//! minimum inliers, time per view, and per view whether the chosen matcher found at least as
//! many inliers as each alternative).
//!
//! ```text
//! FIF_VENV=.venv cargo run --release -p fif-colmap --example registration_protocol -- \
//!     [--map-threads 1] [--map-only] [--cache out/cache/registration] [--out results/registration]
//! ```
//! `--map-only` maps (or loads the cached model) and prints the mapping time and a digest of the
//! points, for the determinism check: two mappings in fresh cache folders print the same digest.
#![allow(clippy::unwrap_used)]

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fif_colmap::{
    MappingConfig, Matcher, Registration, RegistrationOptions, SfmModel, exploration_poses,
    map_from_known_poses, register_images, render_views,
};
use fif_core::{PinholeCamera, Pose};
use fif_scene::Scene;

/// The planned motions whose views make the fixed set: (run folder, stride).
const RUNS: [(&str, usize); 4] = [
    ("results/planning/rrt/top/r2-a20/no-info", 1),
    ("results/planning/rrt/top/r2-a20/gp-det", 1),
    ("results/planning/trajopt/bottom/r2-a20/no-info", 10),
    ("results/planning/trajopt/bottom/r2-a20/gp-det", 10),
];

/// The compared configurations: a label, the matcher and whether the frustum prior is on.
/// `medoid-all` is the former protocol exactly (one medoid per point, every point).
const CONFIGS: [(&str, Matcher, bool); 4] = [
    ("medoid-all", Matcher::Medoid, false),
    ("medoid", Matcher::Medoid, true),
    ("tracks", Matcher::Tracks, true),
    ("colmap", Matcher::Colmap, true),
];

/// The matcher the protocol uses (RegistrationOptions' default).
const CHOSEN: &str = "tracks";

const FLOORS: [usize; 3] = [25, 30, 35];

struct Args {
    map_threads: usize,
    map_only: bool,
    cache: PathBuf,
    out: PathBuf,
    configs: Vec<String>,
}

fn parse_args() -> Args {
    let mut a = Args {
        map_threads: 1,
        map_only: false,
        cache: PathBuf::from("out/cache/registration"),
        out: PathBuf::from("results/registration"),
        configs: CONFIGS.iter().map(|c| c.0.to_string()).collect(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        match k.as_str() {
            "--map-threads" => a.map_threads = it.next().unwrap().parse().unwrap(),
            "--map-only" => a.map_only = true,
            "--cache" => a.cache = PathBuf::from(it.next().unwrap()),
            "--out" => a.out = PathBuf::from(it.next().unwrap()),
            "--configs" => {
                a.configs = it.next().unwrap().split(',').map(str::to_string).collect();
            }
            other => panic!("unknown argument {other}"),
        }
    }
    a
}

/// The workspace root (the example runs from anywhere).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scene_seed`, `colmap_seed` and `[mapping]` of the warehouse mapping stage's config.
fn warehouse_config() -> (u64, u64, MappingConfig) {
    let path = root().join("experiments/config/map_warehouse.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let v: toml::Table = text.parse().unwrap();
    let int = |k: &str| v.get(k).and_then(|x| x.as_integer()).unwrap_or(0) as u64;
    let mapping: MappingConfig = v
        .get("mapping")
        .cloned()
        .map(|m| m.try_into().unwrap())
        .unwrap_or_default();
    (int("scene_seed"), int("colmap_seed"), mapping)
}

/// FNV-1a of every landmark's position bits, in order.
fn digest(model: &SfmModel) -> String {
    let bytes: Vec<u8> = model
        .landmarks
        .iter()
        .flat_map(|l| {
            [l.position.x, l.position.y, l.position.z]
                .into_iter()
                .flat_map(|c| c.to_bits().to_le_bytes())
        })
        .collect();
    fif_colmap::content_key(&[&bytes])
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

fn main() {
    let args = parse_args();
    let (scene_seed, colmap_seed, mut mapping) = warehouse_config();
    mapping.threads = args.map_threads;
    let bridge = fif_colmap::open(colmap_seed).unwrap();
    let scene = Scene::warehouse(scene_seed);
    let camera = PinholeCamera::default();
    let poses = exploration_poses(&scene, &mapping).unwrap();
    let dir = args
        .cache
        .join(format!("warehouse-{scene_seed}-t{}", args.map_threads));
    let t0 = Instant::now();
    let model = map_from_known_poses(
        &bridge,
        &scene,
        &format!("warehouse-{scene_seed}"),
        &poses,
        &camera,
        &mapping,
        &dir,
        &|s| println!("  {s}"),
    )
    .unwrap();
    println!(
        "model {}: {} views, {} points, digest {}, render {:.1} s, COLMAP {:.1} s (this call {:.1} s), map threads {}",
        dir.display(),
        model.num_images,
        model.landmarks.len(),
        digest(&model),
        model.render_seconds,
        model.colmap_seconds,
        t0.elapsed().as_secs_f64(),
        args.map_threads
    );
    if args.map_only {
        return;
    }

    // The fixed views.
    let mut views: Vec<(String, usize, Pose)> = Vec::new();
    for (run, stride) in RUNS {
        let dir = root().join(run);
        let file = ["path_poses.csv", "traj_poses.csv"]
            .into_iter()
            .map(|f| dir.join(f))
            .find(|p| p.exists())
            .unwrap();
        let ps = fif_sim::read_poses(&file).unwrap();
        let label = run.trim_start_matches("results/planning/").to_string();
        for (k, p) in ps.into_iter().enumerate().step_by(stride) {
            views.push((label.clone(), k, p));
        }
    }
    let view_dir = args.cache.join("views");
    std::fs::create_dir_all(&view_dir).unwrap();
    let truth: Vec<Pose> = views.iter().map(|v| v.2).collect();
    let names = render_views(&scene, &camera, &truth, &view_dir, "view").unwrap();
    let paths: Vec<String> = names
        .iter()
        .map(|n| view_dir.join(n).display().to_string())
        .collect();
    println!("{} views rendered into {}", views.len(), view_dir.display());

    let mut results: Vec<(&str, Vec<Registration>)> = Vec::new();
    for (label, matcher, prior) in CONFIGS {
        if !args.configs.iter().any(|c| c == label) {
            continue;
        }
        let opts = RegistrationOptions {
            matcher,
            frustum_prior: prior,
            threads: 1,
            ..RegistrationOptions::default()
        };
        let t = Instant::now();
        let regs = register_images(&bridge, &model, &paths, &truth, &camera, &opts, &|d, n| {
            eprint!("\r  {label}: {d}/{n}")
        })
        .unwrap();
        eprintln!();
        println!(
            "{label}: {:.1} s ({:.2} s per view)",
            t.elapsed().as_secs_f64(),
            t.elapsed().as_secs_f64() / views.len() as f64
        );
        results.push((label, regs));
    }

    // One row per view and matcher.
    let mut csv = String::from(
        "run,view,matcher,frustum_prior,features,matches,inliers,inlier_points,inlier_ratio,model_images,rejected_by,registered,position_error_m,rotation_error_deg,failure,seconds\n",
    );
    for (label, regs) in &results {
        let prior = CONFIGS.iter().find(|c| c.0 == *label).unwrap().2;
        for ((run, k, _), r) in views.iter().zip(regs) {
            let _ = writeln!(
                csv,
                "{run},{k},{label},{},{},{},{},{},{:.4},{},{},{},{},{},{},{:.3}",
                prior as u8,
                r.num_features,
                r.num_matches,
                r.num_inliers,
                r.num_inlier_points,
                r.inlier_ratio,
                r.num_model_images,
                r.rejected_by.name(),
                r.registered as u8,
                r.position_error_m,
                r.rotation_error_deg,
                r.is_failure(0.5, 10.0) as u8,
                r.seconds
            );
        }
    }
    let out = root().join(&args.out);
    std::fs::create_dir_all(&out).unwrap();
    fif_core::io::write_atomic(&out.join("matchers.csv"), csv.as_bytes()).unwrap();

    // The summary: one row per matcher.
    let chosen = results.iter().find(|r| r.0 == CHOSEN).map(|r| &r.1);
    let mut rows: Vec<Vec<String>> = Vec::new();
    for (label, regs) in &results {
        let inl: Vec<f64> = regs.iter().map(|r| r.num_inliers as f64).collect();
        let mean = inl.iter().sum::<f64>() / inl.len().max(1) as f64;
        let pts: Vec<f64> = regs.iter().map(|r| r.num_inlier_points as f64).collect();
        let mut row = vec![
            label.to_string(),
            regs.len().to_string(),
            format!("{mean:.1}"),
            format!("{:.1}", median(&inl)),
            format!("{:.1}", pts.iter().sum::<f64>() / pts.len().max(1) as f64),
            format!("{:.1}", median(&pts)),
        ];
        for f in FLOORS {
            let n = regs
                .iter()
                .filter(|r| r.is_failure_at(f, 0.25, 0.5, 10.0))
                .count();
            row.push(n.to_string());
        }
        let rejected_ratio = regs
            .iter()
            .filter(|r| r.rejected_by == fif_colmap::Rejection::MinRatio)
            .count();
        let wrong = regs
            .iter()
            .filter(|r| r.registered && r.is_failure(0.5, 10.0))
            .count();
        row.push(rejected_ratio.to_string());
        row.push(wrong.to_string());
        let secs: Vec<f64> = regs.iter().map(|r| r.seconds).collect();
        row.push(format!(
            "{:.2}",
            secs.iter().sum::<f64>() / secs.len().max(1) as f64
        ));
        // Views where the chosen matcher has at least as many inliers (distinct inlier points)
        // as this one, over all views and over the weak views (the former protocol's inliers
        // below 40, where the acceptance floor decides).
        let weak: Vec<bool> = results
            .iter()
            .find(|r| r.0 == "medoid-all")
            .map(|r| r.1.iter().map(|g| g.num_inliers < 40).collect())
            .unwrap_or_else(|| vec![true; regs.len()]);
        for (only_weak, by_points) in [(false, false), (false, true), (true, false)] {
            row.push(match chosen {
                Some(c) => {
                    let pairs: Vec<(&Registration, &Registration)> = c
                        .iter()
                        .zip(regs.iter())
                        .zip(&weak)
                        .filter(|(_, w)| !only_weak || **w)
                        .map(|(p, _)| p)
                        .collect();
                    let ge = pairs
                        .iter()
                        .filter(|(a, b)| {
                            if by_points {
                                a.num_inlier_points >= b.num_inlier_points
                            } else {
                                a.num_inliers >= b.num_inliers
                            }
                        })
                        .count();
                    format!("{ge}/{}", pairs.len())
                }
                None => "-".into(),
            });
        }
        let weak_inl: Vec<f64> = regs
            .iter()
            .zip(&weak)
            .filter(|(_, w)| **w)
            .map(|(r, _)| r.num_inliers as f64)
            .collect();
        row.push(format!(
            "{:.1}",
            weak_inl.iter().sum::<f64>() / weak_inl.len().max(1) as f64
        ));
        rows.push(row);
    }
    let header = [
        "matcher",
        "views",
        "mean_inliers",
        "median_inliers",
        "mean_inlier_points",
        "median_inlier_points",
        "failures_min25",
        "failures_min30",
        "failures_min35",
        "rejected_min_ratio_at30",
        "accepted_wrong_at30",
        "seconds_per_view",
        "chosen_ge_inliers",
        "chosen_ge_inlier_points",
        "chosen_ge_inliers_weak",
        "mean_inliers_weak",
    ];
    let mut scsv = header.join(",") + "\n";
    let mut md = format!(
        "# Registration protocol: matchers on {} fixed planned views\n\n\
         Views: {}. Warehouse model: {} points ({} mapping views, map threads {}). \
         Failure: not registered (4 px, min inliers, inlier ratio >= 0.25) or error > 0.5 m / 10 deg. \
         Chosen matcher: `{CHOSEN}`; `chosen_ge_*`: views where it has at least as many inliers \
         (distinct inlier 3D points; `_weak`: on the views where `medoid-all` has fewer than 40 \
         inliers, where the acceptance floor decides; `mean_inliers_weak` their mean).\n\n\
         Matchers: `medoid-all` the former protocol (one medoid descriptor per point, all points); \
         `medoid` the same bank restricted to the points in the frustum of the view's pose; \
         `tracks` every observation's descriptor of the points in that frustum, ratio test against \
         the nearest descriptor of a different point, point-level mutual check; `colmap` COLMAP's \
         SIFT matching (ratio 0.8, max distance 0.7, cross check) and two-view verification against \
         the (at most 60) mapping images that saw the most of the view's frustum from within 60 deg \
         and a 2x distance ratio, then the verified matches to triangulated keypoints. All: COLMAP's \
         LO-RANSAC absolute pose at 4 px with refinement, fixed intrinsics, seeded. \
         `seconds_per_view` is wall time on the shared 2-core machine (other jobs running), \
         extraction included.\n\n| {} |\n|{}|\n",
        views.len(),
        RUNS.iter()
            .map(|r| format!("{} (stride {})", r.0, r.1))
            .collect::<Vec<_>>()
            .join(", "),
        model.landmarks.len(),
        model.num_images,
        args.map_threads,
        header.join(" | "),
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|"),
    );
    for r in &rows {
        scsv += &(r.join(",") + "\n");
        md += &format!("| {} |\n", r.join(" | "));
    }
    fif_core::io::write_atomic(&out.join("summary.csv"), scsv.as_bytes()).unwrap();
    fif_core::io::write_atomic(&out.join("summary.md"), md.as_bytes()).unwrap();
    println!("{md}");
}
