//! Trajectory optimisation: the analytic gradient of the full cost against central differences,
//! and the optimiser lowering the cost and moving a trajectory off an obstacle.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_core::metric::Metric;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{AllLandmarks, DirectMap, FactorKind, MetricValue, Point3, Pose};
use fif_plan::CameraMount;
use fif_plan::trajopt::{
    FlatState, InfoTerm, TrajOptParams, TrajProblem, TrajectoryCost, optimize_trajectory,
};
use fif_scene::geometry::Aabb;
use fif_scene::scene::{Scene, SceneBuilder};
use nalgebra::{DVector, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// A wall of landmarks ahead (x ~ 10) and a little clutter, seeded.
fn landmarks(seed: u64) -> Vec<Point3> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..150)
        .map(|_| {
            Point3::new(
                rng.random_range(9.0..11.0),
                rng.random_range(-3.0..4.0),
                rng.random_range(0.0..4.0),
            )
        })
        .collect()
}

fn map(kind: FactorKind) -> DirectMap {
    let quad = QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5).unwrap();
    DirectMap::new(quad.into(), kind, landmarks(1), AllLandmarks, 1.0).unwrap()
}

fn box_scene(boxes: &[([f64; 3], [f64; 3])]) -> Scene {
    let mut b = SceneBuilder::new();
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        b.add_textured_box(Aabb::new(*lo, *hi), i as u64, false);
    }
    b.build()
}

fn problem(start: [f64; 3], goal: [f64; 3], yaw: (f64, f64)) -> TrajProblem {
    TrajProblem {
        start: FlatState {
            position: start,
            yaw: yaw.0,
        },
        goal: FlatState {
            position: goal,
            yaw: yaw.1,
        },
        via: vec![],
    }
}

/// The metric along the initial guess, to place the threshold where the potential is active.
fn max_metric_along(cost: &TrajectoryCost<'_>, f: &dyn Fn(&Pose) -> f64) -> f64 {
    let traj = cost.trajectory(&cost.initial_guess().unwrap()).unwrap();
    traj.samples(0.1, &CameraMount::default(), 9.81)
        .unwrap()
        .iter()
        .map(|s| f(&s.camera))
        .fold(0.0, f64::max)
}

#[test]
fn full_cost_gradient_matches_central_differences() {
    let scene = box_scene(&[
        ([3.0, 1.2, 0.0], [4.0, 2.5, 3.0]),
        ([6.0, -2.0, 0.0], [7.0, -0.8, 1.5]),
    ]);
    let params = TrajOptParams::default();
    let prob = problem([0.0, 0.0, 2.0], [8.0, 1.0, 2.5], (0.0, 0.5));
    for (kind, metric) in [
        (FactorKind::Information, Metric::Det),
        (FactorKind::Trace, Metric::Trace),
    ] {
        let m = map(kind);
        let f = move |p: &Pose| -> fif_core::error::Result<MetricValue> {
            metric.eval_with_gradient(&m, p)
        };
        let probe =
            TrajectoryCost::new(&prob, &params, CameraMount::default(), &scene, None).unwrap();
        let eps = 2.0 * max_metric_along(&probe, &|p| f(p).unwrap().value);
        assert!(eps > 0.0);
        let info = InfoTerm::new(eps, &f).unwrap();
        let cost = TrajectoryCost::new(&prob, &params, CameraMount::default(), &scene, Some(info))
            .unwrap();
        let mut rng = StdRng::seed_from_u64(2);
        let x0 = cost.initial_guess().unwrap();
        let x = x0.map(|v| v + 0.05 * rng.random_range(-1.0..1.0));
        let (terms, g) = cost.cost_and_gradient(&x).unwrap();
        // Every term is active, so every chain is exercised.
        assert!(terms.position_dynamics > 0.0 && terms.yaw_dynamics > 0.0);
        assert!(
            terms.collision > 0.0 && terms.information > 0.0,
            "{terms:?}"
        );
        let scale = g.amax();
        for i in 0..x.len() {
            let h = 1e-6 * (1.0 + x[i].abs());
            let mut e = DVector::zeros(x.len());
            e[i] = h;
            let fp = cost.cost(&(&x + &e)).unwrap().total;
            let fm = cost.cost(&(&x - &e)).unwrap().total;
            let fd = (fp - fm) / (2.0 * h);
            assert!(
                (fd - g[i]).abs() < 1e-5 * scale + 1e-4 * fd.abs(),
                "{metric}: variable {i}: numeric {fd} vs analytic {}",
                g[i]
            );
        }
    }
}

#[test]
fn optimiser_moves_the_trajectory_off_an_obstacle() {
    // The straight line y = 0 grazes the box (clearance 0.2 m < robot radius 0.5 m).
    let scene = box_scene(&[([4.5, 0.2, 0.0], [5.5, 2.0, 4.0])]);
    let params = TrajOptParams::default();
    let prob = problem([0.0, 0.0, 2.0], [10.0, 0.0, 2.0], (0.0, 0.0));
    let r = optimize_trajectory(&prob, &params, CameraMount::default(), &scene, None).unwrap();
    let c0 = r.initial.min_clearance(&scene, 0.01);
    let c1 = r.trajectory.min_clearance(&scene, 0.01);
    assert!(c0 < 0.25, "initial clearance {c0}");
    assert!(c1 > c0 + 0.8, "clearance {c0} -> {c1}");
    assert!(
        r.final_cost.total < 0.5 * r.initial_cost.total,
        "{:?}",
        r.final_cost
    );
    assert!(r.final_cost.collision < r.initial_cost.collision);
    assert!(r.iterations >= 1 && r.iterations <= 100);
    assert_eq!(r.log.len(), r.iterations + 1);
    for w in r.log.windows(2) {
        assert!(
            w[1].cost <= w[0].cost,
            "cost rose at iteration {}",
            w[1].iteration
        );
    }
    // The end states stay fixed, at rest.
    let t = &r.trajectory;
    assert!((t.position_at(0.0) - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-9);
    assert!((t.position_at(10.0) - Vector3::new(10.0, 0.0, 2.0)).norm() < 1e-9);
    assert!(t.derivative(0.0, 1).norm() < 1e-9 && t.derivative(10.0, 2).norm() < 1e-9);
    // It went around on the free side (y < 0).
    assert!(t.position_at(5.0).y < -0.3, "{:?}", t.position_at(5.0));
}

#[test]
fn information_term_lowers_the_information_cost() {
    let scene = box_scene(&[]);
    let params = TrajOptParams::default();
    // Heading away from the landmark wall: the information potential turns the camera.
    let prob = problem([2.0, 0.0, 2.0], [7.0, 1.0, 2.0], (2.5, 2.0));
    let m = map(FactorKind::Trace);
    let f = |p: &Pose| Metric::Trace.eval_with_gradient(&m, p);
    let probe = TrajectoryCost::new(&prob, &params, CameraMount::default(), &scene, None).unwrap();
    let eps = 4.0 * max_metric_along(&probe, &|p| f(p).unwrap().value).max(1e-6);
    let info = InfoTerm::new(eps, &f).unwrap();
    let r =
        optimize_trajectory(&prob, &params, CameraMount::default(), &scene, Some(info)).unwrap();
    assert!(r.final_cost.total < r.initial_cost.total);
    assert!(
        r.final_cost.information < 0.95 * r.initial_cost.information,
        "{:?} -> {:?}",
        r.initial_cost,
        r.final_cost
    );
}

#[test]
fn bad_problems_are_errors() {
    let scene = box_scene(&[]);
    let mount = CameraMount::default();
    let mut prob = problem([0.0; 3], [1.0, 0.0, 0.0], (0.0, 0.0));
    let ok = TrajOptParams::default();
    let bad_duration = TrajOptParams {
        duration: 0.0,
        ..ok
    };
    assert!(TrajectoryCost::new(&prob, &bad_duration, mount, &scene, None).is_err());
    let bad_weight = TrajOptParams {
        w_collision: -1.0,
        ..ok
    };
    assert!(TrajectoryCost::new(&prob, &bad_weight, mount, &scene, None).is_err());
    prob.via = vec![[0.5, 0.0, 0.0]];
    assert!(TrajectoryCost::new(&prob, &ok, mount, &scene, None).is_err());
    prob.via = vec![];
    prob.goal.yaw = f64::NAN;
    assert!(TrajectoryCost::new(&prob, &ok, mount, &scene, None).is_err());
    prob.goal.yaw = 0.0;
    let cost = TrajectoryCost::new(&prob, &ok, mount, &scene, None).unwrap();
    assert!(cost.cost(&DVector::zeros(3)).is_err());
    assert_eq!(cost.n_variables(), 4 * (3 * 5 + 3));
}

#[test]
fn via_points_shape_the_initial_guess_only() {
    let scene = box_scene(&[]);
    let mut prob = problem([0.0, 0.0, 2.0], [10.0, 0.0, 2.0], (0.0, 0.0));
    prob.via = vec![
        [2.0, 3.0, 2.0],
        [4.0, 3.0, 2.0],
        [6.0, 3.0, 2.0],
        [8.0, 3.0, 2.0],
    ];
    let cost = TrajectoryCost::new(
        &prob,
        &TrajOptParams::default(),
        CameraMount::default(),
        &scene,
        None,
    )
    .unwrap();
    let t = cost.trajectory(&cost.initial_guess().unwrap()).unwrap();
    assert!((t.position_at(4.0) - Vector3::new(4.0, 3.0, 2.0)).norm() < 1e-9);
    let r = cost.optimize_from(cost.initial_guess().unwrap()).unwrap();
    // Freed, the dynamics pull the joints back toward the straight line.
    assert!(
        r.trajectory.position_at(4.0).y < 2.0,
        "{:?}",
        r.trajectory.position_at(4.0)
    );
}
