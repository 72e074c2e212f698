//! Deterministic, derivative-safe optimisers used by the fit: Brent's bounded 1-D minimiser
//! (golden section with parabolic steps, never evaluating outside its bracket) and a 2-D BFGS
//! with a backtracking (Armijo) line search whose trial points outside the valid region count as
//! failures, so an accepted step never leaves it.

/// Result of [`brent_minimize`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Brent1d {
    pub x: f64,
    pub fx: f64,
    pub evaluations: usize,
}

/// Minimises `f` on `[a, b]` by Brent's method (the bounded variant of R. P. Brent, *Algorithms
/// for Minimization without Derivatives*, ch. 5, as in `fminbound`) to absolute tolerance `xtol`.
/// Non-finite values of `f` are treated as `+inf` (a failed evaluation), so the search moves away
/// from them. Evaluation points lie strictly inside `(a, b)`.
pub(crate) fn brent_minimize(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    max_evaluations: usize,
) -> Brent1d {
    let mut eval = |x: f64| {
        let v = f(x);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    let sqrt_eps = f64::EPSILON.sqrt();
    let golden = 0.5 * (3.0 - 5f64.sqrt());
    let mut fulc = a + golden * (b - a);
    let (mut nfc, mut xf) = (fulc, fulc);
    let (mut rat, mut e) = (0.0f64, 0.0f64);
    let mut fx = eval(xf);
    let mut num = 1;
    let (mut ffulc, mut fnfc) = (fx, fx);
    let mut xm = 0.5 * (a + b);
    let mut tol1 = sqrt_eps * xf.abs() + xtol / 3.0;
    let mut tol2 = 2.0 * tol1;
    let sign = |v: f64| if v >= 0.0 { 1.0 } else { -1.0 };
    while (xf - xm).abs() > tol2 - 0.5 * (b - a) && num < max_evaluations {
        let mut golden_step = true;
        if e.abs() > tol1 {
            golden_step = false;
            let mut r = (xf - nfc) * (fx - ffulc);
            let mut q = (xf - fulc) * (fx - fnfc);
            let mut p = (xf - fulc) * q - (xf - nfc) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            r = e;
            e = rat;
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - xf) && p < q * (b - xf) {
                rat = p / q;
                let x = xf + rat;
                if (x - a) < tol2 || (b - x) < tol2 {
                    rat = tol1 * sign(xm - xf);
                }
            } else {
                golden_step = true;
            }
        }
        if golden_step {
            e = if xf >= xm { a - xf } else { b - xf };
            rat = golden * e;
        }
        let x = xf + sign(rat) * rat.abs().max(tol1);
        let fu = eval(x);
        num += 1;
        if fu <= fx {
            if x >= xf {
                a = xf;
            } else {
                b = xf;
            }
            (fulc, ffulc) = (nfc, fnfc);
            (nfc, fnfc) = (xf, fx);
            (xf, fx) = (x, fu);
        } else {
            if x < xf {
                a = x;
            } else {
                b = x;
            }
            if fu <= fnfc || nfc == xf {
                (fulc, ffulc) = (nfc, fnfc);
                (nfc, fnfc) = (x, fu);
            } else if fu <= ffulc || fulc == xf || fulc == nfc {
                (fulc, ffulc) = (x, fu);
            }
        }
        xm = 0.5 * (a + b);
        tol1 = sqrt_eps * xf.abs() + xtol / 3.0;
        tol2 = 2.0 * tol1;
    }
    Brent1d {
        x: xf,
        fx,
        evaluations: num,
    }
}

/// A point of the 2-D minimisation: position, value, gradient, and an opaque payload (the jitter).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point2 {
    pub x: [f64; 2],
    pub f: f64,
    pub g: [f64; 2],
    pub jitter: f64,
}

/// Halvings of the line search before it gives up (a step of `2^-30` of the quasi-Newton step
/// that still does not lower `f` means the rounding floor of `f` is reached).
const MAX_HALVINGS: usize = 30;

/// Relative rounding level of the objective (see [`bfgs_minimize`]).
const VALUE_NOISE: f64 = 1e-12;

/// Result of [`bfgs_minimize`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bfgs2d {
    pub best: Point2,
    pub iterations: usize,
}

/// Stopping rules of [`bfgs_minimize`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct BfgsSettings {
    pub gradient_tolerance: f64,
    pub relative_tolerance: f64,
    pub max_iterations: usize,
    /// Largest step in any coordinate (the coordinates are logarithms: 1 = a factor e).
    pub max_step: f64,
    /// When set, the initial inverse Hessian is the inverse of a forward-difference Hessian of
    /// the analytic gradient with this step (two extra gradient evaluations), so the first step
    /// is a Newton step; falls back to the identity when that Hessian is not positive definite.
    pub hessian_probe: Option<f64>,
}

/// The inverse of the forward-difference Hessian of `f`'s gradient at `cur` (symmetrised), or
/// `None` when a probe fails or the Hessian is not positive definite.
fn probe_inverse_hessian(
    f: &mut impl FnMut([f64; 2], bool) -> Option<Point2>,
    cur: &Point2,
    h: f64,
) -> Option<[[f64; 2]; 2]> {
    let mut hess = [[0.0; 2]; 2];
    for i in 0..2 {
        let mut x = cur.x;
        x[i] += h;
        let q = f(x, true)?;
        for j in 0..2 {
            hess[i][j] = (q.g[j] - cur.g[j]) / h;
        }
    }
    let off = 0.5 * (hess[0][1] + hess[1][0]);
    let (a, d) = (hess[0][0], hess[1][1]);
    let det = a * d - off * off;
    if !(a > 0.0 && d > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    Some([[d / det, -off / det], [-off / det, a / det]])
}

fn norm2(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// Minimises `f` (`f(x, want_gradient)` returns value, gradient (when asked), payload; `None`
/// outside the valid region or when the evaluation fails) from `start` by BFGS on the inverse Hessian with a backtracking Armijo
/// line search (`c1 = 1e-4`, halving, at most [`MAX_HALVINGS`] trials). Where `f` is flat to
/// its rounding level ([`VALUE_NOISE`] relative), a trial that keeps `f` within that level and
/// halves the gradient norm is accepted too, so the search reaches a stationary point to the
/// precision of the gradient rather than stopping at the precision of `f`. Stops when `|g| < gradient_tolerance`,
/// when an accepted step changes `f` by at most `relative_tolerance * max(1, |f|)` and every
/// coordinate of `x` by at most `relative_tolerance * max(1, |x_i|)`, after `max_iterations`, or
/// when the line search finds no acceptable point (the precision floor). Every accepted point is valid
/// and lowers `f` (or keeps it within rounding), so the result is never worse than `start` by more
/// than rounding.
pub(crate) fn bfgs_minimize(
    mut f: impl FnMut([f64; 2], bool) -> Option<Point2>,
    start: Point2,
    settings: BfgsSettings,
) -> Bfgs2d {
    let mut cur = start;
    // inverse Hessian approximation, row-major 2x2; None until the first update (identity)
    let mut h: Option<[[f64; 2]; 2]> = None;
    if let Some(step) = settings.hessian_probe
        && norm2(cur.g) >= settings.gradient_tolerance
    {
        h = probe_inverse_hessian(&mut f, &cur, step);
    }
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        if norm2(cur.g) < settings.gradient_tolerance {
            break;
        }
        let hm = h.unwrap_or([[1.0, 0.0], [0.0, 1.0]]);
        let mut p = [
            -(hm[0][0] * cur.g[0] + hm[0][1] * cur.g[1]),
            -(hm[1][0] * cur.g[0] + hm[1][1] * cur.g[1]),
        ];
        let mut slope = p[0] * cur.g[0] + p[1] * cur.g[1];
        if slope.is_nan() || slope >= 0.0 {
            // not a descent direction (lost positive definiteness): restart from steepest descent
            h = None;
            p = [-cur.g[0], -cur.g[1]];
            slope = p[0] * cur.g[0] + p[1] * cur.g[1];
        }
        let pmax = p[0].abs().max(p[1].abs());
        if pmax > settings.max_step {
            let s = settings.max_step / pmax;
            p = [p[0] * s, p[1] * s];
            slope *= s;
        }
        iterations += 1;
        let mut t = 1.0;
        let mut accepted = None;
        // rounding level of f: below it, value comparisons are noise
        let floor = VALUE_NOISE * cur.f.abs().max(1.0);
        let gnorm = norm2(cur.g);
        for trial in 0..MAX_HALVINGS {
            let x = [cur.x[0] + t * p[0], cur.x[1] + t * p[1]];
            // the full step usually succeeds: take its gradient at once; later trials are
            // value-only and the gradient is computed once a trial is accepted
            if let Some(q) = f(x, trial == 0) {
                if q.f.is_finite() && q.f <= cur.f + 1e-4 * t * slope {
                    accepted = if trial == 0 { Some(q) } else { f(x, true) };
                    break;
                }
                // at the rounding floor of f the gradient still carries information: accept a
                // step that keeps f within rounding and halves the gradient norm
                if q.f.is_finite() && q.f <= cur.f + floor {
                    let q = if trial == 0 { Some(q) } else { f(x, true) };
                    if let Some(q) = q.filter(|q| norm2(q.g) < 0.5 * gnorm) {
                        accepted = Some(q);
                        break;
                    }
                }
            }
            t *= 0.5;
        }
        let Some(next) = accepted else {
            break;
        };
        let s = [next.x[0] - cur.x[0], next.x[1] - cur.x[1]];
        let yv = [next.g[0] - cur.g[0], next.g[1] - cur.g[1]];
        let df = (cur.f - next.f).abs();
        let small_f = df <= settings.relative_tolerance * cur.f.abs().max(1.0);
        let small_x =
            (0..2).all(|i| s[i].abs() <= settings.relative_tolerance * cur.x[i].abs().max(1.0));
        let sy = s[0] * yv[0] + s[1] * yv[1];
        let yy = yv[0] * yv[0] + yv[1] * yv[1];
        if sy > 1e-14 * norm2(s) * norm2(yv) && yy > 0.0 {
            // Shanno scaling before the first update
            let hm = h.unwrap_or_else(|| {
                let g = sy / yy;
                [[g, 0.0], [0.0, g]]
            });
            let rho = 1.0 / sy;
            // H <- (I - rho s y^T) H (I - rho y s^T) + rho s s^T
            let a = [
                [1.0 - rho * s[0] * yv[0], -rho * s[0] * yv[1]],
                [-rho * s[1] * yv[0], 1.0 - rho * s[1] * yv[1]],
            ];
            let mut ah = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    ah[i][j] = a[i][0] * hm[0][j] + a[i][1] * hm[1][j];
                }
            }
            let mut nh = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    // (A H A^T)_ij + rho s_i s_j
                    nh[i][j] = ah[i][0] * a[j][0] + ah[i][1] * a[j][1] + rho * s[i] * s[j];
                }
            }
            h = Some(nh);
        }
        cur = next;
        if small_f && small_x {
            break;
        }
    }
    Bfgs2d {
        best: cur,
        iterations,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_the_minimum_of_a_parabola_and_respects_the_bracket() {
        let r = brent_minimize(|x| (x - 0.3).powi(2) + 1.0, -1.0, 2.0, 1e-10, 200);
        assert!((r.x - 0.3).abs() < 1e-7, "{r:?}");
        // minimum outside the bracket: converges to the edge, never evaluates outside
        let r = brent_minimize(
            |x| {
                assert!((0.0..=1.0).contains(&x));
                (x - 5.0).powi(2)
            },
            0.0,
            1.0,
            1e-10,
            200,
        );
        assert!((r.x - 1.0).abs() < 1e-6, "{r:?}");
    }

    #[test]
    fn brent_moves_away_from_failed_evaluations() {
        let r = brent_minimize(
            |x| if x > 0.8 { f64::NAN } else { (x - 0.5).powi(2) },
            0.0,
            1.0,
            1e-10,
            200,
        );
        assert!((r.x - 0.5).abs() < 1e-7, "{r:?}");
    }

    #[test]
    fn bfgs_minimises_a_rosenbrock_valley_and_never_accepts_invalid_points() {
        let rosen = |x: [f64; 2], _grad: bool| {
            // valid region: x0 < 1.5
            if x[0] >= 1.5 {
                return None;
            }
            let f = (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
            let g = [
                -2.0 * (1.0 - x[0]) - 400.0 * x[0] * (x[1] - x[0] * x[0]),
                200.0 * (x[1] - x[0] * x[0]),
            ];
            Some(Point2 {
                x,
                f,
                g,
                jitter: 0.0,
            })
        };
        let start = rosen([-1.2, 1.0], true).unwrap();
        let r = bfgs_minimize(
            rosen,
            start,
            BfgsSettings {
                gradient_tolerance: 1e-8,
                relative_tolerance: 0.0,
                max_iterations: 500,
                max_step: 1.0,
                hessian_probe: None,
            },
        );
        assert!((r.best.x[0] - 1.0).abs() < 1e-6, "{r:?}");
        assert!((r.best.x[1] - 1.0).abs() < 1e-6, "{r:?}");
        assert!(r.best.f <= start.f);
    }
}
