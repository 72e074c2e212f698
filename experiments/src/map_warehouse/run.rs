//! Mapping one scene condition: its survey rendered with known poses, mapped by COLMAP
//! (SIFT, spatial pair matching, triangulation from the known poses), and the landmark sets
//! written where the planners read them ([`crate::layout::Layout::landmark_set`]), with their
//! tracks and the survey's poses ([`crate::layout::Layout::landmark_tracks`],
//! [`crate::layout::Layout::mapping_views`]) for the matchability learned from them.

use fif_colmap::{SfmModel, exploration_poses, map_from_known_poses};
use fif_core::{PinholeCamera, Pose};
use fif_scene::{Condition, Scene, survey_poses};
use serde::{Deserialize, Serialize};

use super::config::Config;
use crate::harness::{HarnessError, Result};
use crate::layout::Layout;
use crate::paper;
use crate::planning::condition;

/// One landmark set of one condition (a row of `summary.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Scene condition.
    pub condition: String,
    /// The set (`r2-a20`, `r1-a30`, `all`).
    pub set: String,
    /// Its landmarks.
    pub landmarks: u64,
    /// The paper's count for the set (NaN where it has none).
    pub paper_landmarks: f64,
    /// Its share of the first set's landmarks.
    pub share_of_first: f64,
    /// Survey views.
    pub views: u64,
    /// Image pairs matched.
    pub pairs: u64,
    /// Pairs with verified two-view geometry.
    pub verified_pairs: u64,
    /// Rendering time (s; 0 when the model came from the cache).
    pub render_s: f64,
    /// COLMAP time (s; 0 when the model came from the cache).
    pub colmap_s: f64,
}

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// The survey poses of `cond`: the grid for `dense`, the lane passes for `paper-like`.
pub fn survey(config: &Config, cond: Condition, scene: &Scene) -> Result<Vec<Pose>> {
    match cond {
        Condition::Dense => exploration_poses(scene, &config.mapping).map_err(err),
        Condition::PaperLike => Ok(survey_poses(scene, &config.survey)),
    }
}

/// Maps `cond` and writes its landmark sets and model pointer under `layout`.
pub fn run(cond_name: &str, config: &Config, layout: &Layout) -> Result<Vec<Row>> {
    let filters = config.check()?;
    let cond = condition(cond_name).map_err(HarnessError::Experiment)?;
    let bridge = fif_colmap::open(config.colmap_seed).map_err(err)?;
    let scene = Scene::warehouse_with(config.scene_seed, cond);
    let poses = survey(config, cond, &scene)?;
    println!(
        "warehouse {cond_name} (seed {}): {} survey views, pycolmap {}",
        config.scene_seed,
        poses.len(),
        bridge.pycolmap_version()
    );
    let model = map_from_known_poses(
        &bridge,
        &scene,
        &format!("warehouse-{cond_name}-{}", config.scene_seed),
        &poses,
        &PinholeCamera::default(),
        &config.mapping,
        &layout.cache("warehouse-map").join(cond_name),
        &|s| println!("  [{cond_name}] {s}"),
    )
    .map_err(err)?;
    let dir = layout.warehouse(cond_name);
    std::fs::create_dir_all(&dir).map_err(|e| err(format!("{}: {e}", dir.display())))?;
    if model.landmarks.iter().any(|l| l.images.is_empty()) {
        return Err(err(format!(
            "{}: a landmark without its track's images (a model mapped before they were kept)",
            model.dir.display()
        )));
    }
    let views = layout.mapping_views(cond_name);
    fif_sim::write_poses(&views, &poses).map_err(err)?;
    let mut rows = Vec::new();
    for (f, name) in filters.iter().zip(&config.filters) {
        let set = f.apply(&model.landmarks);
        let path = layout.landmark_set(cond_name, name);
        fif_colmap::write_landmarks_csv(&path, &set).map_err(err)?;
        let tracks = layout.landmark_tracks(cond_name, name);
        fif_colmap::write_tracks_csv(&tracks, &set).map_err(err)?;
        println!(
            "  {name}: {} landmarks -> {} (tracks {})",
            set.len(),
            path.display(),
            tracks.display()
        );
        rows.push(row(cond_name, name, set.len(), &model));
    }
    rows.push(row(cond_name, "all", model.landmarks.len(), &model));
    let first = rows.first().map_or(1, |r| r.landmarks.max(1)) as f64;
    for r in &mut rows {
        r.share_of_first = r.landmarks as f64 / first;
    }
    // Where the model lives, for the localization of planned motions (plan_eval).
    let pointer = serde_json::json!({ "dir": model.dir, "key": model.key });
    let p = layout.model_pointer(cond_name);
    fif_core::io::write_atomic_own(&p, pointer.to_string().as_bytes())
        .map_err(|e| err(format!("{}: {e}", p.display())))?;
    Ok(rows)
}

fn row(cond: &str, set: &str, n: usize, model: &SfmModel) -> Row {
    Row {
        condition: cond.into(),
        set: set.into(),
        landmarks: n as u64,
        paper_landmarks: paper::warehouse_landmarks(set).unwrap_or(f64::NAN),
        share_of_first: f64::NAN,
        views: model.num_images as u64,
        pairs: model.num_pairs as u64,
        verified_pairs: model.num_verified_pairs as u64,
        render_s: model.render_seconds,
        colmap_s: model.colmap_seconds,
    }
}
