//! Least-squares fit of a monotone polynomial in `cos(theta)` to the sigmoid visibility
//! (eq. `poly_vis_approx` fitted to eq. `sigmoid_vis_func`; the paper names this as future work).
//!
//! Procedure (deterministic, documented so that others can reproduce it exactly):
//! 1. Targets `y_m = v_sig(c_m)` on `M = 2001` points `c_m = -1 + 2 m / (M - 1)`, uniform in
//!    `cos(theta)` (uniform over the sphere of directions).
//! 2. The polynomial is written in the Chebyshev basis `T_0..T_p` of `c` (well conditioned).
//! 3. Monotonicity in `|theta|` is imposed as `v'(c_k) >= 1e-4` at `K = 401` points `c_k` uniform in
//!    `[-1, 1]`: a least-squares problem with linear inequality constraints (LSI), solved exactly
//!    by the Lawson-Hanson reduction LSI -> least-distance programming -> non-negative least
//!    squares (active-set NNLS).
//! 4. The Chebyshev coefficients are converted to the power basis of `cos(theta)`.
//! 5. The result is checked: `v` must be non-decreasing on 4001 points. When the NNLS solution is
//!    not accurate enough for that (high orders), the fit falls back to ordered Bernstein
//!    coefficients in `x = (c + 1)/2` (non-decreasing `b_j`, a sufficient condition for
//!    monotonicity, so a looser fit), also by NNLS. [`PolynomialFit::method`] says which.

use nalgebra::{DMatrix, DVector};

use super::polynomial::{MAX_POLYNOMIAL_ORDER, PolynomialVisibility};
use super::sigmoid::sigmoid_visibility;
use crate::error::{FifError, Result};

/// Number of fit points in `cos(theta)`.
pub const FIT_POINTS: usize = 2001;

/// A fitted polynomial and its residuals on the fit grid.
#[derive(Debug, Clone)]
pub struct PolynomialFit {
    /// The model.
    pub polynomial: PolynomialVisibility,
    /// Root-mean-square residual.
    pub rms_error: f64,
    /// Largest absolute residual.
    pub max_error: f64,
    /// Which procedure produced it.
    pub method: FitMethod,
}

/// How a monotone fit was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitMethod {
    /// Steps 2-4 of the module docs (the result passed the monotonicity check).
    ConstrainedLeastSquares,
    /// The fallback when it did not: ordered Bernstein coefficients (monotone by construction).
    OrderedBernstein,
}

fn binom(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let mut r = 1.0;
    for i in 0..k {
        r = r * (n - i) as f64 / (i + 1) as f64;
    }
    r
}

/// Lawson-Hanson NNLS: `min |A x - y|` subject to `x >= 0`.
fn nnls(a: &DMatrix<f64>, y: &DVector<f64>) -> DVector<f64> {
    let n = a.ncols();
    let gram = a.transpose() * a;
    let aty = a.transpose() * y;
    let mut x = DVector::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * gram.diagonal().max().max(1.0);
    let solve_passive = |passive: &[bool]| -> DVector<f64> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let k = idx.len();
        let g = DMatrix::from_fn(k, k, |r, c| gram[(idx[r], idx[c])]);
        let b = DVector::from_fn(k, |r, _| aty[idx[r]]);
        let s = g
            .svd(true, true)
            .solve(&b, 1e-14)
            .unwrap_or_else(|_| DVector::zeros(k));
        let mut full = DVector::zeros(n);
        for (r, &j) in idx.iter().enumerate() {
            full[j] = s[r];
        }
        full
    };
    for _outer in 0..(10 * n + 10) {
        let w = &aty - &gram * &x;
        let cand = (0..n)
            .filter(|&j| !passive[j])
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        match cand {
            Some(t) if w[t] > tol => passive[t] = true,
            _ => break,
        }
        for _inner in 0..(10 * n + 10) {
            let s = solve_passive(&passive);
            if (0..n).all(|j| !passive[j] || s[j] > 0.0) {
                x = s;
                break;
            }
            let mut step = f64::INFINITY;
            for j in 0..n {
                if passive[j] && s[j] <= 0.0 {
                    step = step.min(x[j] / (x[j] - s[j]));
                }
            }
            x += (s - &x) * step;
            for j in 0..n {
                if passive[j] && x[j] <= 1e-15 {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
        }
    }
    x
}

/// The fit grid `c_m` (step 1 of the module docs) and the sigmoid targets `y_m` there.
fn fit_targets(alpha: f64, k_s: f64) -> (Vec<f64>, DVector<f64>) {
    let m = FIT_POINTS;
    let ca = alpha.cos();
    let cs: Vec<f64> = (0..m)
        .map(|i| -1.0 + 2.0 * i as f64 / (m - 1) as f64)
        .collect();
    let y = DVector::from_iterator(m, cs.iter().map(|&c| sigmoid_visibility(c, ca, k_s)));
    (cs, y)
}

/// Fallback: Bernstein coefficients `b_0 <= .. <= b_p` in `x = (c + 1)/2` (monotone by
/// construction, a sufficient condition, so a looser fit), by NNLS on their increments.
fn fit_bernstein(order: usize, cs: &[f64], y: &DVector<f64>) -> Result<PolynomialVisibility> {
    let p = order;
    let m = cs.len();
    // Bernstein basis values.
    let bern = DMatrix::from_fn(m, p + 1, |r, j| {
        let x = (cs[r] + 1.0) / 2.0;
        binom(p, j) * x.powi(j as i32) * (1.0 - x).powi((p - j) as i32)
    });
    // Columns: b0+, b0-, delta_1..delta_p (delta_i adds to b_j for j >= i).
    let a = DMatrix::from_fn(m, p + 2, |r, col| match col {
        0 => 1.0,
        1 => -1.0,
        _ => {
            let i = col - 1;
            (i..=p).map(|j| bern[(r, j)]).sum()
        }
    });
    let theta = nnls(&a, y);
    let mut b = vec![theta[0] - theta[1]; p + 1];
    for j in 1..=p {
        b[j] = b[j - 1] + theta[j + 1];
    }
    // Bernstein -> power basis in x -> power basis in c.
    let mut ax = vec![0.0; p + 1];
    for j in 0..=p {
        for mm in j..=p {
            let sign = if (mm - j) % 2 == 0 { 1.0 } else { -1.0 };
            ax[mm] += b[j] * binom(p, j) * binom(p - j, mm - j) * sign;
        }
    }
    let mut ac = vec![0.0; p + 1];
    for mm in 0..=p {
        let scale = ax[mm] / 2f64.powi(mm as i32);
        for l in 0..=mm {
            ac[l] += scale * binom(mm, l);
        }
    }
    PolynomialVisibility::from_coefficients(ac)
}

/// Derivative constraint points.
pub const MONOTONE_POINTS: usize = 401;
/// The constraints are `v'(c_k) >= MONOTONE_SLACK` (changes values by at most 2e-4 over [-1, 1]; it absorbs the NNLS solution's
/// inaccuracy in the active constraints).
pub const MONOTONE_SLACK: f64 = 1e-4;

/// `T_j(c)` and `T_j'(c)` for `j = 0..=p`.
fn chebyshev(p: usize, c: f64) -> (Vec<f64>, Vec<f64>) {
    let mut t = vec![0.0; p + 1];
    let mut dt = vec![0.0; p + 1];
    t[0] = 1.0;
    if p >= 1 {
        t[1] = c;
        dt[1] = 1.0;
    }
    for j in 2..=p {
        t[j] = 2.0 * c * t[j - 1] - t[j - 2];
        dt[j] = 2.0 * t[j - 1] + 2.0 * c * dt[j - 1] - dt[j - 2];
    }
    (t, dt)
}

/// Whether `v` is non-decreasing in `cos(theta)` on 4001 points.
fn is_monotone(v: &PolynomialVisibility) -> bool {
    let mut prev = v.eval_cos(-1.0);
    for i in 1..=4000 {
        let x = v.eval_cos(-1.0 + 2.0 * i as f64 / 4000.0);
        if x < prev - 1e-12 {
            return false;
        }
        prev = x;
    }
    true
}

/// Fits the monotone polynomial of `order` to `v_sig` with half FoV `alpha` (radians) and
/// steepness `k_s`, as described in the module docs.
pub fn fit_monotone_polynomial(order: usize, alpha: f64, k_s: f64) -> Result<PolynomialFit> {
    if order > MAX_POLYNOMIAL_ORDER {
        return Err(FifError::InvalidParameter {
            what: "polynomial order".into(),
            value: order.to_string(),
            why: format!("must be 0..={MAX_POLYNOMIAL_ORDER}"),
        });
    }
    // Written as negations so that NaN is rejected.
    if !(alpha > 0.0 && alpha < std::f64::consts::PI && k_s.is_finite() && k_s > 0.0) {
        return Err(FifError::InvalidParameter {
            what: "polynomial fit alpha/k_s".into(),
            value: format!("{alpha}/{k_s}"),
            why: "alpha in (0, pi), k_s > 0".into(),
        });
    }
    let p = order;
    let n = p + 1;
    let (cs, y) = fit_targets(alpha, k_s);
    let m = cs.len();
    let e = DMatrix::from_fn(m, n, |r, j| chebyshev(p, cs[r]).0[j]);
    // LSI: min |E a - y| s.t. G a >= 0, G = derivative rows at the constraint points.
    let g = DMatrix::from_fn(MONOTONE_POINTS, n, |r, j| {
        let c = -1.0 + 2.0 * r as f64 / (MONOTONE_POINTS - 1) as f64;
        chebyshev(p, c).1[j]
    });
    let qr = e.clone().qr();
    let rmat = qr.r();
    let ft = qr.q().transpose() * &y;
    let rinv = rmat
        .clone()
        .try_inverse()
        .ok_or_else(|| FifError::InvalidParameter {
            what: "polynomial fit".into(),
            value: order.to_string(),
            why: "singular design matrix".into(),
        })?;
    // z = R a - ft: constraints G R^-1 z >= h - G R^-1 ft (LDP: min |z|), with the small slope
    // floor h = MONOTONE_SLACK so that round-off in the active constraints cannot make v' < 0.
    let gh = &g * &rinv;
    let hh = (&gh * &ft).map(|v| MONOTONE_SLACK - v);
    // LDP via NNLS: E' = [gh^T; hh^T], f' = e_{n}; z = -r[..n] / r[n].
    let mut ep = DMatrix::zeros(n + 1, MONOTONE_POINTS);
    for k in 0..MONOTONE_POINTS {
        for j in 0..n {
            ep[(j, k)] = gh[(k, j)];
        }
        ep[(n, k)] = hh[k];
    }
    let mut fp = DVector::zeros(n + 1);
    fp[n] = 1.0;
    let u = nnls(&ep, &fp);
    let r = &ep * &u - &fp;
    let z = if r[n].abs() > 1e-300 {
        DVector::from_fn(n, |j, _| -r[j] / r[n])
    } else {
        DVector::zeros(n)
    };
    let a = &rinv * (z + ft);
    // Chebyshev -> power basis.
    let mut tpow: Vec<Vec<f64>> = vec![vec![0.0; n]; n];
    tpow[0][0] = 1.0;
    if p >= 1 {
        tpow[1][1] = 1.0;
    }
    for j in 2..=p {
        for k in 0..n {
            let shifted = if k > 0 { 2.0 * tpow[j - 1][k - 1] } else { 0.0 };
            tpow[j][k] = shifted - tpow[j - 2][k];
        }
    }
    let mut ac = vec![0.0; n];
    for j in 0..n {
        for k in 0..n {
            ac[k] += a[j] * tpow[j][k];
        }
    }
    let lsi = PolynomialVisibility::from_coefficients(ac)?;
    let (polynomial, method) = if is_monotone(&lsi) {
        (lsi, FitMethod::ConstrainedLeastSquares)
    } else {
        (fit_bernstein(order, &cs, &y)?, FitMethod::OrderedBernstein)
    };
    if !is_monotone(&polynomial) {
        return Err(FifError::InvalidParameter {
            what: "monotone polynomial fit".into(),
            value: order.to_string(),
            why: "no monotone fit found".into(),
        });
    }
    let res: Vec<f64> = cs
        .iter()
        .zip(y.iter())
        .map(|(&c, &t)| polynomial.eval_cos(c) - t)
        .collect();
    let rms_error = (res.iter().map(|r| r * r).sum::<f64>() / m as f64).sqrt();
    let max_error = res.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    Ok(PolynomialFit {
        polynomial,
        rms_error,
        max_error,
        method,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_are_monotone_at_every_order_and_improve_where_the_constrained_fit_applies() {
        let alpha = std::f64::consts::FRAC_PI_4;
        let mut last = f64::INFINITY;
        for order in [1, 2, 4, 6, 8] {
            let fit = fit_monotone_polynomial(order, alpha, 15.0).unwrap();
            assert_eq!(
                fit.method,
                FitMethod::ConstrainedLeastSquares,
                "order {order}"
            );
            assert!(
                fit.rms_error <= last + 1e-12,
                "order {order}: {} > {last}",
                fit.rms_error
            );
            last = fit.rms_error;
        }
        assert!(last < 0.045, "order-8 rms {last}");
        for order in 0..=MAX_POLYNOMIAL_ORDER {
            let fit = fit_monotone_polynomial(order, alpha, 15.0).unwrap();
            let mut prev = f64::NEG_INFINITY;
            for i in 0..=1000 {
                let c = -1.0 + 2.0 * i as f64 / 1000.0;
                let v = fit.polynomial.eval_cos(c);
                assert!(
                    v >= prev - 1e-12,
                    "order {order} ({:?}) not monotone at c = {c}",
                    fit.method
                );
                prev = v;
            }
        }
    }

    #[test]
    fn linear_fit_is_the_unconstrained_least_squares_line() {
        // The LS line through a non-decreasing target has a positive slope, so the constraint is
        // inactive and the fit must equal the closed-form regression.
        let alpha = std::f64::consts::FRAC_PI_4;
        let fit = fit_monotone_polynomial(1, alpha, 15.0).unwrap();
        let m = FIT_POINTS;
        let cs: Vec<f64> = (0..m)
            .map(|i| -1.0 + 2.0 * i as f64 / (m - 1) as f64)
            .collect();
        let ys: Vec<f64> = cs
            .iter()
            .map(|&c| sigmoid_visibility(c, alpha.cos(), 15.0))
            .collect();
        let (mc, my) = (
            cs.iter().sum::<f64>() / m as f64,
            ys.iter().sum::<f64>() / m as f64,
        );
        let sxy: f64 = cs.iter().zip(&ys).map(|(c, y)| (c - mc) * (y - my)).sum();
        let sxx: f64 = cs.iter().map(|c| (c - mc) * (c - mc)).sum();
        let slope = sxy / sxx;
        let c = fit.polynomial.coefficients();
        assert!((c[1] - slope).abs() < 1e-10, "{} vs {slope}", c[1]);
        assert!((c[0] - (my - slope * mc)).abs() < 1e-10);
    }
}
