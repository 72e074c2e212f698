//! Polynomial visibility in `cos(theta)` (eq. `poly_vis_approx`) and its quadratic special case
//! (eqs. `quad_vis_approx`, `quad_vis_component`, `quadratic_conditions`).
//!
//! `v(theta) = sum_d c_d (z^T u)^d`. Expanding `(z^T u)^d` with the multinomial theorem gives one
//! term per monomial `u^a = u_1^a1 u_2^a2 u_3^a3` of degree `|a| = d`:
//! `v_r[a] = c_d * d!/(a1! a2! a3!) * z^a` and `v_p[a] = u^a`. For order 2 these are exactly the
//! 10-vectors of eq. `quad_vis_component`.

use serde::{Deserialize, Serialize};

use super::VisibilityApprox;
use crate::Vector3;
use crate::error::{FifError, Result};

/// Highest polynomial order accepted (the vectors have `(p+1)(p+2)(p+3)/6` entries).
pub const MAX_POLYNOMIAL_ORDER: usize = 16;

/// Visibility `sum_d c_d cos(theta)^d` in the separable form.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(into = "PolynomialRepr", try_from = "PolynomialRepr")]
pub struct PolynomialVisibility {
    coefficients: Vec<f64>,
    exponents: Vec<[u8; 3]>,
    /// `c_{|a|} * multinomial(a)` per monomial.
    weights: Vec<f64>,
    /// Per monomial of degree >= 1: `(parent, axis)` with `u^a = u^parent * u_axis`.
    parents: Vec<(usize, usize)>,
}

#[derive(Serialize, Deserialize)]
struct PolynomialRepr {
    coefficients: Vec<f64>,
}

impl From<PolynomialVisibility> for PolynomialRepr {
    fn from(p: PolynomialVisibility) -> Self {
        Self {
            coefficients: p.coefficients,
        }
    }
}

impl TryFrom<PolynomialRepr> for PolynomialVisibility {
    type Error = FifError;
    fn try_from(r: PolynomialRepr) -> Result<Self> {
        Self::from_coefficients(r.coefficients)
    }
}

fn factorial(n: usize) -> f64 {
    (1..=n).map(|k| k as f64).product()
}

impl PolynomialVisibility {
    /// From the coefficients `c_0, c_1, ..., c_p` of `cos(theta)^0 .. cos(theta)^p`.
    pub fn from_coefficients(coefficients: Vec<f64>) -> Result<Self> {
        if coefficients.is_empty() || coefficients.len() > MAX_POLYNOMIAL_ORDER + 1 {
            return Err(FifError::InvalidParameter {
                what: "polynomial order".into(),
                value: coefficients.len().saturating_sub(1).to_string(),
                why: format!("must be 0..={MAX_POLYNOMIAL_ORDER}"),
            });
        }
        if let Some(c) = coefficients.iter().find(|c| !c.is_finite()) {
            return Err(FifError::NotFinite {
                what: "polynomial coefficient".into(),
                value: *c,
            });
        }
        let mut exponents = Vec::new();
        let mut weights = Vec::new();
        for (d, &c) in coefficients.iter().enumerate() {
            for a1 in (0..=d).rev() {
                for a2 in (0..=d - a1).rev() {
                    let a3 = d - a1 - a2;
                    exponents.push([a1 as u8, a2 as u8, a3 as u8]);
                    let mult = factorial(d) / (factorial(a1) * factorial(a2) * factorial(a3));
                    weights.push(c * mult);
                }
            }
        }
        let parents = exponents
            .iter()
            .map(|a| {
                let Some(axis) = (0..3).find(|&k| a[k] > 0) else {
                    return (0, 0);
                };
                let mut b = *a;
                b[axis] -= 1;
                (
                    exponents
                        .iter()
                        .position(|e| *e == b)
                        .expect("graded order holds every parent"),
                    axis,
                )
            })
            .collect();
        Ok(Self {
            coefficients,
            exponents,
            weights,
            parents,
        })
    }

    /// The constant visibility `c`, for tests where the model must be exact.
    pub fn constant(c: f64) -> Result<Self> {
        Self::from_coefficients(vec![c])
    }

    /// The coefficients `c_0..c_p`.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The order `p`.
    pub fn order(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// `v(theta)` evaluated as a polynomial in `cos(theta)` (Horner).
    pub fn eval_cos(&self, cos_theta: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * cos_theta + c)
    }

    #[inline(always)]
    fn powers(&self, v: &Vector3) -> [[f64; MAX_POLYNOMIAL_ORDER + 1]; 3] {
        let mut pw = [[1.0; MAX_POLYNOMIAL_ORDER + 1]; 3];
        for i in 0..3 {
            for k in 1..=self.order() {
                pw[i][k] = pw[i][k - 1] * v[i];
            }
        }
        pw
    }
}

impl VisibilityApprox for PolynomialVisibility {
    fn len(&self) -> usize {
        self.exponents.len()
    }
    fn rotational(&self, z: &Vector3, out: &mut [f64]) {
        let pw = self.powers(z);
        for (m, a) in self.exponents.iter().enumerate() {
            out[m] = self.weights[m]
                * pw[0][a[0] as usize]
                * pw[1][a[1] as usize]
                * pw[2][a[2] as usize];
        }
    }
    fn rotational_jacobian(&self, z: &Vector3, out: &mut [Vector3]) {
        let pw = self.powers(z);
        for (m, a) in self.exponents.iter().enumerate() {
            let mut g = Vector3::zeros();
            for i in 0..3 {
                if a[i] == 0 {
                    continue;
                }
                let mut v = self.weights[m] * a[i] as f64;
                for k in 0..3 {
                    let e = if k == i {
                        a[k] as usize - 1
                    } else {
                        a[k] as usize
                    };
                    v *= pw[k][e];
                }
                g[i] = v;
            }
            out[m] = g;
        }
    }
    fn positional_samples(&self, u: &Vector3, out: &mut [f64]) {
        let pw = self.powers(u);
        for (m, a) in self.exponents.iter().enumerate() {
            out[m] = pw[0][a[0] as usize] * pw[1][a[1] as usize] * pw[2][a[2] as usize];
        }
    }
    fn positional_samples_batch(
        &self,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        out: &mut [f64],
        ld: usize,
    ) {
        // Graded order: monomial 0 is 1; every later one is its parent (earlier) times one axis.
        let l = ux.len();
        let axes = [ux, &uy[..l], &uz[..l]];
        crate::simd::dispatch(
            #[inline(always)]
            || {
                out[..l].fill(1.0);
                for (m, &(parent, axis)) in self.parents.iter().enumerate().skip(1) {
                    let (head, tail) = out.split_at_mut(m * ld);
                    let src = &head[parent * ld..parent * ld + l];
                    let u = axes[axis];
                    let dst = &mut tail[..l];
                    for i in 0..l {
                        dst[i] = src[i] * u[i];
                    }
                }
            },
        )
    }
    fn positional_samples_jacobian(&self, u: &Vector3, out: &mut [Vector3]) {
        let pw = self.powers(u);
        for (m, a) in self.exponents.iter().enumerate() {
            let mut g = Vector3::zeros();
            for i in 0..3 {
                if a[i] == 0 {
                    continue;
                }
                let mut v = a[i] as f64;
                for k in 0..3 {
                    let e = if k == i {
                        a[k] as usize - 1
                    } else {
                        a[k] as usize
                    };
                    v *= pw[k][e];
                }
                g[i] = v;
            }
            out[m] = g;
        }
    }
    fn apply_positional_map(&self, _data: &mut [f64], _cols: usize) {}
    fn name(&self) -> String {
        format!("poly:{}", self.order())
    }
}

/// The quadratic visibility of eq. `quad_vis_approx`, `v = k2 cos^2 + k1 cos + k0`, with the
/// coefficients fixed by eq. `quadratic_conditions`: `v(0) = 1`, `v(pi) = 0`, `v(alpha) = v_alpha`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(into = "QuadraticRepr", try_from = "QuadraticRepr")]
pub struct QuadraticVisibility {
    alpha: f64,
    v_alpha: f64,
    poly: PolynomialVisibility,
}

#[derive(Serialize, Deserialize)]
struct QuadraticRepr {
    alpha: f64,
    v_alpha: f64,
}

impl From<QuadraticVisibility> for QuadraticRepr {
    fn from(q: QuadraticVisibility) -> Self {
        Self {
            alpha: q.alpha,
            v_alpha: q.v_alpha,
        }
    }
}

impl TryFrom<QuadraticRepr> for QuadraticVisibility {
    type Error = FifError;
    fn try_from(r: QuadraticRepr) -> Result<Self> {
        Self::new(r.alpha, r.v_alpha)
    }
}

impl QuadraticVisibility {
    /// Solves eq. `quadratic_conditions` for `alpha` (half FoV, radians, in `(0, pi)`) and
    /// `v_alpha`: `k1 = 1/2`, `k2 = (v_alpha - 1/2 - cos(alpha)/2) / (cos(alpha)^2 - 1)`,
    /// `k0 = 1/2 - k2`.
    pub fn new(alpha: f64, v_alpha: f64) -> Result<Self> {
        if !(alpha > 0.0 && alpha < std::f64::consts::PI) {
            return Err(FifError::InvalidParameter {
                what: "quadratic alpha".into(),
                value: alpha.to_string(),
                why: "half FoV must be in (0, pi) rad".into(),
            });
        }
        if !(v_alpha > 0.0 && v_alpha < 1.0) {
            return Err(FifError::InvalidParameter {
                what: "quadratic v_alpha".into(),
                value: v_alpha.to_string(),
                why: "the visibility at the FoV boundary must be in (0, 1)".into(),
            });
        }
        let c = alpha.cos();
        let k1 = 0.5;
        let k2 = (v_alpha - 0.5 - 0.5 * c) / (c * c - 1.0);
        let k0 = 0.5 - k2;
        Ok(Self {
            alpha,
            v_alpha,
            poly: PolynomialVisibility::from_coefficients(vec![k0, k1, k2])?,
        })
    }

    /// `[k0, k1, k2]`.
    pub fn coefficients(&self) -> [f64; 3] {
        let c = self.poly.coefficients();
        [c[0], c[1], c[2]]
    }

    /// `alpha` (radians).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `v_alpha`.
    pub fn v_alpha(&self) -> f64 {
        self.v_alpha
    }

    /// `v(theta)` from `cos(theta)`.
    pub fn eval_cos(&self, cos_theta: f64) -> f64 {
        self.poly.eval_cos(cos_theta)
    }
}

impl VisibilityApprox for QuadraticVisibility {
    fn len(&self) -> usize {
        self.poly.len()
    }
    fn rotational(&self, z: &Vector3, out: &mut [f64]) {
        self.poly.rotational(z, out)
    }
    fn rotational_jacobian(&self, z: &Vector3, out: &mut [Vector3]) {
        self.poly.rotational_jacobian(z, out)
    }
    fn positional_samples(&self, u: &Vector3, out: &mut [f64]) {
        self.poly.positional_samples(u, out)
    }
    fn positional_samples_jacobian(&self, u: &Vector3, out: &mut [Vector3]) {
        self.poly.positional_samples_jacobian(u, out)
    }
    fn positional_samples_batch(
        &self,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        out: &mut [f64],
        ld: usize,
    ) {
        self.poly.positional_samples_batch(ux, uy, uz, out, ld)
    }
    fn apply_positional_map(&self, _data: &mut [f64], _cols: usize) {}
    fn name(&self) -> String {
        format!("quad:{}", self.v_alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_meets_its_three_conditions() {
        for (alpha, va) in [
            (std::f64::consts::FRAC_PI_4, 0.5),
            (std::f64::consts::FRAC_PI_4, 0.8),
            (1.0, 0.3),
        ] {
            let q = QuadraticVisibility::new(alpha, va).unwrap();
            assert!((q.eval_cos(1.0) - 1.0).abs() < 1e-14);
            assert!(q.eval_cos(-1.0).abs() < 1e-14);
            assert!((q.eval_cos(alpha.cos()) - va).abs() < 1e-14);
        }
    }

    #[test]
    fn quadratic_half_at_45_deg_has_the_known_minimum() {
        // v_alpha = 0.5 at 45 deg: the parabola dips to about -0.295 (original-implementation facts).
        let q = QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5).unwrap();
        let [_, k1, k2] = q.coefficients();
        let cmin = -k1 / (2.0 * k2);
        assert!(
            (q.eval_cos(cmin) + 0.2955).abs() < 1e-3,
            "{}",
            q.eval_cos(cmin)
        );
    }

    #[test]
    fn separable_form_equals_polynomial_in_cosine() {
        let p = PolynomialVisibility::from_coefficients(vec![0.1, -0.4, 0.7, 0.2, -0.05]).unwrap();
        assert_eq!(p.len(), 35);
        let z = Vector3::new(0.3, -0.5, 0.8).normalize();
        let u = Vector3::new(-0.2, 0.9, 0.1).normalize();
        let sep = p.visibility(&z, &u);
        assert!((sep - p.eval_cos(z.dot(&u))).abs() < 1e-14);
    }

    #[test]
    fn polynomial_jacobians_match_finite_differences() {
        let p = PolynomialVisibility::from_coefficients(vec![0.1, -0.4, 0.7, 0.2]).unwrap();
        let v = Vector3::new(0.3, -0.5, 0.8);
        let n = p.len();
        let mut jr = vec![Vector3::zeros(); n];
        let mut jp = vec![Vector3::zeros(); n];
        p.rotational_jacobian(&v, &mut jr);
        p.positional_samples_jacobian(&v, &mut jp);
        let h = 1e-6;
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = h;
            let (mut rp, mut rm, mut sp, mut sm) =
                (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            p.rotational(&(v + e), &mut rp);
            p.rotational(&(v - e), &mut rm);
            p.positional_samples(&(v + e), &mut sp);
            p.positional_samples(&(v - e), &mut sm);
            for m in 0..n {
                assert!(((rp[m] - rm[m]) / (2.0 * h) - jr[m][i]).abs() < 1e-8);
                assert!(((sp[m] - sm[m]) / (2.0 * h) - jp[m][i]).abs() < 1e-8);
            }
        }
    }
}
