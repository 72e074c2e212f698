//! Visibility: the exact pinhole test and the separable approximations
//! `v(theta) ~ v_r(R_wc)^T v_p(t_wc, p_w)` (eq. `general_vis_approx`).
//!
//! Every approximation here depends on the rotation only through the optical axis
//! `z = R_wc e_3`, and on the positions only through the unit bearing `u = (p_w - t_wc)/|p_w - t_wc|`
//! (eq. `quad_vis_approx`: `cos(theta) = z^T u`). The positional vector is written
//! `v_p(u) = A s(u)`, with `s(u)` the *positional samples* and `A` a fixed symmetric linear map:
//! the identity for polynomials, `K^{-1}` for the GP (eq. `gp_vis_approx`). Keeping `A` apart lets
//! the build apply it once per lattice point after the sum over landmarks.

mod gp;
mod polynomial;
mod polynomial_fit;
mod sigmoid;

pub use gp::{GpParams, GpVisibility, golden_spiral_axes};
pub use polynomial::{MAX_POLYNOMIAL_ORDER, PolynomialVisibility, QuadraticVisibility};
pub use polynomial_fit::{FitMethod, PolynomialFit, fit_monotone_polynomial};
pub use sigmoid::sigmoid_visibility;

use serde::{Deserialize, Serialize};

use crate::Vector3;

/// A visibility approximation of the separable form of eq. `general_vis_approx`.
pub trait VisibilityApprox {
    /// `N_v`, the length of `v_r` and `v_p`.
    fn len(&self) -> usize;
    /// Never true for a valid model (kept for clippy's `len_without_is_empty`).
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// `v_r(z)`, the rotational vector, written into `out` (length `N_v`).
    fn rotational(&self, z: &Vector3, out: &mut [f64]);
    /// `d v_r / d z`, one gradient per entry of `v_r`.
    fn rotational_jacobian(&self, z: &Vector3, out: &mut [Vector3]);
    /// The positional samples `s(u)` (length `N_v`), `v_p = A s`.
    fn positional_samples(&self, u: &Vector3, out: &mut [f64]);
    /// The positional samples of many bearings at once (the build's hot path):
    /// `out[g * ld + i] = s_g(u_i)` for `u_i = (ux[i], uy[i], uz[i])`, i.e. an `L x N_v`
    /// column-major matrix with leading dimension `ld >= L`.
    fn positional_samples_batch(
        &self,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        out: &mut [f64],
        ld: usize,
    ) {
        let n = self.len();
        let mut tmp = vec![0.0; n];
        for i in 0..ux.len() {
            self.positional_samples(&Vector3::new(ux[i], uy[i], uz[i]), &mut tmp);
            for g in 0..n {
                out[g * ld + i] = tmp[g];
            }
        }
    }
    /// `d s / d u`, one gradient per sample.
    fn positional_samples_jacobian(&self, u: &Vector3, out: &mut [Vector3]);
    /// Applies `A` in place to the column-major `N_v x cols` matrix `data`.
    fn apply_positional_map(&self, data: &mut [f64], cols: usize);
    /// Applies `A` in place to the row-major `N_v x width` matrix `data` (a factor as the field
    /// stores it: one row of `width` numbers per component). The identity unless overridden.
    fn apply_positional_map_rows(&self, _data: &mut [f64], _width: usize) {}
    /// `v_p(u) = A s(u)`.
    fn positional(&self, u: &Vector3, out: &mut [f64]) {
        self.positional_samples(u, out);
        self.apply_positional_map(out, 1);
    }
    /// The approximated visibility `v_r(z)^T v_p(u)`.
    fn visibility(&self, z: &Vector3, u: &Vector3) -> f64 {
        let n = self.len();
        let mut r = vec![0.0; n];
        let mut p = vec![0.0; n];
        self.rotational(z, &mut r);
        self.positional(u, &mut p);
        r.iter().zip(&p).map(|(a, b)| a * b).sum()
    }
    /// A short name, e.g. `quad:0.5`, `gp:70`, `poly:4`.
    fn name(&self) -> String;
}

/// The visibility models a field can own: one value, no global state.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum VisibilityModel {
    /// Eq. `quad_vis_approx` with the conditions of eq. `quadratic_conditions`.
    Quadratic(QuadraticVisibility),
    /// Eq. `poly_vis_approx`, any order.
    Polynomial(PolynomialVisibility),
    /// Eq. `gp_vis_approx`.
    Gp(GpVisibility),
}

macro_rules! dispatch {
    ($self:ident, $m:ident => $e:expr) => {
        match $self {
            VisibilityModel::Quadratic($m) => $e,
            VisibilityModel::Polynomial($m) => $e,
            VisibilityModel::Gp($m) => $e,
        }
    };
}

impl VisibilityApprox for VisibilityModel {
    fn len(&self) -> usize {
        dispatch!(self, m => m.len())
    }
    fn rotational(&self, z: &Vector3, out: &mut [f64]) {
        dispatch!(self, m => m.rotational(z, out))
    }
    fn rotational_jacobian(&self, z: &Vector3, out: &mut [Vector3]) {
        dispatch!(self, m => m.rotational_jacobian(z, out))
    }
    fn positional_samples(&self, u: &Vector3, out: &mut [f64]) {
        dispatch!(self, m => m.positional_samples(u, out))
    }
    fn positional_samples_jacobian(&self, u: &Vector3, out: &mut [Vector3]) {
        dispatch!(self, m => m.positional_samples_jacobian(u, out))
    }
    fn positional_samples_batch(
        &self,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        out: &mut [f64],
        ld: usize,
    ) {
        dispatch!(self, m => m.positional_samples_batch(ux, uy, uz, out, ld))
    }
    fn apply_positional_map(&self, data: &mut [f64], cols: usize) {
        dispatch!(self, m => m.apply_positional_map(data, cols))
    }
    fn apply_positional_map_rows(&self, data: &mut [f64], width: usize) {
        dispatch!(self, m => m.apply_positional_map_rows(data, width))
    }
    fn name(&self) -> String {
        dispatch!(self, m => m.name())
    }
}

impl VisibilityModel {
    /// Half the horizontal field of view (degrees) of the camera the model stands for: the
    /// quadratic's `alpha` (eq. `quadratic_conditions`), the GP's `hfov_deg`; `None` for a
    /// polynomial given by its coefficients, which names no camera.
    pub fn half_fov_deg(&self) -> Option<f64> {
        match self {
            VisibilityModel::Quadratic(m) => Some(m.alpha().to_degrees()),
            VisibilityModel::Polynomial(_) => None,
            VisibilityModel::Gp(m) => Some(m.params().hfov_deg),
        }
    }
}

impl From<QuadraticVisibility> for VisibilityModel {
    fn from(m: QuadraticVisibility) -> Self {
        Self::Quadratic(m)
    }
}
impl From<PolynomialVisibility> for VisibilityModel {
    fn from(m: PolynomialVisibility) -> Self {
        Self::Polynomial(m)
    }
}
impl From<GpVisibility> for VisibilityModel {
    fn from(m: GpVisibility) -> Self {
        Self::Gp(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_fov_is_the_camera_the_model_was_made_for() {
        let q: VisibilityModel = QuadraticVisibility::new(30f64.to_radians(), 0.5)
            .map(Into::into)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!((q.half_fov_deg().unwrap_or(f64::NAN) - 30.0).abs() < 1e-12);
        let g: VisibilityModel = GpVisibility::shipped(30)
            .map(Into::into)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.half_fov_deg(), Some(45.0));
        let p: VisibilityModel = PolynomialVisibility::constant(1.0)
            .map(Into::into)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.half_fov_deg(), None);
    }
}
