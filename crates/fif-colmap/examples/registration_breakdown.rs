//! Where a planned view's localization time goes (issue 25, item 1), in both warehouse
//! conditions: the render (ray casting, then PNG writing, in Rust) and, inside the bridge,
//! reading the image, SIFT extraction, the candidate points (landmark filter and frustum prior),
//! matching, pose estimation (LO-RANSAC and refinement) and the rest (loading the descriptor
//! bank once per batch, reseeding, bookkeeping).
//!
//! Reads each condition's model (`results/warehouse/[paper-like/]model.json`), an evenly spaced
//! sample of the camera poses of the committed RRT* runs on r2-a20 (every k-th of all of them, in
//! sorted folder order) and plan_eval's registration options (`experiments/config/plan_eval.toml`,
//! the set's filter added). Each view is rendered and registered by the protocol's own call
//! (`register_images`, its per-view time), then registered again by `tools/registration_profile.py`,
//! which calls the same bridge function in the same batches with each step timed; the two
//! passes' outcomes (features, matches, inliers) are compared, so that the breakdown is of the
//! protocol's computation. Writes `results/registration/breakdown.{md,csv}`.
//!
//! ```text
//! FIF_VENV=.venv cargo run --release -p fif-colmap --example registration_breakdown [VIEWS]
//! ```
#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use fif_colmap::{LandmarkFilter, RegistrationOptions, SfmModel, register_images};
use fif_core::{PinholeCamera, Pose};
use fif_scene::{Condition, Scene};

/// Views per condition (the command line may give another number).
const VIEWS: usize = 60;

/// `n` poses evenly spaced over `all`.
fn spread(all: &[Pose], n: usize) -> Vec<Pose> {
    assert!(
        all.len() >= n,
        "{} planned poses, fewer than {n}",
        all.len()
    );
    (0..n).map(|k| all[k * all.len() / n]).collect()
}

/// The mean of the profile's field `key` over its views.
fn mean(views: &[serde_json::Value], key: &str) -> f64 {
    views.iter().map(|v| v[key].as_f64().unwrap()).sum::<f64>() / views.len() as f64
}

/// One condition's row: the step means (s per view) and the outcome agreement.
struct Breakdown {
    condition: &'static str,
    views: usize,
    points: usize,
    ray_cast_s: f64,
    png_s: f64,
    steps: Vec<(&'static str, f64)>,
    profiled_s: f64,
    protocol_s: f64,
    identical: usize,
}

/// The profile's steps, in the order of a registration.
const STEPS: [(&str, &str); 7] = [
    ("read", "reading the PNG"),
    ("extract", "SIFT extraction"),
    ("candidates", "candidate points (filter, frustum prior)"),
    ("match", "matching (tracks, ratio test)"),
    ("estimate", "pose estimation (LO-RANSAC, refinement)"),
    ("load", "descriptor bank and filter (once per batch)"),
    ("other", "the rest (reseeding, bookkeeping)"),
];

fn run_condition(
    root: &Path,
    condition: &'static str,
    n: usize,
    bridge: &fif_colmap::Bridge,
    opts: &RegistrationOptions,
) -> Breakdown {
    let (scene_condition, pointer, runs, skip) = match condition {
        "paper-like" => (
            Condition::PaperLike,
            "results/warehouse/paper-like/model.json",
            "results/planning/rrt/paper-like",
            "",
        ),
        _ => (
            Condition::Dense,
            "results/warehouse/model.json",
            "results/planning/rrt",
            "paper-like",
        ),
    };
    let pointer: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join(pointer)).unwrap()).unwrap();
    let dir = root.join(pointer["dir"].as_str().unwrap());
    let model = SfmModel::load_cached(&dir, pointer["key"].as_str().unwrap())
        .expect("the model (run `just map-warehouse`)");
    let scene = Scene::warehouse_with(0, scene_condition);
    let views = spread(&common::planned_poses(&root.join(runs), skip), n);
    let camera = PinholeCamera::default();
    let scratch =
        std::env::temp_dir().join(format!("fif-breakdown-{condition}-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();

    // The render, its two parts timed apart.
    let render_opts = fif_render::RenderOptions::default();
    let (mut ray_cast_s, mut png_s) = (0.0, 0.0);
    let mut images = Vec::new();
    for (k, pose) in views.iter().enumerate() {
        let path = scratch.join(format!("query_{k:05}.png"));
        let t = Instant::now();
        let img = fif_render::render(&scene, &camera, pose, &render_opts).unwrap();
        ray_cast_s += t.elapsed().as_secs_f64();
        let t = Instant::now();
        fif_render::write_png(&path, &img).unwrap();
        png_s += t.elapsed().as_secs_f64();
        images.push(path.display().to_string());
    }

    // The protocol's call.
    let protocol =
        register_images(bridge, &model, &images, &views, &camera, opts, &|_, _| {}).unwrap();

    // The same registrations, each step timed, by the profile script.
    let manifest = serde_json::json!({
        "bridge": root.join("crates/fif-colmap/python/fif_colmap_bridge.py"),
        "model_dir": model.dir,
        "cam": [camera.fx, camera.fy, camera.cx, camera.cy, camera.width, camera.height],
        "options": {
            "matcher": opts.matcher.name(),
            "frustum_prior": opts.frustum_prior,
            "max_model_images": opts.max_model_images,
            "ratio": opts.ratio,
            "max_distance": opts.max_distance,
            "max_error_px": opts.max_error_px,
            "threads": opts.threads,
            "max_features": opts.max_features,
            "landmark_filter": opts.landmark_filter,
        },
        "batch": opts.batch,
        "seed": 0,
        "images": images,
        "priors": views.iter().map(fif_colmap::cam_from_world_rows).collect::<Vec<_>>(),
    });
    let manifest_path = scratch.join("manifest.json");
    std::fs::write(&manifest_path, manifest.to_string()).unwrap();
    let python = bridge.env().venv.join("bin/python");
    let out = std::process::Command::new(&python)
        .arg(root.join("tools/registration_profile.py"))
        .arg(&manifest_path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        python.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let profile: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(profile.len(), views.len());
    let identical = profile
        .iter()
        .zip(&protocol)
        .filter(|(p, r)| {
            p["num_features"].as_u64() == Some(r.num_features as u64)
                && p["num_matches"].as_u64() == Some(r.num_matches as u64)
                && p["num_inliers"].as_u64() == Some(r.num_inliers as u64)
        })
        .count();
    let _ = std::fs::remove_dir_all(&scratch);
    let n = views.len() as f64;
    Breakdown {
        condition,
        views: views.len(),
        points: model.landmarks.len(),
        ray_cast_s: ray_cast_s / n,
        png_s: png_s / n,
        steps: STEPS.iter().map(|(k, _)| (*k, mean(&profile, k))).collect(),
        profiled_s: mean(&profile, "total"),
        protocol_s: protocol.iter().map(|r| r.seconds).sum::<f64>() / n,
        identical,
    }
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("VIEWS: a number"))
        .unwrap_or(VIEWS);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cfg: toml::Value = toml::from_str(
        &std::fs::read_to_string(root.join("experiments/config/plan_eval.toml")).unwrap(),
    )
    .unwrap();
    let mut opts: RegistrationOptions = cfg["registration"].clone().try_into().unwrap();
    opts.landmark_filter = Some(LandmarkFilter::R2_A20);
    let bridge = fif_colmap::open(0).unwrap();
    let rows: Vec<Breakdown> = ["paper-like", "dense"]
        .into_iter()
        .map(|c| run_condition(&root, c, n, &bridge, &opts))
        .collect();

    let mut csv = String::from(
        "condition,views,model_points,ray_cast_s,png_s,read_s,extract_s,candidates_s,match_s,\
         estimate_s,load_s,other_s,registration_profiled_s,registration_protocol_s,identical_outcomes\n",
    );
    for r in &rows {
        let steps: Vec<String> = r.steps.iter().map(|(_, s)| format!("{s:.6}")).collect();
        csv.push_str(&format!(
            "{},{},{},{:.6},{:.6},{},{:.6},{:.6},{}\n",
            r.condition,
            r.views,
            r.points,
            r.ray_cast_s,
            r.png_s,
            steps.join(","),
            r.profiled_s,
            r.protocol_s,
            r.identical
        ));
    }
    let ms = |s: f64| format!("{:.1}", s * 1e3);
    let pct = |s: f64, total: f64| format!("{:.0} %", 100.0 * s / total);
    let mut md = format!(
        "# Where a planned view's localization time goes\n\n\
         `cargo run --release -p fif-colmap --example registration_breakdown {n}` at {}, on {}: \
         {n} views per condition, evenly spaced over the committed RRT* paths on r2-a20, \
         registered with plan_eval's options (matcher `{}`, {} threads, batches of {}). \
         Milliseconds per view; the share is of the render plus the protocol's registration.\n\n\
         | step | {} | {} |\n|---|---:|---:|\n",
        fif_report::provenance::git_revision(),
        fif_report::provenance::machine(),
        opts.matcher.name(),
        opts.threads,
        opts.batch,
        rows[0].condition,
        rows[1].condition
    );
    let total = |r: &Breakdown| r.ray_cast_s + r.png_s + r.protocol_s;
    let line = |label: &str, f: &dyn Fn(&Breakdown) -> f64| {
        format!(
            "| {label} | {} ({}) | {} ({}) |\n",
            ms(f(&rows[0])),
            pct(f(&rows[0]), total(&rows[0])),
            ms(f(&rows[1])),
            pct(f(&rows[1]), total(&rows[1]))
        )
    };
    md.push_str(&line("render: ray casting", &|r| r.ray_cast_s));
    md.push_str(&line("render: PNG writing", &|r| r.png_s));
    for (k, (_, label)) in STEPS.iter().enumerate() {
        md.push_str(&line(label, &|r| r.steps[k].1));
    }
    md.push_str(&line("registration, profiled (sum of the above)", &|r| {
        r.profiled_s
    }));
    md.push_str(&line("registration, the protocol's own call", &|r| {
        r.protocol_s
    }));
    md.push_str(&format!(
        "\nThe profiled pass repeats the protocol's registrations (same bridge function, options, \
         batches and seeds) with each step timed; its outcomes (features, matches, inliers) are \
         the protocol's in {} of {} paper-like and {} of {} dense views. Model points: {} \
         paper-like, {} dense.\n",
        rows[0].identical,
        rows[0].views,
        rows[1].identical,
        rows[1].views,
        rows[0].points,
        rows[1].points
    ));
    let dir = root.join("results/registration");
    std::fs::create_dir_all(&dir).unwrap();
    fif_core::io::write_atomic_own(&dir.join("breakdown.csv"), csv.as_bytes()).unwrap();
    fif_core::io::write_atomic_own(&dir.join("breakdown.md"), md.as_bytes()).unwrap();
    print!("{md}");
}
