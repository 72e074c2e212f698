//! `just localize-demo`: the COLMAP bridge on the small room. Maps the room from a survey with
//! known poses, renders new views (and one facing the plain wall), registers them, and tables the
//! registration, inliers and pose errors per view. One case (the room).

use fif_colmap::mapping::heading_pose;
use fif_colmap::{
    LandmarkFilter, MappingConfig, RegistrationOptions, exploration_poses, localize_views,
    map_from_known_poses,
};
use fif_core::{PinholeCamera, Pose, Vector3};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, HarnessError, Result, TableOut};

/// The demo.
pub struct LocalizeDemo;

/// The config (`experiments/config/localize_demo.toml`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Seed of the room.
    pub scene_seed: u64,
    /// Seed of the COLMAP bridge.
    pub colmap_seed: u64,
    /// The survey and COLMAP's mapping.
    pub mapping: MappingConfig,
    /// The registration of the new views.
    pub registration: RegistrationOptions,
}

/// One new view.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Its name.
    pub view: String,
    /// Accepted?
    pub registered: bool,
    /// Why not (`none` when accepted).
    pub rejected_by: String,
    /// SIFT features.
    pub features: u64,
    /// 2D-3D matches.
    pub matches: u64,
    /// RANSAC inliers.
    pub inliers: u64,
    /// Position error (mm).
    pub position_error_mm: f64,
    /// Rotation error (deg).
    pub rotation_error_deg: f64,
    /// Landmarks of the room's model.
    pub model_landmarks: u64,
    /// Of them in r2-a20.
    pub model_r2_a20: u64,
}

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// The new views: four that see the textured walls and one facing the plain wall.
fn queries() -> Vec<(&'static str, Pose)> {
    vec![
        (
            "centre",
            heading_pose(Vector3::new(2.0, 2.0, 1.5), 0.4, -0.1),
        ),
        (
            "corner",
            heading_pose(Vector3::new(3.9, 3.1, 1.2), 2.5, -0.2),
        ),
        (
            "across",
            heading_pose(Vector3::new(2.6, 1.8, 1.6), 4.2, 0.0),
        ),
        ("low", heading_pose(Vector3::new(3.2, 2.9, 0.9), 5.5, -0.3)),
        (
            "plain wall",
            heading_pose(Vector3::new(5.5, 2.5, 1.5), 0.0, 0.0),
        ),
    ]
}

impl Experiment for LocalizeDemo {
    const NAME: &'static str = "localize_demo";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &[];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = ();

    fn cases(_: &Config) -> Result<Vec<String>> {
        Ok(vec!["room".into()])
    }

    fn case_id(c: &String) -> String {
        c.clone()
    }

    fn setup(_: &Config) -> Result<()> {
        Ok(())
    }

    fn run(_: &String, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        let cfg = ctx.config;
        let bridge = fif_colmap::open(cfg.colmap_seed).map_err(err)?;
        let scene = Scene::room(cfg.scene_seed);
        let camera = PinholeCamera::default();
        let poses = exploration_poses(&scene, &cfg.mapping).map_err(err)?;
        println!(
            "room (seed {}): mapping {} views with pycolmap {}",
            cfg.scene_seed,
            poses.len(),
            bridge.pycolmap_version()
        );
        let model = map_from_known_poses(
            &bridge,
            &scene,
            &format!("room-{}", cfg.scene_seed),
            &poses,
            &camera,
            &cfg.mapping,
            &ctx.layout.cache("room-map"),
            &|s| println!("  {s}"),
        )
        .map_err(err)?;
        let (names, views): (Vec<_>, Vec<_>) = queries().into_iter().unzip();
        let scratch = ctx.results().join("views");
        let regs = localize_views(
            &bridge,
            &model,
            &scene,
            &views,
            &camera,
            &cfg.registration,
            &scratch,
            &|_, _| {},
        )
        .map_err(err)?;
        let r2 = LandmarkFilter::R2_A20.apply(&model.landmarks).len() as u64;
        Ok(names
            .iter()
            .zip(&regs)
            .map(|(name, r)| Row {
                view: (*name).into(),
                registered: r.registered,
                rejected_by: r.rejected_by.name().into(),
                features: r.num_features as u64,
                matches: r.num_matches as u64,
                inliers: r.num_inliers as u64,
                position_error_mm: 1e3 * r.position_error_m,
                rotation_error_deg: r.rotation_error_deg,
                model_landmarks: model.landmarks.len() as u64,
                model_r2_a20: r2,
            })
            .collect())
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::of("summary", rows)?.with_markdown("table", 3),
        ])
    }
}
