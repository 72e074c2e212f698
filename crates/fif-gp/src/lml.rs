//! The GP log marginal likelihood of the visibility samples and its analytic gradient
//! (Sec. IV "GP Regression": "the length scale l is optimized following the standard approach of
//! maximizing the marginal likelihood", Rasmussen & Williams eqs. 2.30 and 5.9).
//!
//! With the squared-exponential kernel on unit vectors of the paper,
//! `k(a, b) = s2 exp(-|a - b|^2 / (2 l^2))`, the covariance of the `N` samples is
//! `K = s2 K0(l) + noise I`, `K0(l)_ij = exp(-D_ij / (2 l^2))`, `D_ij = |z_i - z_j|^2`, and
//!
//! `log p(y | Z, l, s2) = -1/2 y^T K^-1 y - 1/2 log|K| - N/2 log(2 pi)`            (R&W 2.30)
//!
//! `d/d theta = 1/2 tr((alpha alpha^T - K^-1) dK/dtheta)`, `alpha = K^-1 y`            (R&W 5.9)
//!
//! with `dK/d log l = s2 K0 .* D / l^2` and `dK/d log s2 = s2 K0` (the noise is fixed).
//! Every solve goes through a Cholesky factor `K = L L^T`; `K^-1` is formed (from `L`) only for
//! the trace term of the gradient.

use fif_core::Vector3;
use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use crate::error::{GpFitError, Result, invalid};

/// The jitter policy: when the Cholesky factorisation of `K` fails (or leaves a pivot at the
/// rounding level, see [`PIVOT_FLOOR_FACTOR`]), `j * mean(diag K)` is added
/// to the diagonal for `j` = 1e-10, 1e-9, ..., up to this value, the first that succeeds kept.
pub const MAX_RELATIVE_JITTER: f64 = 1e-6;

/// A factorisation counts as failed when a squared pivot `L_ii^2` is below
/// `N * f64::EPSILON * mean(diag K)`: such a pivot is rounding noise (the matrix is numerically
/// singular), and the factor would give garbage solves even though it "succeeded".
pub const PIVOT_FLOOR_FACTOR: f64 = f64::EPSILON;

/// The relative jitters tried in order (see [`MAX_RELATIVE_JITTER`]).
pub(crate) const RELATIVE_JITTERS: [f64; 5] = [1e-10, 1e-9, 1e-8, 1e-7, MAX_RELATIVE_JITTER];

/// A Cholesky factor with the jitter that made it possible.
pub(crate) struct Factor {
    pub chol: Cholesky<f64, Dyn>,
    /// The absolute value added to the diagonal (0 when none was needed).
    pub jitter: f64,
}

/// Factorises the symmetric `k` with the jitter policy of [`MAX_RELATIVE_JITTER`]; `None` when
/// even the largest jitter fails or `k` is not finite.
pub(crate) fn factor_with_jitter(k: DMatrix<f64>) -> Option<Factor> {
    let n = k.nrows();
    if n == 0 || k.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mean_diag = k.diagonal().sum() / n as f64;
    if !(mean_diag.is_finite() && mean_diag > 0.0) {
        return None;
    }
    let floor = n as f64 * PIVOT_FLOOR_FACTOR * mean_diag;
    if let Some(chol) = Cholesky::new(k.clone())
        && sound_factor(&chol, floor)
    {
        return Some(Factor { chol, jitter: 0.0 });
    }
    for rel in RELATIVE_JITTERS {
        let jitter = rel * mean_diag;
        let mut kj = k.clone();
        for i in 0..n {
            kj[(i, i)] += jitter;
        }
        if let Some(chol) = Cholesky::new(kj)
            && sound_factor(&chol, floor)
        {
            return Some(Factor { chol, jitter });
        }
    }
    None
}

/// Every pivot finite and `L_ii^2 >= floor` (see [`PIVOT_FLOOR_FACTOR`]).
fn sound_factor(c: &Cholesky<f64, Dyn>, floor: f64) -> bool {
    let l = c.l_dirty();
    (0..l.nrows()).all(|i| l[(i, i)].is_finite() && l[(i, i)] * l[(i, i)] >= floor)
}

/// `log|K|` from its Cholesky factor: `2 sum log L_ii`.
pub(crate) fn log_det(c: &Cholesky<f64, Dyn>) -> f64 {
    let l = c.l_dirty();
    2.0 * (0..l.nrows()).map(|i| l[(i, i)].ln()).sum::<f64>()
}

/// `y^T K^-1 y = |L^-1 y|^2` by forward substitution on the factor (non-negative by construction).
pub(crate) fn quad_form(c: &Cholesky<f64, Dyn>, y: &DVector<f64>) -> f64 {
    let l = c.l_dirty();
    let n = y.len();
    let mut z = y.clone();
    for i in 0..n {
        let mut s = z[i];
        for j in 0..i {
            s -= l[(i, j)] * z[j];
        }
        z[i] = s / l[(i, i)];
    }
    z.norm_squared()
}

/// The squared chordal distances `D_ij = |z_i - z_j|^2` of the sample axes.
pub(crate) fn squared_distances(axes: &[Vector3]) -> DMatrix<f64> {
    let n = axes.len();
    DMatrix::from_fn(n, n, |i, j| (axes[i] - axes[j]).norm_squared())
}

/// The unit-variance kernel matrix `K0(l)_ij = exp(-D_ij / (2 l^2))` (full, symmetric).
pub(crate) fn unit_kernel(d2: &DMatrix<f64>, length_scale: f64) -> DMatrix<f64> {
    let s = 1.0 / (2.0 * length_scale * length_scale);
    let n = d2.nrows();
    let mut k = DMatrix::zeros(n, n);
    for j in 0..n {
        k[(j, j)] = 1.0;
        for i in j + 1..n {
            let v = (-d2[(i, j)] * s).exp();
            k[(i, j)] = v;
            k[(j, i)] = v;
        }
    }
    k
}

/// One evaluation of the log marginal likelihood.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Evaluation {
    /// `log p(y | Z, l, s2)` (R&W 2.30) of the (possibly jittered) `K`.
    pub value: f64,
    /// Its gradient with respect to `(log l, log s2)` (R&W 5.9); zeros when not requested.
    pub grad: [f64; 2],
    /// The jitter added to the diagonal (absolute; 0 when none was needed).
    pub jitter: f64,
}

/// The log marginal likelihood (and, when `want_grad`, its gradient) on precomputed squared
/// distances. `None` when `K` cannot be factorised even with the jitter policy or a result is not
/// finite.
pub(crate) fn evaluate(
    d2: &DMatrix<f64>,
    y: &DVector<f64>,
    length_scale: f64,
    variance: f64,
    noise: f64,
    want_grad: bool,
) -> Option<Evaluation> {
    let n = y.len();
    let k0 = unit_kernel(d2, length_scale);
    let mut k = &k0 * variance;
    for i in 0..n {
        k[(i, i)] += noise;
    }
    let Factor { chol, jitter } = factor_with_jitter(k)?;
    let value = -0.5 * quad_form(&chol, y)
        - 0.5 * log_det(&chol)
        - 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln();
    if !value.is_finite() {
        return None;
    }
    let mut grad = [0.0; 2];
    if want_grad {
        let alpha = chol.solve(y);
        let w = chol.inverse();
        let inv_l2 = 1.0 / (length_scale * length_scale);
        let (mut gl, mut gs) = (0.0, 0.0);
        for j in 0..n {
            for i in 0..n {
                // (alpha alpha^T - K^-1)_ij (s2 K0)_ij
                let a = (alpha[i] * alpha[j] - w[(i, j)]) * variance * k0[(i, j)];
                gs += a;
                gl += a * d2[(i, j)] * inv_l2;
            }
        }
        grad = [0.5 * gl, 0.5 * gs];
        if !(grad[0].is_finite() && grad[1].is_finite()) {
            return None;
        }
    }
    Some(Evaluation {
        value,
        grad,
        jitter,
    })
}

/// Checks one landmark's targets: one per sample axis (`n`), finite, not identically zero.
pub(crate) fn check_targets(y: &[f64], n: usize) -> Result<()> {
    if y.len() != n {
        return Err(invalid(
            "number of targets",
            y.len(),
            &format!("must equal the number of sample axes ({n})"),
        ));
    }
    if let Some(v) = y.iter().find(|v| !v.is_finite()) {
        return Err(invalid("target", v, "must be finite"));
    }
    if y.iter().all(|v| *v == 0.0) {
        return Err(invalid(
            "targets",
            "all zero",
            "the variance is then undetermined",
        ));
    }
    Ok(())
}

/// Checks the sample axes and targets of one landmark: non-empty, equal lengths, finite,
/// unit-free axes finite, `y` not identically zero.
pub(crate) fn check_data(axes: &[Vector3], y: &[f64], noise: f64) -> Result<()> {
    if axes.len() < 2 {
        return Err(invalid(
            "number of sample axes",
            axes.len(),
            "need at least 2 (the length scale is undetermined otherwise)",
        ));
    }
    if let Some(a) = axes.iter().find(|a| !a.iter().all(|v| v.is_finite())) {
        return Err(invalid("sample axis", format!("{a:?}"), "must be finite"));
    }
    check_targets(y, axes.len())?;
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(invalid("noise", noise, "must be finite and >= 0"));
    }
    Ok(())
}

/// The GP log marginal likelihood `log p(y | Z, l, s2)` (R&W eq. 2.30, Sec. IV "GP Regression")
/// of the targets `y` at the unit sample axes `axes`, for the squared-exponential kernel with
/// length scale `length_scale`, variance `variance` and fixed noise variance `noise`, and its
/// analytic gradient with respect to `(log l, log s2)` (R&W eq. 5.9).
///
/// `K` is factorised by Cholesky; if that fails the jitter policy of [`MAX_RELATIVE_JITTER`]
/// applies and value and gradient are those of the jittered matrix. Errors on bad input, or
/// [`GpFitError::NotPositiveDefinite`] when even the largest jitter fails.
pub fn log_marginal_likelihood(
    axes: &[Vector3],
    y: &[f64],
    length_scale: f64,
    variance: f64,
    noise: f64,
) -> Result<(f64, [f64; 2])> {
    check_data(axes, y, noise)?;
    if !(length_scale.is_finite() && length_scale > 0.0) {
        return Err(invalid(
            "length_scale",
            length_scale,
            "must be finite and > 0",
        ));
    }
    if !(variance.is_finite() && variance > 0.0) {
        return Err(invalid("variance", variance, "must be finite and > 0"));
    }
    let d2 = squared_distances(axes);
    let yv = DVector::from_column_slice(y);
    evaluate(&d2, &yv, length_scale, variance, noise, true)
        .map(|e| (e.value, e.grad))
        .ok_or(GpFitError::NotPositiveDefinite {
            length_scale,
            variance,
            noise,
            max_jitter: MAX_RELATIVE_JITTER * (variance + noise),
        })
}
