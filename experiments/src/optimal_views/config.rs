//! The optimal-views config (`experiments/config/optimal_views.toml`, quick overlay
//! `optimal_views.quick.toml`).

use serde::{Deserialize, Serialize};

/// Parameters of Figs. `sim_orient_boxplot` and `sim_viz`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Uniform landmarks in the paper's box.
    pub landmarks: usize,
    /// Their seed (also the seed of the structured layouts).
    pub landmark_seed: u64,
    /// Random positions (snapped to the lattice).
    pub positions: usize,
    /// Their seed.
    pub position_seed: u64,
    /// Golden-spiral axes of the coarse search (at least 8).
    pub coarse_axes: usize,
    /// Refinement rounds around the best coarse axis.
    pub refine_rounds: usize,
    /// Fields compared with the point cloud (paper notation).
    pub maps: Vec<String>,
    /// Structured layouts of Fig. `sim_viz` (`two_walls`, `four_walls`, `square`).
    pub layouts: Vec<String>,
    /// Landmarks per layout.
    pub layout_landmarks: usize,
    /// Maps drawn per layout (`PC` is the point cloud).
    pub layout_maps: Vec<String>,
}
