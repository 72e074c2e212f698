//! Poses from numpy: `(M, 7)` rows `[tx, ty, tz, qw, qx, qy, qz]` (Hamilton quaternion of
//! `R_wc`, the core's quaternion policy) or `(M, 4, 4)` homogeneous `T_wc` matrices (the rotation
//! block must be orthonormal with determinant +1 within 1e-6, the last row `[0, 0, 0, 1]`).

use fif_core::{Pose, Vector3};
use nalgebra::{Matrix3, Rotation3};
use pyo3::prelude::*;

use crate::errors::{to_py, value_error};

/// Tolerance of the rotation-block checks.
const ORTHONORMAL_TOLERANCE: f64 = 1e-6;

/// Poses from the contiguous float64 buffer `data` of shape `shape`.
pub fn poses_from(data: &[f64], shape: &[usize]) -> PyResult<Vec<Pose>> {
    let out = |m: usize| fif_core::limits::try_with_capacity::<Pose>("poses", m).map_err(to_py);
    match shape {
        [m, 7] => {
            let mut v = out(*m)?;
            for (i, r) in data.chunks_exact(7).enumerate() {
                let t = [r[0], r[1], r[2]];
                fif_core::limits::check_position(&format!("poses row {i}"), &Vector3::from(t))
                    .map_err(to_py)?;
                v.push(
                    Pose::from_quaternion(t, [r[3], r[4], r[5], r[6]])
                        .map_err(|e| value_error(format!("poses row {i}: {e}")))?,
                );
            }
            Ok(v)
        }
        [m, 4, 4] => {
            let mut v = out(*m)?;
            for (i, r) in data.chunks_exact(16).enumerate() {
                v.push(matrix_pose(i, r)?);
            }
            Ok(v)
        }
        _ => Err(value_error(format!(
            "poses must have shape (M, 7) [tx, ty, tz, qw, qx, qy, qz] or (M, 4, 4), got {shape:?}"
        ))),
    }
}

fn matrix_pose(i: usize, m: &[f64]) -> PyResult<Pose> {
    let bad = |why: &str| value_error(format!("poses[{i}]: {why}"));
    if m.iter().any(|v| !v.is_finite()) {
        return Err(bad("not finite"));
    }
    if m[12..16] != [0.0, 0.0, 0.0, 1.0] {
        return Err(bad("the last row of a pose matrix must be [0, 0, 0, 1]"));
    }
    let r = Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let ortho = (r.transpose() * r - Matrix3::identity()).abs().max();
    if ortho > ORTHONORMAL_TOLERANCE || (r.determinant() - 1.0).abs() > ORTHONORMAL_TOLERANCE {
        return Err(bad(&format!(
            "the rotation block is not a rotation (|R^T R - I| = {ortho:e}, det = {})",
            r.determinant()
        )));
    }
    let t = Vector3::new(m[3], m[7], m[11]);
    fif_core::limits::check_position(&format!("poses[{i}]"), &t).map_err(to_py)?;
    // Re-orthonormalised (the nearest rotation), as quaternions are normalised.
    Ok(Pose::new(Rotation3::from_matrix(&r), t))
}
