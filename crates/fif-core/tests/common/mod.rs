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

/// `n` landmarks on a deterministic spiral in front of the origin (z in [1, 3.4]).
pub fn spiral_landmarks(n: usize) -> Vec<Point3> {
    (0..n)
        .map(|i| {
            let a = i as f64 * 0.7;
            Point3::new(
                3.0 * a.cos(),
                2.0 * (1.3 * a).sin(),
                1.0 + (i % 7) as f64 * 0.4,
            )
        })
        .collect()
}

/// The positional factor of `kind` at (0.1, -0.2, 0.05) over `lm`, in chunks of `cap` landmarks,
/// with the build's GEMM in `gemm`.
pub fn factor_at(
    model: &fif_core::VisibilityModel,
    kind: fif_core::FactorKind,
    lm: &[Point3],
    cap: usize,
    gemm: fif_core::GemmPrecision,
) -> Vec<f64> {
    use fif_core::VisibilityApprox;
    let mut scratch = fif_core::factor::FactorScratch::with_capacity(model, cap).with_gemm(gemm);
    let mut out = vec![0.0; model.len() * kind.width()];
    let t = Vector3::new(0.1, -0.2, 0.05);
    fif_core::factor::positional_factor(
        model,
        kind,
        &t,
        lm,
        &fif_core::AllLandmarks,
        1.0,
        &mut scratch,
        &mut out,
    );
    out
}

/// Largest difference over the largest magnitude of `a`.
pub fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}
