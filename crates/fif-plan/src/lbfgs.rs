//! A limited-memory BFGS minimiser with a strong-Wolfe line search (Nocedal & Wright,
//! *Numerical Optimization*, Alg. 7.4 for the two-loop recursion, Alg. 3.5 / 3.6 for the line
//! search with safeguarded cubic interpolation in the zoom phase).
//!
//! The paper's trajectory optimisation (Sec. VI-B-2) ran Ceres' unconstrained solver for at most
//! 100 iterations; the defaults here follow the original set-up: parameter tolerance `1e-8`,
//! function tolerance `1e-6` (both in Ceres' relative sense, see [`LbfgsOptions`]), memory 10.
//!
//! An objective that fails (returns `Err`) or is not finite at a trial point of the line search
//! is treated as `+inf` there (the step is shortened); a failure at the starting point is
//! returned to the caller.

use std::time::Instant;

use nalgebra::DVector;

/// Solver options.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LbfgsOptions {
    /// History pairs `(s, y)` kept.
    pub memory: usize,
    /// Maximum iterations (accepted steps).
    pub max_iterations: usize,
    /// Stop when `|f_k - f_{k+1}| <= function_tolerance * |f_k|`.
    pub function_tolerance: f64,
    /// Stop when `|x_{k+1} - x_k| <= parameter_tolerance * (|x_k| + parameter_tolerance)`.
    pub parameter_tolerance: f64,
    /// Stop when `max_i |g_i| <= gradient_tolerance`.
    pub gradient_tolerance: f64,
    /// Sufficient-decrease constant `c1` of the Wolfe conditions.
    pub c1: f64,
    /// Curvature constant `c2` of the strong Wolfe conditions.
    pub c2: f64,
    /// Objective evaluations allowed per line search.
    pub max_line_search_evaluations: usize,
    /// Wall-time limit (s), checked after each iteration; none: no limit (the original had
    /// none; the experiments may cap the slow point-cloud runs).
    pub max_time_s: Option<f64>,
}

impl Default for LbfgsOptions {
    fn default() -> Self {
        Self {
            memory: 10,
            max_iterations: 100,
            function_tolerance: 1e-6,
            parameter_tolerance: 1e-8,
            gradient_tolerance: 1e-10,
            c1: 1e-4,
            c2: 0.9,
            max_line_search_evaluations: 20,
            max_time_s: None,
        }
    }
}

impl LbfgsOptions {
    fn validate(&self) -> Result<(), String> {
        let pos = |x: f64| x.is_finite() && x >= 0.0;
        if self.memory == 0 {
            return Err("L-BFGS memory must be >= 1".into());
        }
        if self.max_line_search_evaluations == 0 {
            return Err("line search needs >= 1 evaluation".into());
        }
        if !(pos(self.function_tolerance)
            && pos(self.parameter_tolerance)
            && pos(self.gradient_tolerance))
        {
            return Err("tolerances must be finite and >= 0".into());
        }
        if let Some(t) = self.max_time_s.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(format!("max_time_s = {t}: must be finite and > 0"));
        }
        if !(0.0 < self.c1 && self.c1 < self.c2 && self.c2 < 1.0) {
            return Err(format!(
                "need 0 < c1 < c2 < 1, got c1 = {}, c2 = {}",
                self.c1, self.c2
            ));
        }
        Ok(())
    }
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Termination {
    /// The relative cost change fell below the function tolerance.
    FunctionTolerance,
    /// The step fell below the parameter tolerance.
    ParameterTolerance,
    /// The gradient's max norm fell below the gradient tolerance.
    GradientTolerance,
    /// The iteration limit was reached.
    MaxIterations,
    /// No step satisfying sufficient decrease was found along a descent direction.
    LineSearchFailed,
    /// The wall-time limit was reached.
    TimeLimit,
}

impl Termination {
    /// A short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Termination::FunctionTolerance => "function_tolerance",
            Termination::ParameterTolerance => "parameter_tolerance",
            Termination::GradientTolerance => "gradient_tolerance",
            Termination::MaxIterations => "max_iterations",
            Termination::LineSearchFailed => "line_search_failed",
            Termination::TimeLimit => "time_limit",
        }
    }
}

/// One row of the per-iteration log (iteration 0 is the starting point).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IterationRecord {
    /// Iteration (accepted steps so far).
    pub iteration: usize,
    /// The cost after it.
    pub cost: f64,
    /// `|g|_2` after it.
    pub gradient_norm: f64,
    /// The accepted step length `alpha`.
    pub step: f64,
    /// `|x_{k+1} - x_k|`.
    pub step_norm: f64,
    /// The line search's initial slope `phi'(0) = g_k . d_k` (< 0; 0 for iteration 0).
    pub slope: f64,
    /// Objective evaluations so far.
    pub evaluations: usize,
    /// Wall time since the start (s).
    pub elapsed_s: f64,
}

/// The solver's result.
#[derive(Debug, Clone)]
pub struct LbfgsResult {
    /// The final point.
    pub x: DVector<f64>,
    /// The cost there.
    pub cost: f64,
    /// The gradient there.
    pub gradient: DVector<f64>,
    /// Accepted steps.
    pub iterations: usize,
    /// Objective evaluations.
    pub evaluations: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// Per-iteration log (starting point first).
    pub log: Vec<IterationRecord>,
    /// Wall time (s).
    pub time_s: f64,
}

/// A point on the line `x + alpha d` with the cost and gradient there.
struct Trial {
    alpha: f64,
    f: f64,
    df: f64,
    x: DVector<f64>,
    g: DVector<f64>,
}

/// Minimises `f` from `x0`. `f(x)` returns `(cost, gradient)`; an `Err` at `x0` is returned, an
/// `Err` or non-finite cost at a trial point counts as `+inf`.
pub fn minimize<F, E>(mut f: F, x0: DVector<f64>, opts: &LbfgsOptions) -> Result<LbfgsResult, E>
where
    F: FnMut(&DVector<f64>) -> Result<(f64, DVector<f64>), E>,
    E: From<String>,
{
    opts.validate().map_err(E::from)?;
    let start = Instant::now();
    let (mut fx, mut g) = f(&x0)?;
    if !fx.is_finite() || g.len() != x0.len() || g.iter().any(|v| !v.is_finite()) {
        return Err(E::from(format!(
            "objective not finite at the starting point (cost {fx})"
        )));
    }
    let mut x = x0;
    let mut evaluations = 1usize;
    let mut log = vec![IterationRecord {
        iteration: 0,
        cost: fx,
        gradient_norm: g.norm(),
        step: 0.0,
        step_norm: 0.0,
        slope: 0.0,
        evaluations,
        elapsed_s: start.elapsed().as_secs_f64(),
    }];
    let mut hist_s: Vec<DVector<f64>> = Vec::new();
    let mut hist_y: Vec<DVector<f64>> = Vec::new();
    let mut termination = Termination::MaxIterations;
    let mut iterations = 0;
    if g.amax() <= opts.gradient_tolerance {
        termination = Termination::GradientTolerance;
    } else {
        while iterations < opts.max_iterations {
            let mut d = two_loop(&g, &hist_s, &hist_y);
            let mut dg = d.dot(&g);
            if !(dg < 0.0 && dg.is_finite()) {
                // Not a descent direction (round-off in the history): restart from -g.
                hist_s.clear();
                hist_y.clear();
                d = -&g;
                dg = d.dot(&g);
            }
            let alpha0 = if hist_s.is_empty() {
                (1.0 / g.norm()).min(1.0)
            } else {
                1.0
            };
            let mut eval = |alpha: f64| -> Option<Trial> {
                evaluations += 1;
                let xa = &x + alpha * &d;
                match f(&xa) {
                    Ok((fa, ga))
                        if fa.is_finite()
                            && ga.len() == xa.len()
                            && ga.iter().all(|v| v.is_finite()) =>
                    {
                        Some(Trial {
                            alpha,
                            f: fa,
                            df: ga.dot(&d),
                            x: xa,
                            g: ga,
                        })
                    }
                    _ => None,
                }
            };
            let Some(t) = line_search(&mut eval, fx, dg, alpha0, opts) else {
                termination = Termination::LineSearchFailed;
                break;
            };
            iterations += 1;
            let s = &t.x - &x;
            let y = &t.g - &g;
            let step_norm = s.norm();
            let x_norm = x.norm();
            let f_old = fx;
            x = t.x;
            fx = t.f;
            g = t.g;
            log.push(IterationRecord {
                iteration: iterations,
                cost: fx,
                gradient_norm: g.norm(),
                step: t.alpha,
                step_norm,
                slope: dg,
                evaluations,
                elapsed_s: start.elapsed().as_secs_f64(),
            });
            let sy = s.dot(&y);
            if sy > 1e-12 * step_norm * y.norm() {
                if hist_s.len() == opts.memory {
                    hist_s.remove(0);
                    hist_y.remove(0);
                }
                hist_s.push(s);
                hist_y.push(y);
            }
            if (f_old - fx).abs() <= opts.function_tolerance * f_old.abs() {
                termination = Termination::FunctionTolerance;
                break;
            }
            if step_norm <= opts.parameter_tolerance * (x_norm + opts.parameter_tolerance) {
                termination = Termination::ParameterTolerance;
                break;
            }
            if g.amax() <= opts.gradient_tolerance {
                termination = Termination::GradientTolerance;
                break;
            }
            if opts
                .max_time_s
                .is_some_and(|t| start.elapsed().as_secs_f64() >= t)
            {
                termination = Termination::TimeLimit;
                break;
            }
        }
    }
    Ok(LbfgsResult {
        x,
        cost: fx,
        gradient: g,
        iterations,
        evaluations,
        termination,
        log,
        time_s: start.elapsed().as_secs_f64(),
    })
}

/// `d = -H g` by the two-loop recursion with `H_0 = (s^T y / y^T y) I`.
fn two_loop(g: &DVector<f64>, s: &[DVector<f64>], y: &[DVector<f64>]) -> DVector<f64> {
    let mut q = g.clone();
    let m = s.len();
    let mut a = vec![0.0; m];
    let rho: Vec<f64> = (0..m).map(|i| 1.0 / s[i].dot(&y[i])).collect();
    for i in (0..m).rev() {
        a[i] = rho[i] * s[i].dot(&q);
        q.axpy(-a[i], &y[i], 1.0);
    }
    if m > 0 {
        let gamma = s[m - 1].dot(&y[m - 1]) / y[m - 1].dot(&y[m - 1]);
        q *= gamma;
    }
    for i in 0..m {
        let b = rho[i] * y[i].dot(&q);
        q.axpy(a[i] - b, &s[i], 1.0);
    }
    -q
}

/// The minimiser of the cubic through `(a, fa, da)` and `(b, fb, db)`, if it exists.
fn cubic_min(a: f64, fa: f64, da: f64, b: f64, fb: f64, db: f64) -> Option<f64> {
    let d1 = da + db - 3.0 * (fa - fb) / (a - b);
    let disc = d1 * d1 - da * db;
    if disc < 0.0 {
        return None;
    }
    let d2 = (b - a).signum() * disc.sqrt();
    let den = db - da + 2.0 * d2;
    if den == 0.0 {
        return None;
    }
    let x = b - (b - a) * (db + d2 - d1) / den;
    x.is_finite().then_some(x)
}

/// Strong-Wolfe line search (N&W Alg. 3.5) along a descent direction with `phi(0) = f0`,
/// `phi'(0) = df0 < 0`. Returns the accepted trial, or `None` when no point with sufficient
/// decrease was found within the evaluation budget.
fn line_search(
    eval: &mut impl FnMut(f64) -> Option<Trial>,
    f0: f64,
    df0: f64,
    alpha0: f64,
    opts: &LbfgsOptions,
) -> Option<Trial> {
    let armijo = |t: &Trial| t.f <= f0 + opts.c1 * t.alpha * df0;
    let curvature = |t: &Trial| t.df.abs() <= -opts.c2 * df0;
    let mut budget = opts.max_line_search_evaluations;
    // `lo`: the best point so far satisfying sufficient decrease (alpha = 0 initially).
    let mut lo: Option<Trial> = None;
    let (mut lo_a, mut lo_f, mut lo_d) = (0.0, f0, df0);
    let mut alpha = alpha0;
    let mut hi: Option<(f64, f64, f64)> = None;
    // Bracketing phase.
    while budget > 0 {
        budget -= 1;
        let Some(t) = eval(alpha) else {
            // Outside the objective's domain: treat as +inf, bracket with it.
            hi = Some((alpha, f64::INFINITY, f64::NAN));
            break;
        };
        if !armijo(&t) || t.f >= lo_f && lo.is_some() {
            hi = Some((t.alpha, t.f, t.df));
            break;
        }
        if curvature(&t) {
            return Some(t);
        }
        if t.df >= 0.0 {
            hi = Some((lo_a, lo_f, lo_d));
            (lo_a, lo_f, lo_d) = (t.alpha, t.f, t.df);
            lo = Some(t);
            break;
        }
        (lo_a, lo_f, lo_d) = (t.alpha, t.f, t.df);
        lo = Some(t);
        alpha *= 2.0;
    }
    // Zoom phase between lo (sufficient decrease, lowest) and hi.
    let (mut hi_a, mut hi_f, mut hi_d) = hi?;
    while budget > 0 {
        budget -= 1;
        let (a_min, a_max) = (lo_a.min(hi_a), lo_a.max(hi_a));
        let width = a_max - a_min;
        if width <= 1e-16 * a_max.max(1e-300) {
            break;
        }
        let guess = if hi_f.is_finite() && hi_d.is_finite() {
            cubic_min(lo_a, lo_f, lo_d, hi_a, hi_f, hi_d)
        } else {
            None
        };
        let a = match guess {
            Some(a) if a > a_min + 0.1 * width && a < a_max - 0.1 * width => a,
            _ => 0.5 * (lo_a + hi_a),
        };
        match eval(a) {
            None => (hi_a, hi_f, hi_d) = (a, f64::INFINITY, f64::NAN),
            Some(t) => {
                if !armijo(&t) || t.f >= lo_f {
                    (hi_a, hi_f, hi_d) = (t.alpha, t.f, t.df);
                } else {
                    if curvature(&t) {
                        return Some(t);
                    }
                    if t.df * (hi_a - lo_a) >= 0.0 {
                        (hi_a, hi_f, hi_d) = (lo_a, lo_f, lo_d);
                    }
                    (lo_a, lo_f, lo_d) = (t.alpha, t.f, t.df);
                    lo = Some(t);
                }
            }
        }
    }
    // Budget spent: accept the best sufficient-decrease point, if any.
    lo
}
