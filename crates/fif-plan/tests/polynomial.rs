//! The unconstrained polynomial QP of Richter et al.: continuity at the joints, the fixed
//! derivatives, the closed-form optimum and the cost matrices.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_plan::polynomial::{PolynomialSpec, UnconstrainedQp};
use nalgebra::DVector;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Rest-to-rest vertices: start `a`, goal `b`, all intermediate derivatives free.
fn rest_to_rest(spec: PolynomialSpec, n_seg: usize, a: f64, b: f64) -> Vec<Vec<Option<f64>>> {
    let k = spec.n_end_derivatives();
    let rest = |v: f64| (0..k).map(|j| Some(if j == 0 { v } else { 0.0 })).collect();
    let mut v = vec![rest(a)];
    v.extend((1..n_seg).map(|_| vec![None; k]));
    v.push(rest(b));
    v
}

fn random_free(qp: &UnconstrainedQp, seed: u64) -> DVector<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    DVector::from_fn(qp.n_free(), |_, _| rng.random_range(-2.0..2.0))
}

#[test]
fn joints_are_continuous_up_to_the_shared_derivative_order_and_not_beyond() {
    for spec in [PolynomialSpec::POSITION, PolynomialSpec::YAW] {
        let times = [1.3, 0.7, 2.0, 1.1, 1.6];
        let qp = UnconstrainedQp::new(spec, &times, &rest_to_rest(spec, 5, -1.0, 4.0)).unwrap();
        let poly = qp.polynomial(&random_free(&qp, 7)).unwrap();
        let k = spec.n_end_derivatives();
        let mut jump_beyond = 0.0f64;
        for s in 0..times.len() - 1 {
            for j in 0..=k {
                let left = poly.eval_segment(s, 1.0, j);
                let right = poly.eval_segment(s + 1, 0.0, j);
                let gap = (left - right).abs();
                if j < k {
                    assert!(
                        gap < 1e-8 * (1.0 + left.abs()),
                        "order {} derivative {j} jumps by {gap} at joint {s}",
                        spec.n_coeffs
                    );
                } else {
                    jump_beyond = jump_beyond.max(gap);
                }
            }
        }
        // Derivative K is not shared: the check above would notice a real discontinuity.
        assert!(jump_beyond > 1e-3, "derivative {k} unexpectedly continuous");
    }
}

#[test]
fn fixed_end_states_are_met() {
    let spec = PolynomialSpec::POSITION;
    let qp = UnconstrainedQp::new(spec, &[2.0; 5], &rest_to_rest(spec, 5, 1.5, -3.0)).unwrap();
    let poly = qp.polynomial(&random_free(&qp, 3)).unwrap();
    assert!((poly.eval(0.0, 0) - 1.5).abs() < 1e-10);
    assert!((poly.eval(10.0, 0) + 3.0).abs() < 1e-10);
    for j in 1..5 {
        assert!(poly.eval(0.0, j).abs() < 1e-9, "start derivative {j}");
        assert!(poly.eval(10.0, j).abs() < 1e-9, "goal derivative {j}");
    }
    // Vertex values round-trip through the free vector.
    let d = random_free(&qp, 4);
    let vals = qp.vertex_values(&d).unwrap();
    assert_eq!(vals.len(), 6);
    assert!((vals[0][0] - 1.5).abs() < 1e-15 && vals[5][1] == 0.0);
    assert!((qp.free_from_vertices(&vals).unwrap() - &d).norm() < 1e-15);
}

/// `int (d^r p / dt^r)^2 dt` by composite Simpson on each segment.
fn numeric_cost(qp: &UnconstrainedQp, d: &DVector<f64>) -> f64 {
    let poly = qp.polynomial(d).unwrap();
    let r = qp.spec().derivative;
    let mut total = 0.0;
    for (s, &t) in qp.segment_times().iter().enumerate() {
        let n = 400;
        let f = |i: usize| poly.eval_segment(s, i as f64 / n as f64, r).powi(2);
        let mut acc = f(0) + f(n);
        for i in 1..n {
            acc += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i);
        }
        total += acc * t / n as f64 / 3.0;
    }
    total
}

#[test]
fn quadratic_cost_equals_the_integral_of_the_squared_derivative() {
    for spec in [PolynomialSpec::POSITION, PolynomialSpec::YAW] {
        let times = [0.5, 1.7, 3.0];
        let qp = UnconstrainedQp::new(spec, &times, &rest_to_rest(spec, 3, 0.0, 2.0)).unwrap();
        let d = random_free(&qp, 11);
        let (a, b) = (qp.cost(&d).unwrap(), numeric_cost(&qp, &d));
        assert!((a - b).abs() < 1e-6 * b.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn closed_form_optimum_is_the_numeric_minimum() {
    for spec in [PolynomialSpec::POSITION, PolynomialSpec::YAW] {
        let times = [2.0; 5];
        let qp = UnconstrainedQp::new(spec, &times, &rest_to_rest(spec, 5, 0.0, 12.0)).unwrap();
        let opt = qp.optimum_free().unwrap();
        let j_opt = qp.cost(&opt).unwrap();
        let g = qp.cost_gradient(&opt).unwrap();
        assert!(
            g.amax() < 1e-9 * (1.0 + j_opt),
            "gradient at the optimum {}",
            g.amax()
        );
        // The analytic gradient is the gradient of the cost (central differences).
        let d = random_free(&qp, 5);
        let g = qp.cost_gradient(&d).unwrap();
        for i in 0..d.len() {
            let mut e = DVector::zeros(d.len());
            e[i] = 1e-5;
            let num = (qp.cost(&(&d + &e)).unwrap() - qp.cost(&(&d - &e)).unwrap()) / 2e-5;
            assert!(
                (num - g[i]).abs() < 1e-5 * (1.0 + num.abs()),
                "{i}: {num} vs {}",
                g[i]
            );
        }
        // Every perturbation increases the cost.
        let mut rng = StdRng::seed_from_u64(9);
        for _ in 0..50 {
            let dir = DVector::from_fn(opt.len(), |_, _| rng.random_range(-1.0..1.0));
            for scale in [1e-3, 1e-1, 1.0] {
                let j = qp.cost(&(&opt + scale * &dir)).unwrap();
                assert!(
                    j > j_opt,
                    "perturbation {scale} lowered the cost: {j} < {j_opt}"
                );
            }
        }
        // Through rest-to-rest along a line the optimum has a monotone position.
        let poly = qp.polynomial(&opt).unwrap();
        let mut prev = poly.eval(0.0, 0);
        for i in 1..=100 {
            let v = poly.eval(i as f64 * 0.1, 0);
            assert!(v >= prev - 1e-9, "non-monotone at {i}");
            prev = v;
        }
    }
}

#[test]
fn bad_set_ups_are_errors() {
    let spec = PolynomialSpec::POSITION;
    let v = rest_to_rest(spec, 2, 0.0, 1.0);
    assert!(UnconstrainedQp::new(spec, &[1.0, 0.0], &v).is_err());
    assert!(UnconstrainedQp::new(spec, &[1.0], &v).is_err());
    assert!(UnconstrainedQp::new(spec, &[], &v[..1]).is_err());
    let odd = PolynomialSpec {
        n_coeffs: 7,
        derivative: 3,
    };
    assert!(UnconstrainedQp::new(odd, &[1.0, 1.0], &v).is_err());
    let mut short = v.clone();
    short[1].pop();
    assert!(UnconstrainedQp::new(spec, &[1.0, 1.0], &short).is_err());
    let qp = UnconstrainedQp::new(spec, &[1.0, 1.0], &v).unwrap();
    assert!(qp.cost(&DVector::zeros(3)).is_err());
}
