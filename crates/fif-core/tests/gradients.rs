//! Analytic metric gradients match central finite differences, for every map type.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use common::*;
use fif_core::field::BuildOptions;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, DirectMap, FactorKind, Field, GpVisibility, InformationMap, Lattice, Metric,
    PinholeCamera, PointCloudMap, Pose, QueryAt, Vector3, VisibilityModel,
};

const H: f64 = 1e-5;

/// Checks value and gradient of `metric` on `map` at `pose` against central differences.
fn check<M: InformationMap>(
    name: &str,
    map: &M,
    pose: &Pose,
    metric: Metric,
    check_position: bool,
) {
    let g = metric.eval_with_gradient(map, pose).unwrap();
    let v = metric.eval(map, pose).unwrap();
    assert!(
        (g.value - v).abs() <= 1e-10 * v.abs().max(1e-300),
        "{name} {metric}: value {} vs {v}",
        g.value
    );
    let scale = v.abs().max(1e-30);
    for j in 0..3 {
        let mut e = Vector3::zeros();
        e[j] = H;
        if check_position {
            let fp = metric
                .eval(map, &pose.with_translation(pose.translation + e))
                .unwrap();
            let fm = metric
                .eval(map, &pose.with_translation(pose.translation - e))
                .unwrap();
            let fd = (fp - fm) / (2.0 * H);
            assert!(
                (fd - g.dt_wc[j]).abs() <= 1e-5 * scale + 1e-5 * fd.abs(),
                "{name} {metric} d/dt{j}: fd {fd} vs analytic {}",
                g.dt_wc[j]
            );
        }
        let fp = metric.eval(map, &pose.rotated_left(e)).unwrap();
        let fm = metric.eval(map, &pose.rotated_left(-e)).unwrap();
        let fd = (fp - fm) / (2.0 * H);
        assert!(
            (fd - g.dtheta[j]).abs() <= 1e-5 * scale + 1e-5 * fd.abs(),
            "{name} {metric} d/dtheta{j}: fd {fd} vs analytic {}",
            g.dtheta[j]
        );
    }
}

fn poses() -> Vec<Pose> {
    let mut r = rng(21);
    // Interior of lattice cells (trilinear is smooth inside a cell).
    (0..6)
        .map(|_| {
            let p = random_pose(&mut r, [-1.5, -1.5, -0.5], [1.5, 1.5, 0.5]);
            let mut t = p.translation;
            for a in 0..3 {
                let f = t[a] - t[a].floor();
                t[a] = t[a].floor() + 0.2 + 0.6 * f;
            }
            p.with_translation(t)
        })
        .collect()
}

fn models() -> Vec<VisibilityModel> {
    vec![
        QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5)
            .unwrap()
            .into(),
        GpVisibility::shipped(30).unwrap().into(),
    ]
}

#[test]
fn field_gradients_match_finite_differences() {
    let lm = uniform_landmarks(300, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 4);
    let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 1.0).unwrap();
    for model in models() {
        let info: Field = Field::build(
            model.clone(),
            FactorKind::Information,
            lattice,
            &lm,
            &AllLandmarks,
            BuildOptions::default(),
        )
        .unwrap();
        let trace: Field = Field::build(
            model.clone(),
            FactorKind::Trace,
            lattice,
            &lm,
            &AllLandmarks,
            BuildOptions::default(),
        )
        .unwrap();
        for pose in poses() {
            for metric in [Metric::Det, Metric::LogDet, Metric::MinEig, Metric::Trace] {
                if metric == Metric::LogDet
                    && Metric::Det
                        .eval(&info.at(QueryAt::Trilinear), &pose)
                        .unwrap()
                        <= 0.0
                {
                    continue; // indefinite quadratic FIM: log det undefined
                }
                check(
                    "field trilinear",
                    &info.at(QueryAt::Trilinear),
                    &pose,
                    metric,
                    true,
                );
                check(
                    "field nearest",
                    &info.at(QueryAt::Nearest),
                    &pose,
                    metric,
                    true,
                );
            }
            check(
                "trace field trilinear",
                &trace.at(QueryAt::Trilinear),
                &pose,
                Metric::Trace,
                true,
            );
            check(
                "trace field nearest",
                &trace.at(QueryAt::Nearest),
                &pose,
                Metric::Trace,
                true,
            );
        }
    }
}

#[test]
fn nearest_query_has_zero_position_gradient() {
    let lm = uniform_landmarks(100, [-5.0; 3], [5.0; 3], 8);
    let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 1.0).unwrap();
    let field: Field = Field::build(
        models().remove(1),
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    let g = Metric::Det
        .eval_with_gradient(&field.at(QueryAt::Nearest), &poses()[0])
        .unwrap();
    assert_eq!(g.dt_wc, Vector3::zeros());
    assert!(g.dtheta.norm() > 0.0);
}

#[test]
fn direct_map_gradients_match_finite_differences() {
    let lm = uniform_landmarks(200, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 5);
    for model in models() {
        for kind in [FactorKind::Information, FactorKind::Trace] {
            let map = DirectMap::new(model.clone(), kind, lm.clone(), AllLandmarks, 1.0).unwrap();
            for pose in poses() {
                let metrics: &[Metric] = if kind == FactorKind::Information {
                    &[Metric::Det, Metric::MinEig, Metric::Trace]
                } else {
                    &[Metric::Trace]
                };
                for &m in metrics {
                    check("direct", &map, &pose, m, true);
                }
            }
        }
    }
}

#[test]
fn pointcloud_position_gradient_matches_finite_differences_away_from_the_image_border() {
    let lm = uniform_landmarks(300, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 6);
    let pc = PointCloudMap::new(lm, PinholeCamera::default(), AllLandmarks, 1.0).unwrap();
    for pose in poses() {
        // The exact visibility is a step: only compare where the visible set is the same at +-H.
        let n0 = pc.visible_count(&pose);
        let stable = (0..3).all(|j| {
            let mut e = Vector3::zeros();
            e[j] = H;
            pc.visible_count(&pose.with_translation(pose.translation + e)) == n0
                && pc.visible_count(&pose.with_translation(pose.translation - e)) == n0
                && pc.visible_count(&pose.rotated_left(e)) == n0
                && pc.visible_count(&pose.rotated_left(-e)) == n0
        });
        if !stable {
            continue;
        }
        for m in [Metric::Det, Metric::MinEig, Metric::Trace] {
            let g = m.eval_with_gradient(&pc, &pose).unwrap();
            assert_eq!(g.dtheta, Vector3::zeros());
            let v = m.eval(&pc, &pose).unwrap();
            for j in 0..3 {
                let mut e = Vector3::zeros();
                e[j] = H;
                let fd = (m
                    .eval(&pc, &pose.with_translation(pose.translation + e))
                    .unwrap()
                    - m.eval(&pc, &pose.with_translation(pose.translation - e))
                        .unwrap())
                    / (2.0 * H);
                assert!(
                    (fd - g.dt_wc[j]).abs() <= 1e-5 * v.abs() + 1e-5 * fd.abs(),
                    "pc {m} d/dt{j}: {fd} vs {}",
                    g.dt_wc[j]
                );
            }
        }
    }
}
