//! The camera mount: a fixed extrinsic `T_BC` (camera-to-body) between the robot body and the
//! camera whose pose the information map is queried at.
//!
//! Body frame: x forward, y left, z up (world z is up in the scenes). Our default mount looks
//! along body x (camera z = body x, camera y = body -z, camera x = body -y), 0.3 m ahead of the
//! body origin. The original implementation's matrix `T_BC = [1 0 0 0; 0 0 1 0.3; 0 -1 0 0]`
//! puts the optical axis along its body y with the same 0.3 m offset along it; with yaw a free
//! variable of every planner, that is the same camera up to a 90 deg yaw offset, and ours makes
//! yaw the viewing heading.

use fif_core::Pose;
use fif_core::metric::MetricValue;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// A fixed camera-to-body transform `T_BC`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMount {
    /// `R_BC`: columns are the camera axes in body coordinates.
    pub r_bc: Rotation3<f64>,
    /// `t_BC`: the camera centre in body coordinates (m).
    pub t_bc: Vector3<f64>,
}

impl Default for CameraMount {
    /// Looking along body x, 0.3 m ahead of the body origin (see the module docs).
    fn default() -> Self {
        let r = Matrix3::from_columns(&[-Vector3::y(), -Vector3::z(), Vector3::x()]);
        Self {
            r_bc: Rotation3::from_matrix_unchecked(r),
            t_bc: Vector3::new(0.3, 0.0, 0.0),
        }
    }
}

impl CameraMount {
    /// The camera pose `T_WC = T_WB T_BC` for a body at `position` with attitude `r_wb`.
    pub fn camera_pose(&self, r_wb: &Rotation3<f64>, position: &Vector3<f64>) -> Pose {
        Pose::new(r_wb * self.r_bc, position + r_wb * self.t_bc)
    }

    /// The camera pose of a level body (roll = pitch = 0) at `position` with heading `yaw`
    /// (rad, about world z): the RRT* state `R^3 x SO(2)`.
    pub fn camera_pose_level(&self, position: &Vector3<f64>, yaw: f64) -> Pose {
        self.camera_pose(&yaw_rotation(yaw), position)
    }

    /// Pulls a metric gradient with respect to the camera pose (position, left rotation) back to
    /// the body pose: `d s / d p_wb = d s / d t_wc` and, for `R_wb <- Exp(d) R_wb`,
    /// `d s / d d = d s / d theta + (R_wb t_bc) x d s / d t_wc`.
    pub fn body_gradient(
        &self,
        r_wb: &Rotation3<f64>,
        g: &MetricValue,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let lever = r_wb * self.t_bc;
        (g.dt_wc, g.dtheta + lever.cross(&g.dt_wc))
    }
}

/// The rotation about world z by `yaw` (rad).
pub fn yaw_rotation(yaw: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fif_core::metric::Metric;
    use fif_core::visibility::QuadraticVisibility;
    use fif_core::{AllLandmarks, DirectMap, FactorKind, Point3};

    #[test]
    fn default_mount_looks_along_body_x_with_image_down_along_world_down() {
        let m = CameraMount::default();
        let pose = m.camera_pose_level(&Vector3::new(1.0, 2.0, 3.0), 0.0);
        let r = pose.rotation.matrix();
        assert!((r.column(2) - Vector3::x()).norm() < 1e-15);
        assert!((r.column(1) + Vector3::z()).norm() < 1e-15);
        assert!((pose.rotation.matrix().determinant() - 1.0).abs() < 1e-15);
        assert!((pose.translation - Vector3::new(1.3, 2.0, 3.0)).norm() < 1e-15);
        // Yaw 90 deg: looks along world y.
        let p90 = m.camera_pose_level(&Vector3::zeros(), std::f64::consts::FRAC_PI_2);
        assert!((p90.optical_axis() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn body_gradient_matches_central_differences() {
        let m = CameraMount::default();
        let lms: Vec<Point3> = (0..60)
            .map(|i| {
                let a = i as f64 * 0.7;
                Point3::new(4.0 + a.sin(), 1.5 * a.cos(), 0.5 * (1.3 * a).sin())
            })
            .collect();
        let quad = QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5).expect("quadratic");
        let map = DirectMap::new(quad.into(), FactorKind::Information, lms, AllLandmarks, 1.0)
            .expect("map");
        let r_wb = Rotation3::from_euler_angles(0.1, -0.2, 0.3);
        let p = Vector3::new(0.2, -0.1, 0.3);
        let s = |r: &Rotation3<f64>, p: &Vector3<f64>| {
            Metric::Trace
                .eval(&map, &m.camera_pose(r, p))
                .expect("trace")
        };
        let g = Metric::Trace
            .eval_with_gradient(&map, &m.camera_pose(&r_wb, &p))
            .expect("gradient");
        let (gp, gr) = m.body_gradient(&r_wb, &g);
        let h = 1e-6;
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let np = (s(&r_wb, &(p + e)) - s(&r_wb, &(p - e))) / (2.0 * h);
            let rp = Rotation3::new(e) * r_wb;
            let rm = Rotation3::new(-e) * r_wb;
            let nr = (s(&rp, &p) - s(&rm, &p)) / (2.0 * h);
            assert!(
                (np - gp[j]).abs() < 1e-5 * (1.0 + np.abs()),
                "position {j}: {np} vs {}",
                gp[j]
            );
            assert!(
                (nr - gr[j]).abs() < 1e-5 * (1.0 + nr.abs()),
                "rotation {j}: {nr} vs {}",
                gr[j]
            );
        }
    }
}
