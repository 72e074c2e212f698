//! Batched queries give exactly the per-pose answers, in order, for small (sequential) and large
//! (parallel) batches, errors included.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use fif_core::batch::{PARALLEL_MIN_POSES, fim_many, metric_many, metric_many_with_gradient};
use fif_core::field::BuildOptions;
use fif_core::{
    AllLandmarks, FactorKind, Field, GpVisibility, InformationMap, Lattice, Metric, Point3, Pose,
    QueryAt, Vector3,
};

#[test]
fn batches_equal_one_call_per_pose() {
    let lm: Vec<Point3> = (0..120)
        .map(|i| {
            let a = i as f64;
            Point3::new(
                4.0 * (0.7 * a).cos(),
                4.0 * (1.1 * a).sin(),
                2.0 * (0.3 * a).sin(),
            )
        })
        .collect();
    let lattice = Lattice::new([-2.0; 3], [2.0; 3], 0.5).unwrap();
    let field: Field = Field::build(
        GpVisibility::shipped(30).unwrap().into(),
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    let q = field.at(QueryAt::Trilinear);
    for n in [7, PARALLEL_MIN_POSES + 13] {
        let poses: Vec<Pose> = (0..n)
            .map(|k| {
                let f = k as f64 / n as f64;
                // Every 5th pose lies outside the box: the error must come back in its place.
                let x = if k % 5 == 4 { 9.0 } else { -1.9 + 3.8 * f };
                let r = nalgebra::Rotation3::from_euler_angles(f * 6.0, 0.4, -f * 3.0);
                Pose::new(r, Vector3::new(x, 1.5 - 3.0 * f, 0.3))
            })
            .collect();
        let fims = fim_many(&q, &poses);
        let dets = metric_many(&q, Metric::Det, &poses);
        let grads = metric_many_with_gradient(&q, Metric::Trace, &poses);
        for (k, p) in poses.iter().enumerate() {
            assert_eq!(fims[k], q.fim(p), "pose {k}");
            assert_eq!(dets[k], Metric::Det.eval(&q, p));
            assert_eq!(grads[k], Metric::Trace.eval_with_gradient(&q, p));
            assert_eq!(fims[k].is_err(), k % 5 == 4);
        }
    }
}
