//! L-BFGS: Rosenbrock, monotone decrease with sufficient decrease, exact quadratic minimum,
//! failing objectives.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_plan::lbfgs::{LbfgsOptions, Termination, minimize};
use nalgebra::DVector;

/// The extended Rosenbrock function `sum 100 (x_{2i+1} - x_{2i}^2)^2 + (1 - x_{2i})^2`.
fn rosenbrock(x: &DVector<f64>) -> Result<(f64, DVector<f64>), String> {
    let mut f = 0.0;
    let mut g = DVector::zeros(x.len());
    for i in (0..x.len()).step_by(2) {
        let (a, b) = (x[i], x[i + 1]);
        let t = b - a * a;
        f += 100.0 * t * t + (1.0 - a) * (1.0 - a);
        g[i] = -400.0 * t * a - 2.0 * (1.0 - a);
        g[i + 1] = 200.0 * t;
    }
    Ok((f, g))
}

fn tight() -> LbfgsOptions {
    LbfgsOptions {
        max_iterations: 500,
        function_tolerance: 0.0,
        parameter_tolerance: 0.0,
        gradient_tolerance: 1e-9,
        ..LbfgsOptions::default()
    }
}

#[test]
fn minimises_rosenbrock() {
    for n in [2, 10] {
        let x0 = DVector::from_fn(n, |i, _| if i % 2 == 0 { -1.2 } else { 1.0 });
        let r = minimize(rosenbrock, x0, &tight()).unwrap();
        assert_eq!(r.termination, Termination::GradientTolerance, "n = {n}");
        assert!(
            (r.x.clone() - DVector::from_element(n, 1.0)).amax() < 1e-6,
            "n = {n}: {:?}",
            r.x
        );
        assert!(r.cost < 1e-12);
        assert!(r.iterations < 200, "{} iterations", r.iterations);
    }
}

#[test]
fn cost_decreases_monotonically_with_sufficient_decrease() {
    let opts = tight();
    let x0 = DVector::from_vec(vec![-1.2, 1.0, 0.5, -0.3]);
    let r = minimize(rosenbrock, x0, &opts).unwrap();
    assert_eq!(r.log.len(), r.iterations + 1);
    assert_eq!(r.log[0].iteration, 0);
    for w in r.log.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(
            b.slope < 0.0,
            "iteration {}: not a descent direction",
            b.iteration
        );
        assert!(
            b.cost <= a.cost + opts.c1 * b.step * b.slope,
            "iteration {}: Armijo violated ({} -> {})",
            b.iteration,
            a.cost,
            b.cost
        );
        assert!(b.evaluations > a.evaluations && b.elapsed_s >= a.elapsed_s);
    }
}

#[test]
fn finds_the_exact_minimum_of_a_convex_quadratic() {
    // f = 1/2 x^T A x - b^T x with a badly scaled diagonal-plus-coupling A.
    let n = 20;
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            1.0 + 100.0 * i as f64
        } else if i.abs_diff(j) == 1 {
            0.5
        } else {
            0.0
        }
    });
    let b = DVector::from_fn(n, |i, _| (i as f64).sin());
    let f = |x: &DVector<f64>| -> Result<(f64, DVector<f64>), String> {
        let ax = &a * x;
        Ok((0.5 * x.dot(&ax) - b.dot(x), ax - &b))
    };
    let r = minimize(f, DVector::zeros(n), &tight()).unwrap();
    let want = a.clone().lu().solve(&b).unwrap();
    assert!((r.x - want).amax() < 1e-8);
}

#[test]
fn stops_on_the_function_tolerance_and_the_iteration_limit() {
    let x0 = DVector::from_vec(vec![-1.2, 1.0]);
    let r = minimize(rosenbrock, x0.clone(), &LbfgsOptions::default()).unwrap();
    assert!(r.iterations <= 100);
    assert!(matches!(
        r.termination,
        Termination::FunctionTolerance | Termination::ParameterTolerance
    ));
    let capped = LbfgsOptions {
        max_iterations: 3,
        ..tight()
    };
    let r = minimize(rosenbrock, x0, &capped).unwrap();
    assert_eq!(
        (r.iterations, r.termination),
        (3, Termination::MaxIterations)
    );
}

#[test]
fn failing_trial_points_are_backtracked_and_a_failing_start_is_an_error() {
    // (x - 3)^2, undefined beyond x = 3.5: the first steps overshoot into the hole.
    let f = |x: &DVector<f64>| -> Result<(f64, DVector<f64>), String> {
        if x[0] > 3.5 {
            return Err("outside".into());
        }
        Ok((
            (x[0] - 3.0).powi(2),
            DVector::from_element(1, 2.0 * (x[0] - 3.0)),
        ))
    };
    let r = minimize(f, DVector::from_element(1, -40.0), &tight()).unwrap();
    assert!((r.x[0] - 3.0).abs() < 1e-6, "{}", r.x[0]);
    assert!(minimize(f, DVector::from_element(1, 4.0), &tight()).is_err());
    let bad = LbfgsOptions {
        c1: 0.95,
        ..LbfgsOptions::default()
    };
    assert!(minimize(rosenbrock, DVector::zeros(2), &bad).is_err());
}
