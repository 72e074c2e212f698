//! Least-squares fit of a monotone polynomial in `cos(theta)` to the sigmoid visibility
//! (eq. `poly_vis_approx` fitted to eq. `sigmoid_vis_func`; the paper names this as future work).
//!
//! Procedure (deterministic, documented so that others can reproduce it exactly):
//! 1. Targets `y_m = v_sig(c_m)` on `M` points `c_m = -1 + 2 m / (M - 1)` uniform in `cos(theta)`
//!    (uniform over the sphere of directions), `M = 2001`.
//! 2. The polynomial is written in the Bernstein basis of `x = (c + 1)/2` on `[0, 1]`,
//!    `v = sum_j b_j C(p, j) x^j (1 - x)^(p - j)`. Non-decreasing coefficients `b_0 <= .. <= b_p`
//!    make `v` non-decreasing in `cos(theta)`, i.e. monotone in `|theta|`.
//! 3. With `b_j = b_0 + sum_{i <= j} delta_i`, `delta >= 0` and `b_0 = b0+ - b0-`, the fit is a
//!    non-negative least-squares problem, solved by the Lawson-Hanson active-set method.
//! 4. The Bernstein coefficients are converted to the power basis of `cos(theta)`.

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
    if !(alpha > 0.0 && alpha < std::f64::consts::PI) || !(k_s.is_finite() && k_s > 0.0) {
        return Err(FifError::InvalidParameter {
            what: "polynomial fit alpha/k_s".into(),
            value: format!("{alpha}/{k_s}"),
            why: "alpha in (0, pi), k_s > 0".into(),
        });
    }
    let p = order;
    let m = FIT_POINTS;
    let ca = alpha.cos();
    let cs: Vec<f64> = (0..m)
        .map(|i| -1.0 + 2.0 * i as f64 / (m - 1) as f64)
        .collect();
    let y = DVector::from_iterator(m, cs.iter().map(|&c| sigmoid_visibility(c, ca, k_s)));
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
    let theta = nnls(&a, &y);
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
    let polynomial = PolynomialVisibility::from_coefficients(ac)?;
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
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_are_monotone_and_improve_with_order() {
        let alpha = std::f64::consts::FRAC_PI_4;
        let mut last = f64::INFINITY;
        for order in [1, 2, 4, 6, 8, 12, 16] {
            let fit = fit_monotone_polynomial(order, alpha, 15.0).unwrap();
            assert!(
                fit.rms_error <= last + 1e-12,
                "order {order}: {} > {last}",
                fit.rms_error
            );
            last = fit.rms_error;
            eprintln!(
                "order {order}: rms {:.4} max {:.4}",
                fit.rms_error, fit.max_error
            );
            let mut prev = f64::NEG_INFINITY;
            for i in 0..=1000 {
                let c = -1.0 + 2.0 * i as f64 / 1000.0;
                let v = fit.polynomial.eval_cos(c);
                assert!(v >= prev - 1e-12, "order {order} not monotone at c = {c}");
                prev = v;
            }
        }
        assert!(last < 0.05, "order-16 rms {last}");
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
