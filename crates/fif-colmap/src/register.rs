//! Registration: localize rendered query views against a mapped model and measure the pose
//! error against the known pose (the paper's localization evaluation, Sec. VI-B).
//!
//! Three matchers build the 2D-3D correspondences ([`Matcher`]):
//! - [`Matcher::Tracks`]: every observation's descriptor of every 3D point (the model's tracks),
//!   nearest neighbour by descriptor angle, a ratio test against the nearest descriptor of a
//!   *different* point (a second view of the same point is no confuser), the maximum angle,
//!   and a point-level mutual check (one query keypoint per point).
//! - [`Matcher::Colmap`]: COLMAP's own route, as in the authors' evaluation: COLMAP's SIFT
//!   matching of the query against the mapping images, two-view geometric verification per
//!   pair, and the verified matches to triangulated keypoints as 2D-3D correspondences.
//! - [`Matcher::Medoid`]: one descriptor per 3D point (the medoid of its track), ratio test and
//!   mutual check (the former matcher; it loses the correspondences whose descriptor is far
//!   from the medoid and fails views that the other two register).
//!
//! All are vectorised in numpy or run in COLMAP (the per-image pycolmap matcher rebuilds its
//! index and costs ~0.6 s per view). With [`RegistrationOptions::frustum_prior`] the candidates
//! are the points (or, for `colmap`, the mapping images) in the frustum of the pose the view
//! claims (its ground truth in the evaluation); without it, all of them. The pose comes from
//! COLMAP's LO-RANSAC absolute pose with refinement at `max_error_px` and fixed intrinsics,
//! and counts only with at least `min_inliers` inliers and an inlier ratio of at least
//! `min_inlier_ratio` (below that the estimator "succeeds" on garbage); [`Rejection`] says
//! which rule rejected a view.
//!
//! **Where 30 / 0.25 come from.** They are the defaults of COLMAP's incremental mapper for
//! registering a new image (`IncrementalMapper::Options` in `src/colmap/sfm/incremental_mapper.h`:
//! `abs_pose_min_num_inliers = 30`, `abs_pose_min_inlier_ratio = 0.25`), and there they go with
//! `abs_pose_max_error = 12.0` px, not 4 px (pycolmap 4.2.1:
//! `IncrementalPipelineOptions().mapper.abs_pose_max_error == 12.0`, and
//! `AbsolutePoseEstimationOptions().ransac.max_error == 12.0`). The authors' evaluation used
//! 4 px with the mapper's 30 / 0.25; at 4 px fewer correspondences count as inliers, so the
//! same floor rejects more views than it does inside COLMAP's mapper. We keep the authors'
//! 4 px / 30 / 0.25 and report the failure rates at 25 / 30 / 35 inliers as a sensitivity.

use std::path::Path;
use std::time::Instant;

use fif_core::{PinholeCamera, Pose};
use fif_scene::Scene;
use serde::{Deserialize, Serialize};

use crate::error::{ColmapError, Result, io_err};
use crate::landmarks::LandmarkFilter;
use crate::mapping::SfmModel;
use crate::python::Bridge;
use crate::{cam_from_world_rows, pose_from_cam_from_world, render_views};

/// How query descriptors are matched to the model's 3D points (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Matcher {
    /// One medoid descriptor per 3D point (the former matcher).
    Medoid,
    /// Every observation's descriptor, ratio test against the nearest other point.
    #[default]
    Tracks,
    /// COLMAP's matching and two-view verification against the mapping images.
    Colmap,
}

impl Matcher {
    /// All matchers, in a fixed order.
    pub const ALL: [Matcher; 3] = [Matcher::Medoid, Matcher::Tracks, Matcher::Colmap];

    /// Its name (`medoid`, `tracks`, `colmap`), as in configs and tables.
    pub fn name(self) -> &'static str {
        match self {
            Matcher::Medoid => "medoid",
            Matcher::Tracks => "tracks",
            Matcher::Colmap => "colmap",
        }
    }

    /// The matcher named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Matching and acceptance parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RegistrationOptions {
    /// The 2D-3D matcher.
    pub matcher: Matcher,
    /// Match only against what the frustum of the view's claimed pose contains: the points
    /// projecting into it (10 % margin) for `medoid` / `tracks`, the mapping images sharing at
    /// least 10 of its points for `colmap`. Without it: all points / all mapping images (the
    /// authors' exhaustive matching; slow for `colmap`).
    pub frustum_prior: bool,
    /// At most this many mapping images per query for `colmap` (those sharing the most points).
    pub max_model_images: usize,
    /// Lowe ratio on descriptor angles (`medoid`, `tracks`; `colmap` uses COLMAP's 0.8).
    pub ratio: f64,
    /// Largest descriptor angle (rad; COLMAP's `max_distance`; `colmap` uses COLMAP's 0.7).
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
    /// Match only the model's points that this filter admits: the paper registers against the
    /// SfM model of each landmark set (r2-a20, r1-a30), not the unfiltered one. `None`: every
    /// point.
    pub landmark_filter: Option<LandmarkFilter>,
}

impl Default for RegistrationOptions {
    /// The authors' evaluation: ratio 0.8, max distance 0.7, 4 px, 30 inliers, ratio 0.25; the
    /// `tracks` matcher in the frustum of the claimed pose.
    fn default() -> Self {
        Self {
            matcher: Matcher::default(),
            frustum_prior: true,
            max_model_images: 60,
            ratio: 0.8,
            max_distance: 0.7,
            max_error_px: 4.0,
            min_inliers: 30,
            min_inlier_ratio: 0.25,
            max_features: 4096,
            threads: 2,
            batch: 16,
            landmark_filter: None,
        }
    }
}

/// Which acceptance rule rejected a view (the first that applies, in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rejection {
    /// Accepted.
    None,
    /// RANSAC returned no pose (or there were fewer than 4 matches).
    NoPose,
    /// Fewer than `min_inliers` inliers.
    MinInliers,
    /// An inlier ratio below `min_inlier_ratio`.
    MinRatio,
}

impl Rejection {
    /// The rule that rejects an estimate (`has_pose`) with `inliers` and `ratio`.
    pub fn classify(
        has_pose: bool,
        inliers: usize,
        ratio: f64,
        min_inliers: usize,
        min_inlier_ratio: f64,
    ) -> Self {
        if !has_pose {
            Rejection::NoPose
        } else if inliers < min_inliers {
            Rejection::MinInliers
        } else if ratio
            .partial_cmp(&min_inlier_ratio)
            .is_none_or(|o| o.is_lt())
        {
            // A NaN ratio is rejected too.
            Rejection::MinRatio
        } else {
            Rejection::None
        }
    }

    /// Its name (`none`, `no-pose`, `min-inliers`, `min-ratio`), as in tables.
    pub fn name(self) -> &'static str {
        match self {
            Rejection::None => "none",
            Rejection::NoPose => "no-pose",
            Rejection::MinInliers => "min-inliers",
            Rejection::MinRatio => "min-ratio",
        }
    }
}

/// The outcome for one query view.
#[derive(Debug, Clone, PartialEq)]
pub struct Registration {
    /// Registered by the acceptance rule (`rejected_by == Rejection::None`).
    pub registered: bool,
    /// Which rule rejected it ([`Rejection::None`] when registered).
    pub rejected_by: Rejection,
    /// SIFT features found.
    pub num_features: usize,
    /// 2D-3D matches (correspondences given to RANSAC).
    pub num_matches: usize,
    /// RANSAC inliers (0 when it failed).
    pub num_inliers: usize,
    /// Inliers / matches.
    pub inlier_ratio: f64,
    /// Distinct 3D points among the inliers: equal to `num_inliers` for `tracks` and `medoid`
    /// (one keypoint per point); `colmap` can match one point from several keypoints (SIFT's
    /// second orientation at the same spot, or two images' keypoints), as COLMAP's mapper does.
    pub num_inlier_points: usize,
    /// Mapping images matched against (`colmap`; 0 for the other matchers).
    pub num_model_images: usize,
    /// The estimated `T_wc`, when RANSAC returned one (also for rejected estimates).
    pub estimate: Option<Pose>,
    /// `|t_gt - t_est|` (m), `NaN` without an estimate.
    pub position_error_m: f64,
    /// `acos((tr(R_gt^T R_est) - 1) / 2)` (deg), `NaN` without an estimate.
    pub rotation_error_deg: f64,
    /// Wall time of its bridge call divided by the views in it (s): extraction, matching and
    /// the pose.
    pub seconds: f64,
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

    /// The rule that would reject this view with other acceptance thresholds (the estimate is
    /// the same; only the acceptance changes): for sensitivity tables.
    pub fn rejection_at(&self, min_inliers: usize, min_inlier_ratio: f64) -> Rejection {
        Rejection::classify(
            self.estimate.is_some(),
            self.num_inliers,
            self.inlier_ratio,
            min_inliers,
            min_inlier_ratio,
        )
    }

    /// [`Registration::is_failure`] with other acceptance thresholds.
    pub fn is_failure_at(
        &self,
        min_inliers: usize,
        min_inlier_ratio: f64,
        max_position_m: f64,
        max_rotation_deg: f64,
    ) -> bool {
        is_failure(
            self.rejection_at(min_inliers, min_inlier_ratio) == Rejection::None,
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
    cam_from_world: Option<Vec<f64>>,
    #[serde(default)]
    num_model_images: usize,
    #[serde(default)]
    num_inlier_points: usize,
}

/// Registers the image files `images` against `model`. `truth` are the poses the views claim:
/// their errors are measured against them, and with [`RegistrationOptions::frustum_prior`] they
/// choose the candidates to match against.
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
    let opts_json = serde_json::json!({
        "matcher": opts.matcher.name(),
        "frustum_prior": opts.frustum_prior,
        "max_model_images": opts.max_model_images,
        "ratio": opts.ratio,
        "max_distance": opts.max_distance,
        "max_error_px": opts.max_error_px,
        "threads": opts.threads,
        "max_features": opts.max_features,
        "landmark_filter": opts.landmark_filter,
    })
    .to_string();
    let mut out = Vec::with_capacity(images.len());
    for (chunk, gts) in images
        .chunks(opts.batch.max(1))
        .zip(truth.chunks(opts.batch.max(1)))
    {
        let priors: Vec<Vec<f64>> = gts.iter().map(cam_from_world_rows).collect();
        let t0 = Instant::now();
        let raw: Vec<RawRegistration> = bridge.call_json(
            "registration",
            "register_views",
            (
                model.dir.display().to_string(),
                chunk.to_vec(),
                cam.to_vec(),
                opts_json.clone(),
                priors,
            ),
        )?;
        let seconds = t0.elapsed().as_secs_f64() / chunk.len().max(1) as f64;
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
            let rejected_by = Rejection::classify(
                estimate.is_some(),
                r.num_inliers,
                r.inlier_ratio,
                opts.min_inliers,
                opts.min_inlier_ratio,
            );
            out.push(Registration {
                registered: rejected_by == Rejection::None,
                rejected_by,
                num_features: r.num_features,
                num_matches: r.num_matches,
                num_inliers: r.num_inliers,
                inlier_ratio: r.inlier_ratio,
                num_inlier_points: r.num_inlier_points,
                num_model_images: r.num_model_images,
                estimate,
                position_error_m,
                rotation_error_deg,
                seconds,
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
#[allow(clippy::unwrap_used)]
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
            rejected_by: if registered {
                Rejection::None
            } else {
                Rejection::NoPose
            },
            num_features: 0,
            num_matches: 0,
            num_inliers: 0,
            inlier_ratio: 0.0,
            num_inlier_points: 0,
            num_model_images: 0,
            estimate: None,
            position_error_m: dt,
            rotation_error_deg: dr,
            seconds: 0.0,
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

    #[test]
    fn the_first_failing_acceptance_rule_is_named() {
        use Rejection::*;
        let c = |pose, n, r| Rejection::classify(pose, n, r, 30, 0.25);
        assert_eq!(c(false, 500, 0.9), NoPose);
        assert_eq!(c(true, 29, 0.9), MinInliers);
        assert_eq!(c(true, 29, 0.1), MinInliers);
        assert_eq!(c(true, 30, 0.2499), MinRatio);
        assert_eq!(c(true, 30, f64::NAN), MinRatio);
        assert_eq!(c(true, 30, 0.25), None);
        let names: Vec<_> = [None, NoPose, MinInliers, MinRatio]
            .iter()
            .map(|r| r.name())
            .collect();
        assert_eq!(names, ["none", "no-pose", "min-inliers", "min-ratio"]);
    }

    #[test]
    fn sensitivity_rechecks_the_same_estimate_at_other_floors() {
        let r = Registration {
            registered: false,
            rejected_by: Rejection::MinInliers,
            num_features: 900,
            num_matches: 80,
            num_inliers: 27,
            inlier_ratio: 27.0 / 80.0,
            num_inlier_points: 27,
            num_model_images: 0,
            estimate: Some(Pose::from_translation(Vector3::new(0.01, 0.0, 0.0))),
            position_error_m: 0.01,
            rotation_error_deg: 0.1,
            seconds: 0.0,
        };
        assert!(!r.is_failure_at(25, 0.25, 0.5, 10.0));
        assert!(r.is_failure_at(30, 0.25, 0.5, 10.0));
        assert!(r.is_failure_at(25, 0.4, 0.5, 10.0));
        assert_eq!(r.rejection_at(25, 0.4), Rejection::MinRatio);
        // An accepted but wrong pose fails by the error rule.
        let far = Registration {
            position_error_m: 1.0,
            ..r.clone()
        };
        assert!(far.is_failure_at(25, 0.25, 0.5, 10.0));
    }

    #[test]
    fn matcher_names_round_trip_and_options_read_old_configs() {
        for m in Matcher::ALL {
            assert_eq!(Matcher::parse(m.name()), Some(m));
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{}\"", m.name()));
        }
        assert_eq!(Matcher::parse("exhaustive"), Option::None);
        // A config written before `matcher` existed still reads, with the defaults.
        let old = r#"{"ratio":0.8,"max_distance":0.7,"max_error_px":4.0,"min_inliers":30,
            "min_inlier_ratio":0.25,"max_features":4096,"threads":2,"batch":16}"#;
        let o: RegistrationOptions = serde_json::from_str(old).unwrap();
        assert_eq!(o, RegistrationOptions::default());
        let medoid: RegistrationOptions = serde_json::from_str(r#"{"matcher":"medoid"}"#).unwrap();
        assert_eq!(medoid.matcher, Matcher::Medoid);
    }
}
