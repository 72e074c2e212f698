//! Calibrate the paper-like warehouse on the mapping alone (issue 16, item 1): render the
//! paper-like survey ([`fif_scene::survey`]) of [`Scene::warehouse_paper_like`], map it with
//! COLMAP from the known poses, and print the landmark counts of `r2-a20` and `r1-a30` (target:
//! r2-a20 in 2,500-5,000, r1-a30 at 30-60 % of it), the views and the mapping time. Optionally
//! render preview views, draw a top view of the landmarks, and register a spot check of views
//! along the aisles (not a planner's output).
//!
//! ```text
//! FIF_VENV=.venv cargo run --release -p fif-colmap --example paper_warehouse -- \
//!     [--config try.toml] [--out out/paper-warehouse] [--previews] [--spot] [--spot-random N]
//!     [--dense] [--no-map]
//! ```
//! The TOML has optional tables `[scene]` (`fif_scene::PaperLikeParams`), `[survey]`
//! (`fif_scene::SurveyConfig`) and `[mapping]` (`fif_colmap::MappingConfig`), and an optional
//! `seed`; what is missing takes the frozen defaults. Each try's row is appended to
//! `<out>/calibration.jsonl`; models are cached under `<out>/models/<key>`. `--spot` registers 40
//! views along the aisles (both directions), `--spot-random N` N views on the lanes with random
//! headings. `--dense` maps the
//! dense warehouse with the same survey path instead (for the two-condition comparison).
#![allow(clippy::unwrap_used)]

use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use fif_colmap::{
    LandmarkFilter, MappingConfig, RegistrationOptions, content_key, localize_views,
    map_from_known_poses,
};
use fif_core::{PinholeCamera, Point3, Pose, Vector3};
use fif_render::{RenderOptions, render, write_png};
use fif_scene::{Condition, PaperLikeParams, Scene, SurveyConfig, survey_poses};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Try {
    seed: u64,
    scene: PaperLikeParams,
    survey: SurveyConfig,
    mapping: MappingConfig,
}

/// The mapping defaults for the survey: pairs within 8 m and 70 deg, 4096 SIFT features, one
/// thread (deterministic).
fn default_mapping() -> MappingConfig {
    MappingConfig {
        pair_max_distance: 8.0,
        pair_max_angle_deg: 70.0,
        max_features: 4096,
        threads: 1,
        ..MappingConfig::default()
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let value = |f: &str| {
        args.iter()
            .position(|a| a == f)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let out = PathBuf::from(value("--out").unwrap_or_else(|| "out/paper-warehouse".into()));
    let mut t = Try {
        mapping: default_mapping(),
        ..Try::default()
    };
    let mut config_text = String::new();
    if let Some(path) = value("--config") {
        config_text = std::fs::read_to_string(&path).unwrap();
        let v: toml::Value = toml::from_str(&config_text).unwrap();
        // Missing tables keep the defaults above (the mapping default is the survey's).
        if let Some(s) = v.get("seed") {
            t.seed = s.as_integer().unwrap() as u64;
        }
        if let Some(s) = v.get("scene") {
            t.scene = s.clone().try_into().unwrap();
        }
        if let Some(s) = v.get("survey") {
            t.survey = s.clone().try_into().unwrap();
        }
        if let Some(s) = v.get("mapping") {
            let mut m: MappingConfig = s.clone().try_into().unwrap();
            if s.get("threads").is_none() {
                m.threads = 1;
            }
            t.mapping = m;
        }
    }
    let dense = flag("--dense");
    let condition = if dense {
        Condition::Dense
    } else {
        Condition::PaperLike
    };
    std::fs::create_dir_all(&out).unwrap();
    let scene = if dense {
        Scene::warehouse(t.seed)
    } else {
        Scene::warehouse_paper_like(t.seed, &t.scene)
    };
    let poses = survey_poses(&scene, &t.survey);
    let cam = PinholeCamera::default();
    // The scene's code is part of the model's identity: bump when textures or layout change.
    const SCENE_CODE: &str = "paper-like-4";
    let params_json = serde_json::to_string(&(&t.scene, &t.survey, dense, SCENE_CODE)).unwrap();
    let key = content_key(&[params_json.as_bytes()]);
    let label = format!("warehouse-{}-{}-{key}", condition.name(), t.seed);
    println!(
        "{label}: {} boxes, {} survey views ({} passes)",
        scene.boxes().len(),
        poses.len(),
        t.survey.heights.len()
    );
    if flag("--previews") {
        previews(
            &scene,
            &poses,
            &cam,
            &out.join(format!("previews-{}-{key}", condition.name())),
        );
    }
    if flag("--no-map") {
        return;
    }
    let bridge = fif_colmap::open(0).unwrap();
    let dir = out.join("models").join(&label);
    let t0 = Instant::now();
    let model = map_from_known_poses(
        &bridge,
        &scene,
        &label,
        &poses,
        &cam,
        &t.mapping,
        &dir,
        &|s| println!("  {s}"),
    )
    .unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let r2 = LandmarkFilter::R2_A20.apply(&model.landmarks);
    let r1 = LandmarkFilter::R1_A30.apply(&model.landmarks);
    let ratio = r1.len() as f64 / r2.len().max(1) as f64;
    let in_range = (2500..=5000).contains(&r2.len()) && (0.3..=0.6).contains(&ratio);
    println!(
        "views {} pairs {} verified {} | all {} r2-a20 {} r1-a30 {} ratio {:.3} | render {:.0} s colmap {:.0} s | target {}",
        model.num_images,
        model.num_pairs,
        model.num_verified_pairs,
        model.landmarks.len(),
        r2.len(),
        r1.len(),
        ratio,
        model.render_seconds,
        model.colmap_seconds,
        if in_range { "MET" } else { "missed" }
    );
    let row = serde_json::json!({
        "label": label, "condition": condition.name(), "seed": t.seed,
        "scene": t.scene, "survey": t.survey, "mapping": t.mapping,
        "config": config_text,
        "views": model.num_images, "pairs": model.num_pairs,
        "verified_pairs": model.num_verified_pairs, "all": model.landmarks.len(),
        "r2_a20": r2.len(), "r1_a30": r1.len(), "ratio": ratio,
        "render_s": model.render_seconds, "colmap_s": model.colmap_seconds,
        "wall_s": wall, "in_range": in_range,
    });
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(out.join("calibration.jsonl"))
        .unwrap();
    writeln!(f, "{row}").unwrap();
    top_view(
        &scene,
        &r2,
        &r1,
        &poses,
        &out.join(format!("top-{}-{key}.png", condition.name())),
    );
    fif_colmap::write_landmarks_csv(&dir.join("r2-a20.csv"), &r2).unwrap();
    fif_colmap::write_landmarks_csv(&dir.join("r1-a30.csv"), &r1).unwrap();
    if flag("--spot") {
        let poses = aisle_views(&scene, &t.survey);
        spot_check(&bridge, &model, &scene, &poses, &cam, &dir.join("spot"));
    }
    if let Some(n) = value("--spot-random") {
        let poses = random_heading_views(&scene, &t.survey, n.parse().unwrap());
        spot_check(
            &bridge,
            &model,
            &scene,
            &poses,
            &cam,
            &dir.join("spot-random"),
        );
    }
}

/// A few views: the first of every lane of the first pass, and a plain wall, a floor, a
/// ceiling-ward view.
fn previews(scene: &Scene, poses: &[Pose], cam: &PinholeCamera, dir: &std::path::Path) {
    std::fs::create_dir_all(dir).unwrap();
    let opts = RenderOptions {
        supersample: 1,
        ..RenderOptions::default()
    };
    let mut picks: Vec<(String, Pose)> = [0usize, 12, 31, 45, 70, 100, 140, 200]
        .iter()
        .filter_map(|&i| poses.get(i).map(|p| (format!("survey_{i:03}"), *p)))
        .collect();
    let look = |eye: [f64; 3], fwd: [f64; 3]| {
        Pose::looking(Point3::from(eye), Vector3::from(fwd), -Vector3::z()).unwrap()
    };
    picks.push((
        "plain_end_wall".into(),
        look([46.0, 24.0, 2.5], [1.0, 0.0, 0.0]),
    ));
    picks.push(("floor".into(), look([30.0, 24.0, 2.0], [0.3, 0.2, -1.0])));
    picks.push((
        "aisle_oblique".into(),
        look([10.0, 9.0, 2.5], [1.0, -0.6, -0.1]),
    ));
    for (name, pose) in picks {
        let img = render(scene, cam, &pose, &opts).unwrap();
        write_png(dir.join(format!("{name}.png")), &img).unwrap();
    }
    println!("previews in {}", dir.display());
}

/// A 20 px/m top view (x right, y up): box footprints grey (darker = taller), r2-a20 landmarks
/// blue, those also in r1-a30 red, survey positions green.
fn top_view(
    scene: &Scene,
    r2: &[fif_colmap::ColmapLandmark],
    r1: &[fif_colmap::ColmapLandmark],
    poses: &[Pose],
    path: &std::path::Path,
) {
    let s = 20.0;
    let (w, h) = (1040u32, 640u32);
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    let put = |x: f64, y: f64, c: [u8; 3], rgb: &mut Vec<u8>| {
        let (px, py) = ((x + 1.0) * s, (31.0 - y) * s);
        if px >= 0.0 && py >= 0.0 && (px as u32) < w && (py as u32) < h {
            let i = 3 * (py as usize * w as usize + px as usize);
            rgb[i..i + 3].copy_from_slice(&c);
        }
    };
    for b in scene.boxes() {
        if b.max[2] <= 0.0 || b.min[2] >= 9.0 {
            continue; // floor, ceiling
        }
        let g = (235.0 - 8.0 * b.max[2].min(9.0)) as u8;
        let mut x = b.min[0];
        while x <= b.max[0] {
            let mut y = b.min[1];
            while y <= b.max[1] {
                put(x, y, [g, g, g], &mut rgb);
                y += 0.025;
            }
            x += 0.025;
        }
    }
    // Landmarks as 2x2 px dots.
    let dot = |x: f64, y: f64, c: [u8; 3], rgb: &mut Vec<u8>| {
        for (dx, dy) in [(0.0, 0.0), (0.05, 0.0), (0.0, 0.05), (0.05, 0.05)] {
            put(x + dx, y + dy, c, rgb);
        }
    };
    for l in r2 {
        dot(l.position.x, l.position.y, [40, 80, 220], &mut rgb);
    }
    for l in r1 {
        dot(l.position.x, l.position.y, [220, 40, 40], &mut rgb);
    }
    for p in poses {
        put(p.translation.x, p.translation.y, [0, 160, 0], &mut rgb);
    }
    let img = fif_render::Image {
        width: w,
        height: h,
        rgb,
        depth: vec![0.0; (w * h) as usize],
    };
    write_png(path, &img).unwrap();
    println!("top view {}", path.display());
}

/// Views along the aisles that the survey did not take: every lane, offset 0.7 m sideways,
/// 2.5 m high, every 10 m, heading along the lane in both directions (with a 10 deg sideways
/// glance), 6 deg down.
fn aisle_views(scene: &Scene, survey: &SurveyConfig) -> Vec<Pose> {
    let mut poses = Vec::new();
    for (i, &y) in survey.lanes.iter().enumerate() {
        let mut x = survey.x_range[0] + 2.0 + i as f64;
        while x < survey.x_range[1] - 2.0 {
            for (sgn, glance) in [(1.0f64, 10f64), (-1.0, -10.0)] {
                let yaw = if sgn > 0.0 { 0.0 } else { std::f64::consts::PI } + glance.to_radians();
                let eye = Vector3::new(x, y + 0.7, 2.5);
                if scene.signed_distance(&eye) < 0.5 {
                    continue;
                }
                let fwd = Vector3::new(yaw.cos(), yaw.sin(), -0.1);
                poses.push(Pose::looking(Point3::from(eye), fwd, -Vector3::z()).unwrap());
            }
            x += 10.0;
        }
    }
    poses
}

/// `n` views at seeded random places on the lanes (x uniform along the lane, within 1 m of
/// its centre line, 2.0-3.0 m high) with a uniformly random heading, level (like a planner's
/// yaw that ignores information).
fn random_heading_views(scene: &Scene, survey: &SurveyConfig, n: usize) -> Vec<Pose> {
    let mut h = 0x5EED_u64;
    let mut next = || {
        h = h.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = h;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut poses = Vec::new();
    while poses.len() < n {
        let lane = survey.lanes[(next() * survey.lanes.len() as f64) as usize % survey.lanes.len()];
        let x = survey.x_range[0] + next() * (survey.x_range[1] - survey.x_range[0]);
        let eye = Vector3::new(x, lane + 2.0 * next() - 1.0, 2.0 + next());
        let yaw = std::f64::consts::TAU * next();
        if scene.signed_distance(&eye) < 0.5 {
            continue;
        }
        let fwd = Vector3::new(yaw.cos(), yaw.sin(), -0.1);
        poses.push(Pose::looking(Point3::from(eye), fwd, -Vector3::z()).unwrap());
    }
    poses
}

/// Register `poses` (rendered) and report how many fail the paper's rule (not registered, or
/// > 0.5 m / 10 deg), with the default protocol (`tracks`, 4 px, 30 inliers, ratio 0.25).
fn spot_check(
    bridge: &fif_colmap::Bridge,
    model: &fif_colmap::SfmModel,
    scene: &Scene,
    poses: &[Pose],
    cam: &PinholeCamera,
    dir: &std::path::Path,
) {
    let opts = RegistrationOptions::default();
    let t0 = Instant::now();
    let regs = localize_views(bridge, model, scene, poses, cam, &opts, dir, &|_, _| {}).unwrap();
    let fails = regs.iter().filter(|r| r.is_failure(0.5, 10.0)).count();
    for (p, r) in poses.iter().zip(&regs) {
        println!(
            "  spot ({:5.1}, {:5.1}) yaw {:4.0}: matches {:4} inliers {:4} ratio {:.2} {} err {:.3} m {:.2} deg",
            p.translation.x,
            p.translation.y,
            p.optical_axis().y.atan2(p.optical_axis().x).to_degrees(),
            r.num_matches,
            r.num_inliers,
            r.inlier_ratio,
            r.rejected_by.name(),
            r.position_error_m,
            r.rotation_error_deg
        );
    }
    println!(
        "spot check: {fails} of {} views fail ({:.0} %), {:.1} s per view",
        regs.len(),
        100.0 * fails as f64 / regs.len().max(1) as f64,
        t0.elapsed().as_secs_f64() / regs.len().max(1) as f64
    );
}
