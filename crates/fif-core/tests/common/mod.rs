//! Shared test fixtures: seeded landmark sets and poses.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test
#![allow(dead_code)]

use fif_core::{Point3, Pose, Vector3};
use nalgebra::{Rotation3, UnitQuaternion};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// `n` landmarks uniform in the box `[lo, hi]`.
pub fn uniform_landmarks(n: usize, lo: [f64; 3], hi: [f64; 3], seed: u64) -> Vec<Point3> {
    let mut r = rng(seed);
    (0..n)
        .map(|_| {
            Point3::new(
                r.random_range(lo[0]..hi[0]),
                r.random_range(lo[1]..hi[1]),
                r.random_range(lo[2]..hi[2]),
            )
        })
        .collect()
}

/// A uniformly random rotation (normalised Gaussian quaternion).
pub fn random_rotation(r: &mut StdRng) -> Rotation3<f64> {
    loop {
        let q = nalgebra::Quaternion::new(
            r.random_range(-1.0..1.0f64),
            r.random_range(-1.0..1.0f64),
            r.random_range(-1.0..1.0f64),
            r.random_range(-1.0..1.0f64),
        );
        let n = q.norm();
        if n > 0.1 && n <= 1.0 {
            return UnitQuaternion::from_quaternion(q).to_rotation_matrix();
        }
    }
}

/// A random pose with position in `[lo, hi]`.
pub fn random_pose(r: &mut StdRng, lo: [f64; 3], hi: [f64; 3]) -> Pose {
    let t = Vector3::new(
        r.random_range(lo[0]..hi[0]),
        r.random_range(lo[1]..hi[1]),
        r.random_range(lo[2]..hi[2]),
    );
    Pose::new(random_rotation(r), t)
}

/// Relative Frobenius difference `|a - b| / |b|`.
pub fn rel(a: &fif_core::Matrix6, b: &fif_core::Matrix6) -> f64 {
    (a - b).norm() / b.norm()
}
