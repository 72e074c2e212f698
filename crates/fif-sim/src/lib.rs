//! # fif-sim: seeded synthetic landmarks and poses for FIF experiments
//!
//! Everything random takes a seed and is reproducible (a [`rand::rngs::StdRng`] seeded with
//! `seed_from_u64`, rand pinned in the workspace). Conventions (poses, quaternions) are those of
//! `fif-core`.
//!
//! - [`landmarks`]: uniform box (the paper's 1000 landmarks in 10 x 10 x 5 m).
//! - [`layouts`]: walls, a square pillar, a cluster (the field visualisations).
//! - [`poses`]: uniform positions with uniform random rotations; optical-axis grids; straight
//!   and pure-rotation trajectories.
//! - [`paper_setting`]: the paper's simulation setting (landmarks, lattice, query poses).
//! - [`threshold`]: the random "just localizable" landmark sets of Sec. V-B.
//! - [`files`]: the landmark and pose CSV files of the `fif` CLI.

pub mod files;
pub mod landmarks;
pub mod layouts;
pub mod paper_setting;
pub mod poses;
pub mod threshold;

pub use files::{
    FileError, landmarks_csv, poses_csv, read_landmarks, read_poses, write_landmarks, write_poses,
};
pub use landmarks::{
    PAPER_FIELD_MAX, PAPER_FIELD_MIN, PAPER_LANDMARK_MAX, PAPER_LANDMARK_MIN, PAPER_RESOLUTION,
    paper_landmarks, uniform_box,
};
pub use layouts::{LAYOUT_NAMES, named_layout};
pub use paper_setting::{PaperSetting, paper_box_landmarks, paper_lattice, paper_pose_box};
pub use poses::{
    lat_lon_axes, pure_rotation, random_poses, rotation_for_axis, sphere_axes, straight_line,
    uniform_rotation,
};
pub use threshold::threshold_landmark_sets;

/// The seeded generator used everywhere.
pub fn rng(seed: u64) -> rand::rngs::StdRng {
    use rand::SeedableRng;
    rand::rngs::StdRng::seed_from_u64(seed)
}
