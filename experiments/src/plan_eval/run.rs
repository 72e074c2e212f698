//! Localizing one planned run: its camera poses rendered in its warehouse and registered by
//! COLMAP against that condition's model; one row per view with the matcher's numbers, the rule
//! that rejected it, and the outcome at each sensitivity floor.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use fif_colmap::{
    Bridge, LandmarkFilter, Registration, RegistrationCache, RegistrationOptions, SfmModel,
    localize_views_cached,
};
use fif_core::{PinholeCamera, Pose};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

use super::config::Config;
use crate::harness::{HarnessError, Result};
use crate::layout::{Layout, RunKey};
use crate::planning::condition;

/// One planned run to localize.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// The run.
    pub key: RunKey,
    /// Every n-th pose is localized.
    pub stride: usize,
    /// Its poses file: in the key by its name in the output root and its content
    /// ([`super::PlanEval`]'s case inputs), not by its path, so that a shard under its own root
    /// keys the case the same.
    #[serde(skip)]
    pub poses: PathBuf,
}

/// One view (a row of `views.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// Scene condition.
    pub condition: String,
    /// Start/goal configuration.
    pub config: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// Seed of an RRT* run (0 for trajopt).
    pub seed: u64,
    /// Index of the pose in the planner's file.
    pub view: u64,
    /// SIFT features in the view.
    pub features: u64,
    /// 2D-3D matches.
    pub matches: u64,
    /// RANSAC inliers.
    pub inliers: u64,
    /// Inliers / matches.
    pub inlier_ratio: f64,
    /// Which acceptance rule rejected it (`none`, `no-pose`, `min-inliers`, `min-ratio`).
    pub rejected_by: String,
    /// Position error of the estimate (m; NaN without one).
    pub position_error_m: f64,
    /// Rotation error (deg; NaN without one).
    pub rotation_error_deg: f64,
    /// Registration time (s).
    pub seconds: f64,
    /// Failure at the config's floors: not accepted, or beyond 0.5 m / 10 deg.
    pub failure: bool,
    /// Failure at each of the config's sensitivity floors, `;`-separated in their order.
    pub failure_at: String,
}

/// A condition's scene and COLMAP model, loaded on first use.
type WorldSlot = OnceLock<std::result::Result<Arc<(Scene, SfmModel)>, String>>;

/// What every case shares: the bridge, and per condition its scene and model (made on first
/// use).
pub struct Setup {
    bridge: Mutex<Bridge>,
    worlds: BTreeMap<String, WorldSlot>,
    layout: Layout,
}

/// What `map_warehouse` writes to `model.json`: where the model is cached.
#[derive(Debug, Deserialize)]
struct ModelPointer {
    dir: PathBuf,
    key: String,
}

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

impl Setup {
    /// The bridge and the condition slots of `conditions`.
    pub fn new(config: &Config, layout: &Layout, conditions: &[String]) -> Result<Self> {
        let bridge = fif_colmap::open(config.colmap_seed).map_err(err)?;
        Ok(Self {
            bridge: Mutex::new(bridge),
            worlds: conditions
                .iter()
                .map(|c| (c.clone(), OnceLock::new()))
                .collect(),
            layout: layout.clone(),
        })
    }

    fn world(&self, config: &Config, cond: &str) -> Result<Arc<(Scene, SfmModel)>> {
        let slot = self
            .worlds
            .get(cond)
            .ok_or_else(|| err(format!("no condition '{cond}'")))?;
        slot.get_or_init(|| {
            let scene = Scene::warehouse_with(config.scene_seed, condition(cond)?);
            let p = self.layout.model_pointer(cond);
            let text = std::fs::read_to_string(&p)
                .map_err(|e| format!("{}: {e} (run `just map-warehouse` first)", p.display()))?;
            let m: ModelPointer = serde_json::from_str(&text)
                .map_err(|e| format!("{}: not a model pointer: {e}", p.display()))?;
            let model = SfmModel::load_cached(&m.dir, &m.key).ok_or_else(|| {
                format!(
                    "{}: the model it names ({}) is missing or stale (run `just map-warehouse`)",
                    p.display(),
                    m.dir.display()
                )
            })?;
            Ok(Arc::new((scene, model)))
        })
        .clone()
        .map_err(HarnessError::Experiment)
    }
}

/// The per-process folder of rendered query views, removed when dropped (on an error too).
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The registration options of a run: the config's, restricted to the SfM model of the run's
/// landmark set when the config says so.
pub fn registration_for(config: &Config, key: &RunKey) -> Result<RegistrationOptions> {
    registration_for_set(config, &key.landmarks, &format!("run {}", key.id()))
}

/// The registration options for views of the landmark set `landmarks` (`what` names them in an
/// error).
pub fn registration_for_set(
    config: &Config,
    landmarks: &str,
    what: &str,
) -> Result<RegistrationOptions> {
    let mut o = config.registration.clone();
    if config.register_against_landmark_set {
        let f = LandmarkFilter::parse(landmarks).ok_or_else(|| {
            err(format!(
                "landmark set '{landmarks}' of {what} is not a filter name r<px>-a<deg> \
                 (register_against_landmark_set needs one)"
            ))
        })?;
        o.landmark_filter = Some(f);
    }
    Ok(o)
}

/// Renders `poses` in the warehouse of `condition` and registers them against its model, with
/// `opts` (`what` names the views in an error).
pub fn register(
    setup: &Setup,
    config: &Config,
    condition: &str,
    poses: &[Pose],
    opts: &RegistrationOptions,
    what: &str,
) -> Result<Vec<Registration>> {
    let world = setup.world(config, condition)?;
    let (scene, model) = (&world.0, &world.1);
    let scratch =
        Scratch(std::env::temp_dir().join(format!("fif-plan-eval-{}", std::process::id())));
    let bridge = setup
        .bridge
        .lock()
        .map_err(|_| err("the COLMAP bridge is poisoned"))?;
    // A view registered before (same model, scene, options and pose, to the bit) is read back.
    let cache = RegistrationCache::new(setup.layout.cache("registrations"));
    let (regs, reused) = localize_views_cached(
        &bridge,
        model,
        scene,
        &format!("warehouse-{condition}-{}", config.scene_seed),
        poses,
        &PinholeCamera::default(),
        opts,
        &scratch.0,
        &cache,
    )
    .map_err(|e| err(format!("{what}: {e}")))?;
    if reused > 0 {
        println!(
            "  {what}: {reused} of {} views from the registration cache",
            poses.len()
        );
    }
    Ok(regs)
}

/// Localizes the views of `case`.
pub fn run(case: &Case, config: &Config, setup: &Setup) -> Result<Vec<Row>> {
    let poses: Vec<_> = fif_sim::read_poses(&case.poses)
        .map_err(err)?
        .into_iter()
        .step_by(case.stride.max(1))
        .collect();
    let opts = registration_for(config, &case.key)?;
    let what = case.poses.display().to_string();
    let regs = register(setup, config, &case.key.condition, &poses, &opts, &what)?;
    let k = &case.key;
    let o = &opts;
    Ok(regs
        .iter()
        .enumerate()
        .map(|(i, g)| Row {
            planner: k.experiment.clone(),
            condition: k.condition.clone(),
            config: k.config.clone(),
            landmarks: k.landmarks.clone(),
            map: k.map.label(),
            seed: k.seed.unwrap_or(0),
            view: (i * case.stride.max(1)) as u64,
            features: g.num_features as u64,
            matches: g.num_matches as u64,
            inliers: g.num_inliers as u64,
            inlier_ratio: g.inlier_ratio,
            rejected_by: g.rejected_by.name().into(),
            position_error_m: g.position_error_m,
            rotation_error_deg: g.rotation_error_deg,
            seconds: g.seconds,
            failure: g.is_failure(config.max_position_m, config.max_rotation_deg),
            failure_at: config
                .sensitivity_inliers
                .iter()
                .map(|&n| {
                    let f = g.is_failure_at(
                        n,
                        o.min_inlier_ratio,
                        config.max_position_m,
                        config.max_rotation_deg,
                    );
                    if f { "1" } else { "0" }
                })
                .collect::<Vec<_>>()
                .join(";"),
        })
        .collect())
}
