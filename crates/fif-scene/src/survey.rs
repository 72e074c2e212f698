//! A mapping survey like the paper's manually flown camera (Sec. VI-B, Fig. `exp_mapping`):
//! a few passes along the warehouse's lanes (aisles and the open area), the camera looking
//! mostly forward along the motion, with a smooth seeded wobble of heading, height and lateral
//! position like a hand-flown camera. Not a grid with fixed headings.
//!
//! A pass flies the lanes as a serpentine (lane 1 towards `+x`, the next towards `-x`, joined
//! through the end passages); odd passes fly the same serpentine backwards, so that every lane
//! is seen in both directions. Views are spaced `step` metres along the path; the heading is
//! the path's direction over a 3 m chord (so turns are smooth), plus the wobble.

use fif_core::{Point3, Pose, Vector3};
use serde::{Deserialize, Serialize};

use crate::scene::Scene;
use crate::texture::{mix64, value_noise};
use crate::warehouse::PaperLikeParams;

/// How the survey is flown. [`SurveyConfig::paper_like`] is the frozen, calibrated one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SurveyConfig {
    /// Lane centres (`y`, m), flown in this order.
    pub lanes: Vec<f64>,
    /// Lanes run between these `x` (m).
    pub x_range: [f64; 2],
    /// One pass per entry, at this mean height (m); pass `k` odd flies backwards.
    pub heights: Vec<f64>,
    /// Spacing of views along the path (m).
    pub step: f64,
    /// Amplitude of the heading wobble (deg).
    pub yaw_wobble_deg: f64,
    /// Amplitude of the height wobble (m).
    pub height_wobble: f64,
    /// Amplitude of the lateral wobble (m).
    pub lateral_wobble: f64,
    /// Mean pitch (deg, negative looks down).
    pub pitch_deg: f64,
    /// Views closer than this to an obstacle are dropped (m).
    pub min_clearance: f64,
    /// Seed of the wobble.
    pub seed: u64,
}

impl Default for SurveyConfig {
    fn default() -> Self {
        Self::paper_like()
    }
}

impl SurveyConfig {
    /// The paper-like warehouse's survey (frozen): its five lanes
    /// ([`PaperLikeParams::lanes`]) between `x = 3` and `x = 47`, two passes (there at 2.0 m,
    /// back at 3.0 m), a view every 1.2 m (403 views in the seed-0 warehouse), heading wobble
    /// +-12 deg, height +-0.3 m, lateral +-0.4 m, 8 deg down (+-3 deg). Frozen with
    /// [`PaperLikeParams::default`] (see its calibration table).
    pub fn paper_like() -> Self {
        Self {
            lanes: PaperLikeParams::default().lanes(),
            x_range: [3.0, 47.0],
            heights: vec![2.0, 3.0],
            step: 1.2,
            yaw_wobble_deg: 12.0,
            height_wobble: 0.3,
            lateral_wobble: 0.4,
            pitch_deg: -8.0,
            min_clearance: 0.5,
            seed: 0,
        }
    }
}

/// One survey view.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyView {
    /// Camera pose `T_wc` (fif-core conventions: camera z is the optical axis).
    pub pose: Pose,
    /// Index of its pass.
    pub pass: usize,
    /// Unit direction of motion (horizontal) at the view.
    pub direction: Vector3,
}

/// Smooth seeded wobble in `[-1, 1]` along arc length `s` (two octaves of value noise with
/// periods of ~12 m and ~5 m).
fn wobble(s: f64, seed: u64) -> f64 {
    let a = value_noise(s / 12.0, 0.5, seed) - 0.5;
    let b = value_noise(s / 5.0, 1.5, mix64(seed)) - 0.5;
    (2.0 * (1.4 * a + 0.6 * b)).clamp(-1.0, 1.0)
}

/// The serpentine through `lanes` as a polyline in the plane.
fn serpentine(lanes: &[f64], x_range: [f64; 2]) -> Vec<[f64; 2]> {
    let mut pts = Vec::new();
    for (i, &y) in lanes.iter().enumerate() {
        let (a, b) = if i % 2 == 0 {
            (x_range[0], x_range[1])
        } else {
            (x_range[1], x_range[0])
        };
        pts.push([a, y]);
        pts.push([b, y]);
    }
    pts
}

/// Point of a polyline at arc length `s` (clamped), and its total length.
fn along(poly: &[[f64; 2]], s: f64) -> [f64; 2] {
    let mut left = s.max(0.0);
    for w in poly.windows(2) {
        let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
        if left <= d && d > 0.0 {
            let t = left / d;
            return [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
        }
        left -= d;
    }
    *poly.last().unwrap_or(&[0.0, 0.0])
}

fn length(poly: &[[f64; 2]]) -> f64 {
    poly.windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

/// The survey's views in `scene` (deterministic in `cfg`). Views with less than
/// `min_clearance` to an obstacle are dropped.
pub fn survey(scene: &Scene, cfg: &SurveyConfig) -> Vec<SurveyView> {
    let mut out = Vec::new();
    if cfg.lanes.is_empty() || !(cfg.step.is_finite() && cfg.step > 0.0) {
        return out;
    }
    let fwd = serpentine(&cfg.lanes, cfg.x_range);
    for (pass, &z0) in cfg.heights.iter().enumerate() {
        let mut poly = fwd.clone();
        if pass % 2 == 1 {
            poly.reverse();
        }
        let total = length(&poly);
        let seed = mix64(cfg.seed ^ (pass as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F));
        let n = (total / cfg.step).floor() as usize + 1;
        for k in 0..n {
            let s = k as f64 * cfg.step;
            let p = along(&poly, s);
            let (a, b) = (along(&poly, s - 1.5), along(&poly, s + 1.5));
            let Some(dir) = Vector3::new(b[0] - a[0], b[1] - a[1], 0.0).try_normalize(1e-9) else {
                continue;
            };
            let side = Vector3::new(-dir.y, dir.x, 0.0);
            let lateral = cfg.lateral_wobble * wobble(s, seed ^ 0x11);
            let z = z0 + cfg.height_wobble * wobble(s, seed ^ 0x22);
            let yaw = dir.y.atan2(dir.x) + cfg.yaw_wobble_deg.to_radians() * wobble(s, seed ^ 0x33);
            let pitch = (cfg.pitch_deg + 3.0 * wobble(s, seed ^ 0x44)).to_radians();
            let eye = Vector3::new(p[0], p[1], z) + side * lateral;
            if scene.signed_distance(&eye) < cfg.min_clearance {
                continue;
            }
            let forward = Vector3::new(
                yaw.cos() * pitch.cos(),
                yaw.sin() * pitch.cos(),
                pitch.sin(),
            );
            let Ok(pose) = Pose::looking(Point3::from(eye), forward, -Vector3::z()) else {
                continue;
            };
            out.push(SurveyView {
                pose,
                pass,
                direction: dir,
            });
        }
    }
    out
}

/// The poses of [`survey`] only.
pub fn survey_poses(scene: &Scene, cfg: &SurveyConfig) -> Vec<Pose> {
    survey(scene, cfg).into_iter().map(|v| v.pose).collect()
}
