//! Registration: localize rendered query views against a mapped model and measure the pose
//! error against the known pose (the paper's localization evaluation, Sec. VI-B).
//!
//! Matching uses one descriptor per 3D point (the medoid of its track), nearest neighbour by
//! descriptor angle with a ratio test and a mutual check, vectorised in numpy (the per-image
//! pycolmap matcher rebuilds its index and costs ~0.6 s per view). The pose comes from
//! COLMAP's LO-RANSAC absolute pose with refinement, and counts only with at least
//! `min_inliers` inliers and an inlier ratio of at least `min_inlier_ratio` (COLMAP's mapper
//! defaults; below that the estimator "succeeds" on garbage).

use std::path::Path;

use fif_core::{PinholeCamera, Pose};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

use crate::error::{ColmapError, Result, io_err};
use crate::mapping::SfmModel;
use crate::python::Bridge;
use crate::{pose_from_cam_from_world, render_views};

/// Matching and acceptance parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RegistrationOptions {
    /// Lowe ratio on descriptor angles.
    pub ratio: f64,
    /// Largest descriptor angle (rad; COLMAP's `max_distance`).
    pub max_distance: f64,
    /// RANSAC reprojection threshold (px).
    pub max_error_px: f64,
    /// Fewest inliers for a registration.
    pub min_inliers: usize,
    /// Smallest inlier ratio for a registration.
    pub min_inlier_ratio: f64,
    /// SIFT features per query image.
    pub max_features: usize,
    /// Extraction threads.
    pub threads: usize,
    /// Views per bridge call (bounds memory and lets progress show).
    pub batch: usize,
}

impl Default for RegistrationOptions {
    /// The authors' evaluation: ratio 0.8, max distance 0.7, 4 px, 30 inliers, ratio 0.25.
    fn default() -> Self {
        Self {
            ratio: 0.8,
            max_distance: 0.7,
            max_error_px: 4.0,
            min_inliers: 30,
            min_inlier_ratio: 0.25,
            max_features: 4096,
            threads: 2,
            batch: 16,
        }
    }
}

/// The outcome for one query view.
#[derive(Debug, Clone, PartialEq)]
pub struct Registration {
    /// Registered by the acceptance rule.
    pub registered: bool,
    /// SIFT features found.
    pub num_features: usize,
    /// Matches to the model.
    pub num_matches: usize,
    /// RANSAC inliers (0 when it failed).
    pub num_inliers: usize,
    /// Inliers / matches.
    pub inlier_ratio: f64,
    /// The estimated `T_wc`, when RANSAC returned one (also for rejected estimates).
    pub estimate: Option<Pose>,
    /// `|t_gt - t_est|` (m), `NaN` without an estimate.
    pub position_error_m: f64,
    /// `acos((tr(R_gt^T R_est) - 1) / 2)` (deg), `NaN` without an estimate.
    pub rotation_error_deg: f64,
}

impl Registration {
    /// A localization failure by the authors' rule: not registered, or error beyond
    /// `max_position_m` / `max_rotation_deg` (0.5 m / 10 deg in the paper).
    pub fn is_failure(&self, max_position_m: f64, max_rotation_deg: f64) -> bool {
        is_failure(
            self.registered,
            self.position_error_m,
            self.rotation_error_deg,
            max_position_m,
            max_rotation_deg,
        )
    }
}

/// The authors' failure rule on plain numbers: not registered, or an error beyond the
/// thresholds (a `NaN` error is a failure).
pub fn is_failure(
    registered: bool,
    position_error_m: f64,
    rotation_error_deg: f64,
    max_position_m: f64,
    max_rotation_deg: f64,
) -> bool {
    // A NaN error (no estimate) is a failure too.
    let within = |e: f64, max: f64| e.partial_cmp(&max).is_some_and(|o| o.is_le());
    !registered
        || !within(position_error_m, max_position_m)
        || !within(rotation_error_deg, max_rotation_deg)
}

/// Position (m) and rotation (deg) error of `estimate` against `truth`.
pub fn pose_error(truth: &Pose, estimate: &Pose) -> (f64, f64) {
    let dt = (truth.translation - estimate.translation).norm();
    let r = truth.rotation.inverse() * estimate.rotation;
    let c = ((r.matrix().trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    (dt, c.acos().to_degrees())
}

#[derive(Deserialize)]
struct RawRegistration {
    num_features: usize,
    num_matches: usize,
    num_inliers: usize,
    inlier_ratio: f64,
    registered: bool,
    cam_from_world: Option<Vec<f64>>,
}

/// Registers the image files `images` (ground truth `truth`) against `model`.
pub fn register_images(
    bridge: &Bridge,
    model: &SfmModel,
    images: &[String],
    truth: &[Pose],
    camera: &PinholeCamera,
    opts: &RegistrationOptions,
    progress: &dyn Fn(usize, usize),
) -> Result<Vec<Registration>> {
    if images.len() != truth.len() {
        return Err(ColmapError::InvalidParameter {
            what: "query views".into(),
            value: format!("{} images, {} poses", images.len(), truth.len()),
            why: "one pose per image".into(),
        });
    }
    let cam = crate::bridge_camera(camera);
    let mut out = Vec::with_capacity(images.len());
    for (chunk, gts) in images
        .chunks(opts.batch.max(1))
        .zip(truth.chunks(opts.batch.max(1)))
    {
        let raw: Vec<RawRegistration> = bridge.call_json(
            "registration",
            "register",
            (
                model.dir.display().to_string(),
                chunk.to_vec(),
                cam.to_vec(),
                opts.threads,
                opts.max_features,
                opts.ratio,
                opts.max_distance,
                opts.max_error_px,
                opts.min_inliers,
                opts.min_inlier_ratio,
            ),
        )?;
        if raw.len() != chunk.len() {
            return Err(ColmapError::Python {
                step: "registration".into(),
                why: format!("{} results for {} images", raw.len(), chunk.len()),
            });
        }
        for (r, gt) in raw.into_iter().zip(gts) {
            let estimate = r
                .cam_from_world
                .as_deref()
                .and_then(pose_from_cam_from_world);
            let (position_error_m, rotation_error_deg) = estimate
                .as_ref()
                .map_or((f64::NAN, f64::NAN), |e| pose_error(gt, e));
            out.push(Registration {
                registered: r.registered && estimate.is_some(),
                num_features: r.num_features,
                num_matches: r.num_matches,
                num_inliers: r.num_inliers,
                inlier_ratio: r.inlier_ratio,
                estimate,
                position_error_m,
                rotation_error_deg,
            });
        }
        progress(out.len(), images.len());
    }
    Ok(out)
}

/// Renders `poses` in `scene` into `dir` and registers them against `model`.
pub fn localize_views(
    bridge: &Bridge,
    model: &SfmModel,
    scene: &Scene,
    poses: &[Pose],
    camera: &PinholeCamera,
    opts: &RegistrationOptions,
    dir: &Path,
    progress: &dyn Fn(usize, usize),
) -> Result<Vec<Registration>> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let names = render_views(scene, camera, poses, dir, "query")?;
    let paths: Vec<String> = names
        .iter()
        .map(|n| dir.join(n).display().to_string())
        .collect();
    register_images(bridge, model, &paths, poses, camera, opts, progress)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fif_core::Vector3;

    #[test]
    fn pose_error_of_a_known_offset() {
        let a = Pose::from_translation(Vector3::new(1.0, 2.0, 3.0));
        let b = a
            .with_translation(Vector3::new(1.0, 2.3, 3.4))
            .rotated_left(Vector3::new(0.0, 0.0, 5f64.to_radians()));
        let (dt, dr) = pose_error(&a, &b);
        assert!((dt - 0.5).abs() < 1e-12);
        assert!((dr - 5.0).abs() < 1e-9);
    }

    #[test]
    fn failures_are_counted_by_the_papers_rule() {
        let mk = |registered, dt: f64, dr: f64| Registration {
            registered,
            num_features: 0,
            num_matches: 0,
            num_inliers: 0,
            inlier_ratio: 0.0,
            estimate: None,
            position_error_m: dt,
            rotation_error_deg: dr,
        };
        let cases = [
            (mk(true, 0.1, 1.0), false),
            (mk(true, 0.5, 10.0), false),
            (mk(true, 0.51, 1.0), true),
            (mk(true, 0.1, 10.1), true),
            (mk(false, 0.0, 0.0), true),
            (mk(true, f64::NAN, f64::NAN), true),
        ];
        for (r, fail) in cases {
            assert_eq!(r.is_failure(0.5, 10.0), fail, "{r:?}");
        }
    }
}
