//! The paper's simulation setting (Sec. VI-A) in one place: `n` landmarks uniform in the
//! 10 x 10 x 5 m box, the 9 x 9 x 4 m field lattice at 0.5 m, and random query poses in 0.8x the
//! field range (the original protocol). The experiments, the CLI demo and the benchmarks use it,
//! so the three agree on the setting.

use fif_core::{Lattice, Point3, Pose};

use crate::landmarks::{
    PAPER_FIELD_MAX, PAPER_FIELD_MIN, PAPER_LANDMARK_MAX, PAPER_LANDMARK_MIN, PAPER_RESOLUTION,
    uniform_box,
};

/// The paper's lattice: 9 x 9 x 4 m at 0.5 m.
pub fn paper_lattice() -> Lattice {
    Lattice::new(PAPER_FIELD_MIN, PAPER_FIELD_MAX, PAPER_RESOLUTION)
        .expect("the paper's box is a valid lattice")
}

/// The box of the query poses: 0.8x the field range.
pub fn paper_pose_box() -> ([f64; 3], [f64; 3]) {
    (
        PAPER_FIELD_MIN.map(|v| 0.8 * v),
        PAPER_FIELD_MAX.map(|v| 0.8 * v),
    )
}

/// `n` landmarks uniform in the paper's box (seeded).
pub fn paper_box_landmarks(n: usize, seed: u64) -> Vec<Point3> {
    uniform_box(n, PAPER_LANDMARK_MIN, PAPER_LANDMARK_MAX, seed)
}

/// One instance of the setting.
#[derive(Debug, Clone)]
pub struct PaperSetting {
    /// Landmarks uniform in the paper's 10 x 10 x 5 m box.
    pub landmarks: Vec<Point3>,
    /// The 9 x 9 x 4 m lattice at 0.5 m.
    pub lattice: Lattice,
    /// Random query poses in 0.8x the field range.
    pub poses: Vec<Pose>,
}

impl PaperSetting {
    /// `n_landmarks` landmarks (seed `landmark_seed`) and `n_poses` poses (seed `pose_seed`).
    pub fn new(n_landmarks: usize, landmark_seed: u64, n_poses: usize, pose_seed: u64) -> Self {
        let (lo, hi) = paper_pose_box();
        Self {
            landmarks: paper_box_landmarks(n_landmarks, landmark_seed),
            lattice: paper_lattice(),
            poses: crate::poses::random_poses(n_poses, lo, hi, pose_seed),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_setting_is_seeded_and_its_poses_lie_in_the_pose_box() {
        let a = PaperSetting::new(50, 0, 20, 1);
        let b = PaperSetting::new(50, 0, 20, 1);
        assert_eq!(a.landmarks, b.landmarks);
        let (lo, hi) = paper_pose_box();
        assert!(
            a.poses.iter().all(|p| {
                (0..3).all(|i| p.translation[i] >= lo[i] && p.translation[i] <= hi[i])
            })
        );
        assert_eq!(a.lattice.len(), 19 * 19 * 9);
    }
}
