//! Pose samplers.

use fif_core::{Pose, Vector3};
use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use rand::RngExt;
use rand::rngs::StdRng;

/// A rotation uniform on SO(3) (Shoemake's method: a uniform unit quaternion).
pub fn uniform_rotation(r: &mut StdRng) -> Rotation3<f64> {
    let (u1, u2, u3): (f64, f64, f64) = (r.random(), r.random(), r.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    );
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

/// `n` poses with positions uniform in `[min, max]` and uniform random rotations.
pub fn random_poses(n: usize, min: [f64; 3], max: [f64; 3], seed: u64) -> Vec<Pose> {
    let mut r = crate::rng(seed);
    (0..n)
        .map(|_| {
            let mut t = Vector3::zeros();
            for a in 0..3 {
                t[a] = if max[a] > min[a] {
                    r.random_range(min[a]..max[a])
                } else {
                    min[a]
                };
            }
            let rot = uniform_rotation(&mut r);
            Pose::new(rot, t)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optical_axes_are_spread_uniformly() {
        let poses = random_poses(4000, [0.0; 3], [1.0; 3], 9);
        let mean: Vector3 = poses.iter().map(|p| p.optical_axis()).sum::<Vector3>() / 4000.0;
        assert!(mean.norm() < 0.05, "{mean}");
        // E[z_z^2] = 1/3 for a uniform direction
        let zz: f64 = poses
            .iter()
            .map(|p| p.optical_axis().z.powi(2))
            .sum::<f64>()
            / 4000.0;
        assert!((zz - 1.0 / 3.0).abs() < 0.02, "{zz}");
    }
}
