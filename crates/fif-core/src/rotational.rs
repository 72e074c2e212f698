//! The rotational part of the separable FIM `I = V_I(R) C_I(t)` (eq. `fim_separation`): the
//! rotational visibility terms `v_r(z)` at the optical axis `z = R_wc e_3` and their derivatives,
//! computed once for every map that needs them (field queries and the direct map).
//!
//! Derivatives are named for the variable they differentiate: `dz_rotational` is `d v_r / d z`,
//! `dtheta_rotational` is `d v_r / d theta` under the crate's left perturbation
//! `R <- Exp(dtheta) R`, for which `dz = dtheta x z` and so `d v_r / d theta_j = (z x d v_r/dz)_j`.

use crate::Vector3;
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// `v_r(z)` and `d v_r / d theta` of a model at one optical axis.
#[derive(Debug, Clone)]
pub struct RotationalTerms {
    /// `v_r(z)`, `N_v` numbers.
    pub rotational: Vec<f64>,
    /// `d v_r / d theta_j` for `j = x, y, z`: three columns of `N_v` numbers.
    pub dtheta_rotational: [Vec<f64>; 3],
}

/// `d v_r / d theta = z x (d v_r / d z)` for one component (see the module docs).
#[inline(always)]
pub fn dtheta_from_dz(z: &Vector3, dz_rotational: &Vector3) -> Vector3 {
    z.cross(dz_rotational)
}

impl RotationalTerms {
    /// The terms of `model` at the optical axis `z`.
    pub fn new(model: &VisibilityModel, z: &Vector3) -> Self {
        let n = model.len();
        let mut rotational = vec![0.0; n];
        let mut dz_rotational = vec![Vector3::zeros(); n];
        model.rotational(z, &mut rotational);
        model.rotational_jacobian(z, &mut dz_rotational);
        let dtheta: Vec<Vector3> = dz_rotational.iter().map(|g| dtheta_from_dz(z, g)).collect();
        Self {
            rotational,
            dtheta_rotational: std::array::from_fn(|j| dtheta.iter().map(|v| v[j]).collect()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::visibility::GpVisibility;

    #[test]
    fn dtheta_rotational_matches_central_differences() {
        let model: VisibilityModel = GpVisibility::shipped(30).expect("shipped").into();
        let z = Vector3::new(0.3, -0.4, 0.866).normalize();
        let terms = RotationalTerms::new(&model, &z);
        let h = 1e-6;
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            // Exp(+-h e_j) z to first order is z +- (h e_j) x z; rotate exactly.
            let rot = |s: f64| nalgebra::Rotation3::new(e * s) * z;
            let mut plus = vec![0.0; model.len()];
            let mut minus = vec![0.0; model.len()];
            model.rotational(&rot(1.0), &mut plus);
            model.rotational(&rot(-1.0), &mut minus);
            for k in 0..model.len() {
                let fd = (plus[k] - minus[k]) / (2.0 * h);
                let an = terms.dtheta_rotational[j][k];
                assert!(
                    (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                    "axis {j} k {k}: {fd} vs {an}"
                );
            }
        }
    }
}
