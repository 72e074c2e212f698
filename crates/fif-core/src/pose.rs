//! Camera poses `T_wc` and the quaternion policy.

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};

use crate::error::{FifError, Result, ensure_finite};
use crate::{Point3, Vector3};

/// A quaternion is accepted when `| |q| - 1 | <= QUATERNION_NORM_TOLERANCE`, then normalised.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// A camera pose `T_wc` (camera-to-world): `p_w = R_wc p_c + t_wc`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// `R_wc`.
    pub rotation: Rotation3<f64>,
    /// `t_wc`, the camera centre in the world.
    pub translation: Vector3,
}

impl Pose {
    /// A pose from `R_wc` and `t_wc`.
    pub fn new(rotation: Rotation3<f64>, translation: Vector3) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The identity rotation at `t`.
    pub fn from_translation(t: Vector3) -> Self {
        Self::new(Rotation3::identity(), t)
    }

    /// From a Hamilton quaternion `(qw, qx, qy, qz)` and a translation, applying the normalisation
    /// policy of [`QUATERNION_NORM_TOLERANCE`]. Non-finite input is an error.
    pub fn from_quaternion(t: [f64; 3], q: [f64; 4]) -> Result<Self> {
        for (name, v) in ["tx", "ty", "tz"].iter().zip(t) {
            ensure_finite(name, v)?;
        }
        for (name, v) in ["qw", "qx", "qy", "qz"].iter().zip(q) {
            ensure_finite(name, v)?;
        }
        let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
        let norm = quat.norm();
        if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(FifError::NonUnitQuaternion {
                w: q[0],
                x: q[1],
                y: q[2],
                z: q[3],
                norm,
                tol: QUATERNION_NORM_TOLERANCE,
            });
        }
        let unit = UnitQuaternion::from_quaternion(quat);
        Ok(Self::new(
            unit.to_rotation_matrix(),
            Vector3::new(t[0], t[1], t[2]),
        ))
    }

    /// The Hamilton quaternion `(qw, qx, qy, qz)` of `R_wc`.
    pub fn quaternion(&self) -> [f64; 4] {
        let q = UnitQuaternion::from_rotation_matrix(&self.rotation);
        [q.w, q.i, q.j, q.k]
    }

    /// The optical axis in the world, `z = R_wc e_3`.
    #[inline(always)]
    pub fn optical_axis(&self) -> Vector3 {
        self.rotation.matrix().column(2).into_owned()
    }

    /// The camera centre as a point.
    pub fn position(&self) -> Point3 {
        Point3::from(self.translation)
    }

    /// The same pose moved to another position.
    pub fn with_translation(&self, t: Vector3) -> Self {
        Self::new(self.rotation, t)
    }

    /// Applies the left rotation perturbation `R <- Exp(dtheta) R` (position unchanged).
    pub fn rotated_left(&self, dtheta: Vector3) -> Self {
        Self::new(Rotation3::new(dtheta) * self.rotation, self.translation)
    }

    /// A camera at `eye` looking along `forward` with the image "down" (camera y) as close to
    /// `down` as possible. Errors when `forward` is zero or parallel to `down`.
    pub fn looking(eye: Point3, forward: Vector3, down: Vector3) -> Result<Self> {
        let z = forward
            .try_normalize(1e-12)
            .ok_or_else(|| FifError::InvalidParameter {
                what: "forward".into(),
                value: format!("{forward:?}"),
                why: "zero vector".into(),
            })?;
        let x = down
            .cross(&z)
            .try_normalize(1e-12)
            .ok_or_else(|| FifError::InvalidParameter {
                what: "down".into(),
                value: format!("{down:?}"),
                why: "parallel to forward".into(),
            })?;
        let y = z.cross(&x);
        let m = nalgebra::Matrix3::from_columns(&[x, y, z]);
        Ok(Self::new(Rotation3::from_matrix_unchecked(m), eye.coords))
    }
}
