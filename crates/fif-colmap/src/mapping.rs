//! Mapping: render views along an exploration path, then SIFT, matching of spatially close
//! pairs and triangulation from the KNOWN poses (COLMAP's `triangulate_points`), the way the
//! paper built its warehouse landmarks from simulator poses (Sec. VI-B). The model is cached
//! on disk under a key of everything it depends on; a rerun with the same inputs reuses it.

use std::path::{Path, PathBuf};
use std::time::Instant;

use fif_core::{PinholeCamera, Point3, Pose, Vector3};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

use crate::error::{ColmapError, Result, io_err};
use crate::landmarks::ColmapLandmark;
use crate::python::Bridge;
use crate::{cam_from_world_rows, content_key, render_views};

/// Changes whenever the bridge maps differently for the same inputs (part of the cache key): 2 =
/// reseeded, every stage on `threads` threads, the observation bank `tracks.npz` written; 3 =
/// per-point reprojection error and triangulation angle in `model.npz` and `tracks.npz` (what
/// [`crate::RegistrationOptions::landmark_filter`] reads); 4 = each landmark's track images kept
/// in `model.json` ([`ColmapLandmark::images`], for [`crate::matchability`]).
const MAPPING_VERSION: &str = "fif-colmap-mapping-4";

/// How mapping views are chosen and matched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MappingConfig {
    /// Waypoint spacing of the exploration grid (m).
    pub spacing: f64,
    /// Camera heights (m).
    pub heights: Vec<f64>,
    /// Headings per waypoint (evenly spaced, offset per waypoint so neighbours differ).
    pub headings: usize,
    /// Pitch of the cameras (deg, negative looks down).
    pub pitch_deg: f64,
    /// Smallest clearance of a waypoint from obstacles (m).
    pub clearance: f64,
    /// Margin from the scene interior's walls (m).
    pub wall_margin: f64,
    /// The grid's y coordinates (m), e.g. the aisle centres; empty: evenly spaced by `spacing`.
    pub rows: Vec<f64>,
    /// Pair two views when their centres are at most this far apart (m) ...
    pub pair_max_distance: f64,
    /// ... and their optical axes at most this angle apart (deg).
    pub pair_max_angle_deg: f64,
    /// SIFT features per image.
    pub max_features: usize,
    /// Threads for extraction, matching and triangulation. 1 (the default) gives identical
    /// reruns, bit for bit; with more, COLMAP's thread-local random state and the order in
    /// which threads finish change the model from run to run (a reviewer saw 17,308 vs 17,363
    /// warehouse points on two runs with 2 threads).
    pub threads: usize,
}

impl Default for MappingConfig {
    /// A warehouse survey: 4 m grid at 1.5 and 3.5 m, 6 headings, 10 deg down.
    fn default() -> Self {
        Self {
            spacing: 4.0,
            heights: vec![1.5, 3.5],
            headings: 6,
            pitch_deg: -10.0,
            clearance: 0.6,
            wall_margin: 1.0,
            rows: Vec::new(),
            pair_max_distance: 8.0,
            pair_max_angle_deg: 70.0,
            max_features: 4096,
            threads: 1,
        }
    }
}

impl MappingConfig {
    /// A survey of the small room (`fif_scene::Scene::room`): a 2 m grid at 1.4 m height with 6
    /// headings, pairs within 4 m and 75 deg (36 views, ~1 min on 2 cores).
    pub fn room() -> Self {
        Self {
            spacing: 2.0,
            heights: vec![1.4],
            headings: 6,
            pitch_deg: -10.0,
            clearance: 0.4,
            wall_margin: 1.0,
            rows: Vec::new(),
            pair_max_distance: 4.0,
            pair_max_angle_deg: 75.0,
            max_features: 4096,
            threads: 1,
        }
    }
}

/// A level camera at `position` looking along heading `yaw` (rad, about world z), pitched by
/// `pitch` (rad, positive up), image y pointing down.
pub fn heading_pose(position: Vector3, yaw: f64, pitch: f64) -> Pose {
    let d = Vector3::new(
        yaw.cos() * pitch.cos(),
        yaw.sin() * pitch.cos(),
        pitch.sin(),
    );
    let down = -Vector3::z();
    let x = down.cross(&d).normalize();
    let y = d.cross(&x);
    Pose::new(
        nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, d])),
        position,
    )
}

/// The exploration views: a grid over the scene's interior, waypoints with enough clearance,
/// `headings` views each. Deterministic.
pub fn exploration_poses(scene: &Scene, cfg: &MappingConfig) -> Result<Vec<Pose>> {
    let bounds = scene
        .interior()
        .ok_or_else(|| ColmapError::InvalidParameter {
            what: "scene".into(),
            value: "no interior".into(),
            why: "exploration needs the scene's interior box".into(),
        })?;
    if !(cfg.spacing.is_finite() && cfg.spacing > 0.0) || cfg.headings == 0 {
        return Err(ColmapError::InvalidParameter {
            what: "mapping.spacing / headings".into(),
            value: format!("{} / {}", cfg.spacing, cfg.headings),
            why: "spacing must be > 0 and headings >= 1".into(),
        });
    }
    let (lo, hi) = (bounds.min, bounds.max);
    let nx = (((hi[0] - lo[0] - 2.0 * cfg.wall_margin) / cfg.spacing).floor() as usize) + 1;
    let ny = (((hi[1] - lo[1] - 2.0 * cfg.wall_margin) / cfg.spacing).floor() as usize) + 1;
    let ox = lo[0] + 0.5 * (hi[0] - lo[0] - (nx - 1) as f64 * cfg.spacing);
    let oy = lo[1] + 0.5 * (hi[1] - lo[1] - (ny - 1) as f64 * cfg.spacing);
    let rows: Vec<f64> = if cfg.rows.is_empty() {
        (0..ny).map(|j| oy + j as f64 * cfg.spacing).collect()
    } else {
        cfg.rows.clone()
    };
    let pitch = cfg.pitch_deg.to_radians();
    let mut poses = Vec::new();
    for (hz, &z) in cfg.heights.iter().enumerate() {
        for (j, &y) in rows.iter().enumerate() {
            for i in 0..nx {
                let p = Vector3::new(ox + i as f64 * cfg.spacing, y, z);
                if scene.signed_distance(&p) < cfg.clearance {
                    continue;
                }
                let offset = ((i + 2 * j + 3 * hz) % cfg.headings) as f64 / cfg.headings as f64;
                for k in 0..cfg.headings {
                    let yaw =
                        std::f64::consts::TAU * (k as f64 + 0.5 * offset) / cfg.headings as f64;
                    poses.push(heading_pose(p, yaw, pitch));
                }
            }
        }
    }
    Ok(poses)
}

/// The image pairs to match: centres within `pair_max_distance` and optical axes within
/// `pair_max_angle_deg` (the spatial pairing that known poses allow; it contains the
/// sequential neighbours and the loop closures of a survey).
pub fn spatial_pairs(poses: &[Pose], cfg: &MappingConfig) -> Vec<(usize, usize)> {
    let cos_max = cfg.pair_max_angle_deg.to_radians().cos();
    let d2 = cfg.pair_max_distance * cfg.pair_max_distance;
    let mut pairs = Vec::new();
    for i in 0..poses.len() {
        for j in i + 1..poses.len() {
            let close = (poses[i].translation - poses[j].translation).norm_squared() <= d2;
            if close && poses[i].optical_axis().dot(&poses[j].optical_axis()) >= cos_max {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

/// A triangulated model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SfmModel {
    /// Its folder (images, database, sparse model, `model.npz`, `model.json`).
    pub dir: PathBuf,
    /// Cache key of its inputs.
    pub key: String,
    /// Mapping views.
    pub num_images: usize,
    /// Pairs matched.
    pub num_pairs: usize,
    /// Pairs that passed two-view geometric verification.
    pub num_verified_pairs: usize,
    /// The landmarks (all, unfiltered).
    pub landmarks: Vec<ColmapLandmark>,
    /// Seconds: rendering, and COLMAP (extraction + matching + triangulation + export).
    pub render_seconds: f64,
    /// See `render_seconds`.
    pub colmap_seconds: f64,
}

#[derive(Deserialize)]
struct RawLandmark {
    xyz: [f64; 3],
    reprojection_error_px: f64,
    track_length: usize,
    max_angle_deg: f64,
    view_dir: [f64; 3],
    images: Vec<u32>,
}

#[derive(Deserialize)]
struct RawModel {
    num_images: usize,
    num_pairs: usize,
    num_verified_pairs: usize,
    landmarks: Vec<RawLandmark>,
}

impl SfmModel {
    /// Loads a cached model from `dir` when its key is `key`.
    pub fn load_cached(dir: &Path, key: &str) -> Option<Self> {
        let text = std::fs::read_to_string(dir.join("model.json")).ok()?;
        let m: SfmModel = serde_json::from_str(&text).ok()?;
        (m.key == key && dir.join("model.npz").exists()).then_some(m)
    }
}

/// Maps `scene` from `poses` into `dir` (reusing a cached model with the same inputs):
/// renders the views, then extraction, matching of [`spatial_pairs`] and triangulation.
pub fn map_from_known_poses(
    bridge: &Bridge,
    scene: &Scene,
    scene_label: &str,
    poses: &[Pose],
    camera: &PinholeCamera,
    cfg: &MappingConfig,
    dir: &Path,
    progress: &dyn Fn(&str),
) -> Result<SfmModel> {
    if poses.len() < 2 {
        return Err(ColmapError::InvalidParameter {
            what: "mapping views".into(),
            value: poses.len().to_string(),
            why: "need at least 2".into(),
        });
    }
    let cfg_json = serde_json::to_string(cfg).unwrap_or_default();
    let rows: Vec<Vec<f64>> = poses.iter().map(cam_from_world_rows).collect();
    let key = content_key(&[
        MAPPING_VERSION.as_bytes(),
        scene_label.as_bytes(),
        cfg_json.as_bytes(),
        format!("{rows:?}{camera:?}").as_bytes(),
        bridge.pycolmap_version().as_bytes(),
    ]);
    if let Some(m) = SfmModel::load_cached(dir, &key) {
        progress(&format!(
            "model from cache {} ({} landmarks)",
            dir.display(),
            m.landmarks.len()
        ));
        return Ok(m);
    }
    let image_dir = dir.join("images");
    std::fs::create_dir_all(&image_dir).map_err(|e| io_err(&image_dir, e))?;
    let t0 = Instant::now();
    progress(&format!("rendering {} mapping views", poses.len()));
    let names = render_views(scene, camera, poses, &image_dir, "map")?;
    let render_seconds = t0.elapsed().as_secs_f64();
    let pairs = spatial_pairs(poses, cfg);
    progress(&format!(
        "COLMAP: SIFT on {} views, {} pairs, triangulation from known poses",
        poses.len(),
        pairs.len()
    ));
    let t1 = Instant::now();
    let cam = crate::bridge_camera(camera);
    let raw: RawModel = bridge.call_json(
        "mapping",
        "map_known_poses",
        (
            dir.display().to_string(),
            image_dir.display().to_string(),
            names,
            rows,
            cam.to_vec(),
            pairs,
            cfg.threads,
            cfg.max_features,
        ),
    )?;
    let landmarks = raw
        .landmarks
        .into_iter()
        .map(|l| ColmapLandmark {
            position: Point3::from(l.xyz),
            view_dir: Vector3::from(l.view_dir),
            track_length: l.track_length,
            reprojection_error_px: l.reprojection_error_px,
            max_angle_deg: l.max_angle_deg,
            images: l.images,
        })
        .collect();
    let model = SfmModel {
        dir: dir.to_path_buf(),
        key,
        num_images: raw.num_images,
        num_pairs: raw.num_pairs,
        num_verified_pairs: raw.num_verified_pairs,
        landmarks,
        render_seconds,
        colmap_seconds: t1.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_string(&model).map_err(|e| io_err(dir, e))?;
    fif_core::io::write_atomic_own(&dir.join("model.json"), json.as_bytes())
        .map_err(|e| io_err(&dir.join("model.json"), e))?;
    Ok(model)
}
