//! The replayed exploration's world: the warehouse in one condition, the camera path through its
//! lanes, and the landmarks that can become known.
//!
//! Landmarks are a documented stand-in, the same rule in both conditions: the COLMAP landmark
//! sets (`results/warehouse/r2-a20.csv`) are not committed and carry no tracks, so points are
//! sampled on the scene's textured (not feature-poor) surfaces, as the first hits of rays cast
//! from random free positions in the flight band.

use std::sync::Arc;

use fif_core::{Point3, Pose, Vector3};
use fif_scene::{Condition, Scene, SurveyConfig, survey_poses};
use rand::{RngExt, SeedableRng};

use super::Config;

/// Rays shorter than this do not give a landmark (m).
const MIN_RAY: f64 = 0.5;
/// Rays longer than this give none either (m).
const MAX_RAY: f64 = 20.0;
/// Ray origins keep this clearance from obstacles (m).
const CLEARANCE: f64 = 0.3;

/// The warehouse, the path and the candidate landmarks of one condition.
pub struct World {
    /// The condition.
    pub condition: Condition,
    /// The warehouse.
    pub scene: Arc<Scene>,
    /// The camera poses, in flight order.
    pub path: Vec<Pose>,
    /// Landmarks on textured surfaces.
    pub landmarks: Vec<Point3>,
}

impl World {
    /// The world of `condition` under `config` (deterministic in its seeds).
    pub fn new(config: &Config, condition: Condition) -> Self {
        let scene = Arc::new(Scene::warehouse_with(config.scene_seed, condition));
        let path = path(&scene, config, condition);
        let landmarks = textured_landmarks(
            &scene,
            config.landmarks,
            config.landmark_seed,
            config.height_band,
        );
        Self {
            condition,
            scene,
            path,
            landmarks,
        }
    }
}

/// The exploration path: one pass of the survey serpentine through `condition`'s lanes at the
/// config's height and spacing (forward-looking camera with a hand-flown wobble), cut after
/// `max_steps` poses when that is not 0.
pub fn path(scene: &Scene, config: &Config, condition: Condition) -> Vec<Pose> {
    let survey = SurveyConfig {
        lanes: config.lanes_of(condition).to_vec(),
        x_range: config.x_range,
        heights: vec![config.height],
        step: config.step,
        seed: config.path_seed,
        ..SurveyConfig::paper_like()
    };
    let mut poses = survey_poses(scene, &survey);
    if config.max_steps > 0 {
        poses.truncate(config.max_steps);
    }
    poses
}

/// `n` points on textured surfaces of `scene`: first hits of rays from random free positions
/// (heights in `band`) in uniformly random directions, kept when the surface is not
/// feature-poor and the hit is 0.5-20 m away. Deterministic in `seed`; fewer than `n` only
/// when the scene has almost no textured surface.
pub fn textured_landmarks(scene: &Scene, n: usize, seed: u64, band: [f64; 2]) -> Vec<Point3> {
    let Some(inside) = scene.interior() else {
        return Vec::new();
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    for _ in 0..100 * n.max(1) {
        if out.len() == n {
            break;
        }
        let o = Vector3::new(
            rng.random_range(inside.min[0]..inside.max[0]),
            rng.random_range(inside.min[1]..inside.max[1]),
            rng.random_range(band[0]..band[1]),
        );
        if scene.signed_distance(&o) < CLEARANCE {
            continue;
        }
        let z: f64 = rng.random_range(-1.0..1.0);
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let r = (1.0 - z * z).sqrt();
        let d = Vector3::new(r * phi.cos(), r * phi.sin(), z);
        match scene.cast_ray(&o, &d, 0.0, MAX_RAY) {
            Some(hit) if hit.t >= MIN_RAY && !scene.texture(hit.surface).is_feature_poor() => {
                out.push(Point3::from(hit.point));
            }
            _ => {}
        }
    }
    out
}
