//! Differential flatness of a multirotor (Mellinger & Kumar, ICRA 2011), as the paper's trajectory
//! optimisation uses it (Sec. VI-B-2: "attitude from differential flatness"): the thrust axis is
//! the body z axis, `z_b = (a + g e_z) / |a + g e_z|`; the heading is the yaw `psi`, through the
//! intermediate axis `x_c = (cos psi, sin psi, 0)`: `y_b = z_b x x_c / |z_b x x_c|`,
//! `x_b = y_b x z_b`, `R_wb = [x_b y_b z_b]`.
//!
//! [`attitude`] also returns the derivative of `R_wb` with respect to each flat input
//! `q in (a_x, a_y, a_z, psi)` as a left-perturbation rate `omega_q` (`dR/dq = [omega_q]x R`),
//! `omega_q = (x_b x dx_b + y_b x dy_b + z_b x dz_b) / 2`, so that a gradient `g` with respect
//! to the left rotation perturbation pulls back as `ds/dq = g . omega_q`.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{PlanError, Result};

/// Standard gravity (m/s^2).
pub const GRAVITY: f64 = 9.81;

/// The body attitude and its derivatives with respect to the flat inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// `R_wb`.
    pub r_wb: Rotation3<f64>,
    /// `omega_q` for `q = a_x, a_y, a_z, psi` (module docs).
    pub dtheta_dflat: [Vector3<f64>; 4],
}

/// The attitude for acceleration `a` (m/s^2, world) and yaw `psi` (rad) under gravity `gravity`
/// along `-e_z`. Errors when the thrust vanishes (free fall) or points along the heading
/// (the yaw is undefined there).
pub fn attitude(a: &Vector3<f64>, yaw: f64, gravity: f64) -> Result<Attitude> {
    let f = a + Vector3::new(0.0, 0.0, gravity);
    let nf = f.norm();
    if !(nf.is_finite() && nf > 1e-9) {
        return Err(PlanError::InvalidParameter {
            what: "thrust |a + g e_z|".into(),
            value: nf.to_string(),
            why: "the attitude is undefined without thrust".into(),
        });
    }
    let z = f / nf;
    let (s, c) = yaw.sin_cos();
    let xc = Vector3::new(c, s, 0.0);
    let dxc = Vector3::new(-s, c, 0.0);
    let u = z.cross(&xc);
    let nu = u.norm();
    if !(nu.is_finite() && nu > 1e-9) {
        return Err(PlanError::InvalidParameter {
            what: "thrust direction".into(),
            value: format!("{z:?}"),
            why: "parallel to the heading: the yaw is undefined".into(),
        });
    }
    let y = u / nu;
    let x = y.cross(&z);
    let pz = (Matrix3::identity() - z * z.transpose()) / nf;
    let py = (Matrix3::identity() - y * y.transpose()) / nu;
    let omega = |dz: Vector3<f64>, dxc: Vector3<f64>| {
        let du = dz.cross(&xc) + z.cross(&dxc);
        let dy = py * du;
        let dx = dy.cross(&z) + y.cross(&dz);
        0.5 * (x.cross(&dx) + y.cross(&dy) + z.cross(&dz))
    };
    let zero = Vector3::zeros();
    let dtheta_dflat = [
        omega(pz.column(0).into_owned(), zero),
        omega(pz.column(1).into_owned(), zero),
        omega(pz.column(2).into_owned(), zero),
        omega(zero, dxc),
    ];
    Ok(Attitude {
        r_wb: Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
        dtheta_dflat,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_is_level_with_the_heading_as_yaw() {
        let att = attitude(&Vector3::zeros(), 0.3, GRAVITY).expect("hover");
        let want = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3);
        assert!((att.r_wb.matrix() - want.matrix()).norm() < 1e-12);
        // Yaw rate about world z at hover.
        assert!((att.dtheta_dflat[3] - Vector3::z()).norm() < 1e-12);
        assert!(attitude(&Vector3::new(0.0, 0.0, -GRAVITY), 0.0, GRAVITY).is_err());
    }

    #[test]
    fn rotation_derivatives_match_central_differences() {
        let a = Vector3::new(1.3, -0.7, 2.1);
        let yaw = 0.8;
        let att = attitude(&a, yaw, GRAVITY).expect("attitude");
        assert!((att.r_wb.matrix().determinant() - 1.0).abs() < 1e-12);
        let h = 1e-6;
        for q in 0..4 {
            let (mut ap, mut am, mut yp, mut ym) = (a, a, yaw, yaw);
            if q < 3 {
                ap[q] += h;
                am[q] -= h;
            } else {
                yp += h;
                ym -= h;
            }
            let rp = attitude(&ap, yp, GRAVITY).expect("+").r_wb;
            let rm = attitude(&am, ym, GRAVITY).expect("-").r_wb;
            // dR R^T = [omega]x
            let w = (rp.matrix() - rm.matrix()) / (2.0 * h) * att.r_wb.matrix().transpose();
            let num = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            assert!(
                (num - att.dtheta_dflat[q]).norm() < 1e-7,
                "input {q}: {num:?} vs {:?}",
                att.dtheta_dflat[q]
            );
        }
    }
}
