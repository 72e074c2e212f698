//! Landmark layouts.

use fif_core::Point3;
use rand::RngExt;

/// The paper's landmark box (Sec. VI-A): 10 x 10 x 5 m, centred at the origin.
pub const PAPER_LANDMARK_MIN: [f64; 3] = [-5.0, -5.0, -2.5];
/// Upper corner of the paper's landmark box.
pub const PAPER_LANDMARK_MAX: [f64; 3] = [5.0, 5.0, 2.5];
/// The paper's field region: 9 x 9 x 4 m, centred in the landmark box.
pub const PAPER_FIELD_MIN: [f64; 3] = [-4.5, -4.5, -2.0];
/// Upper corner of the paper's field region.
pub const PAPER_FIELD_MAX: [f64; 3] = [4.5, 4.5, 2.0];
/// The paper's voxel size (m).
pub const PAPER_RESOLUTION: f64 = 0.5;

/// `n` landmarks uniform in the box `[min, max]`.
pub fn uniform_box(n: usize, min: [f64; 3], max: [f64; 3], seed: u64) -> Vec<Point3> {
    let mut r = crate::rng(seed);
    let mut coord = |a: usize| {
        if max[a] > min[a] {
            r.random_range(min[a]..max[a])
        } else {
            min[a]
        }
    };
    (0..n)
        .map(|_| Point3::new(coord(0), coord(1), coord(2)))
        .collect()
}

/// The paper's simulation landmarks: 1000 uniform in 10 x 10 x 5 m.
pub fn paper_landmarks(seed: u64) -> Vec<Point3> {
    uniform_box(1000, PAPER_LANDMARK_MIN, PAPER_LANDMARK_MAX, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_box_is_seeded_and_inside() {
        let a = paper_landmarks(3);
        assert_eq!(a, paper_landmarks(3));
        assert_ne!(a, paper_landmarks(4));
        assert!(a.iter().all(|p| {
            (0..3).all(|i| p[i] >= PAPER_LANDMARK_MIN[i] && p[i] < PAPER_LANDMARK_MAX[i])
        }));
        let mean = a.iter().map(|p| p.coords).sum::<fif_core::Vector3>() / 1000.0;
        assert!(mean.norm() < 0.3, "{mean}");
    }
}
