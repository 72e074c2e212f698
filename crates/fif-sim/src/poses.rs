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

/// A rotation `R_wc` whose optical axis (`R e_3`) is `axis`, with the camera x axis horizontal
/// (perpendicular to world z) and the image "down" (camera y) pointing down as far as possible;
/// for a vertical axis, camera x is world x.
pub fn rotation_for_axis(axis: &Vector3) -> Rotation3<f64> {
    let z = axis.normalize();
    let x = Vector3::z().cross(&z);
    let x = if x.norm() < 1e-9 {
        Vector3::x()
    } else {
        x.normalize()
    };
    let y = z.cross(&x);
    Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]))
}

/// Optical axes on a latitude/longitude grid with step `step_deg` (the original protocol used 10
/// degrees: 703 axes including duplicates at the poles, which we drop: poles appear once).
pub fn lat_lon_axes(step_deg: f64) -> Vec<Vector3> {
    let step = step_deg.to_radians();
    let n_lat = (std::f64::consts::PI / step).round() as usize;
    let n_lon = (std::f64::consts::TAU / step).round() as usize;
    let mut out = vec![Vector3::z(), -Vector3::z()];
    for i in 1..n_lat {
        let polar = i as f64 * step;
        for j in 0..n_lon {
            let az = j as f64 * step;
            out.push(Vector3::new(
                az.cos() * polar.sin(),
                az.sin() * polar.sin(),
                polar.cos(),
            ));
        }
    }
    out
}

/// `n` nearly uniform optical axes (golden spiral): the finer sampling for optimal views, with a
/// typical nearest-neighbour spacing of `sqrt(4 pi / n)` rad.
pub fn sphere_axes(n: usize) -> Vec<Vector3> {
    fif_core::visibility::golden_spiral_axes(n)
}

/// `n` poses on the straight segment `a -> b` (both ends included), all with rotation `r`.
pub fn straight_line(a: Vector3, b: Vector3, n: usize, r: Rotation3<f64>) -> Vec<Pose> {
    (0..n)
        .map(|i| {
            let s = if n > 1 {
                i as f64 / (n - 1) as f64
            } else {
                0.0
            };
            Pose::new(r, a + (b - a) * s)
        })
        .collect()
}

/// `n` poses at `position` rotating about the camera y axis in steps of `step_deg`, starting from
/// a horizontal camera looking along world +x (the original protocol: 5-degree steps, 72 poses).
pub fn pure_rotation(position: Vector3, step_deg: f64, n: usize) -> Vec<Pose> {
    let start = rotation_for_axis(&Vector3::x());
    (0..n)
        .map(|i| {
            let r = start
                * Rotation3::from_axis_angle(
                    &Vector3::y_axis(),
                    (i as f64 * step_deg).to_radians(),
                );
            Pose::new(r, position)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_rotations_look_along_their_axis() {
        for a in lat_lon_axes(10.0).iter().chain(sphere_axes(50).iter()) {
            let r = rotation_for_axis(a);
            assert!((r * Vector3::z() - a).norm() < 1e-12);
            assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
            assert!(
                (r.matrix().transpose() * r.matrix() - nalgebra::Matrix3::identity()).norm()
                    < 1e-12
            );
        }
        assert_eq!(lat_lon_axes(10.0).len(), 2 + 17 * 36);
        let rot = pure_rotation(Vector3::zeros(), 5.0, 72);
        assert!(
            (rot[18].optical_axis() - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12
                || (rot[18].optical_axis() + Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12
        );
        let line = straight_line(
            Vector3::zeros(),
            Vector3::new(1.0, 2.0, 3.0),
            5,
            rot[0].rotation,
        );
        assert_eq!(line[4].translation, Vector3::new(1.0, 2.0, 3.0));
    }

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
