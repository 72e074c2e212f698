//! The parameters of the localization of planned motions (`experiments/config/plan_eval.toml`).

use fif_colmap::RegistrationOptions;
use serde::{Deserialize, Serialize};

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Seed of the warehouse (must be the planners').
    pub scene_seed: u64,
    /// Seed of the COLMAP bridge.
    pub colmap_seed: u64,
    /// Planners whose runs are localized (`rrt`, `trajopt`).
    pub planners: Vec<String>,
    /// Localize every n-th camera pose of an RRT* path (1: every vertex).
    pub rrt_stride: usize,
    /// Of a trajectory of the paper's settings (written every 0.1 s; 1: the paper's 101 views).
    pub trajopt_stride: usize,
    /// Of a trajectory of a random pair (5: every 0.5 s, 21 views).
    pub random_stride: usize,
    /// `trajopt_stride` of a condition that is localized more sparsely to fit the time
    /// budget (condition name -> stride); the others use `trajopt_stride`.
    #[serde(default)]
    pub trajopt_stride_of: std::collections::BTreeMap<String, usize>,
    /// The authors' failure rule: a registered view further than this is a failure (m).
    pub max_position_m: f64,
    /// ... or rotated further than this (deg).
    pub max_rotation_deg: f64,
    /// Minimum-inlier floors of the sensitivity columns.
    pub sensitivity_inliers: Vec<usize>,
    /// Seed of the bootstrap intervals.
    pub bootstrap_seed: u64,
    /// Bootstrap resamples.
    pub bootstrap_resamples: usize,
    /// Register each run's views against the SfM model of its landmark set (the points that
    /// pass its `r<px>-a<deg>` filter), as the paper's two SfM models; `false`: against the
    /// unfiltered model (every landmark set alike).
    pub register_against_landmark_set: bool,
    /// COLMAP registration (matcher, ratio test, RANSAC, the acceptance floors); its
    /// `landmark_filter` is set per run when `register_against_landmark_set` is on.
    pub registration: RegistrationOptions,
}
