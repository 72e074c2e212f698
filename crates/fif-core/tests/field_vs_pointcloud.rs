//! Where the visibility model is exact, the field equals the point-cloud FIM; the global-frame FIM
//! is rotation invariant (eq. `global_fim_eq`).
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use common::*;
use fif_core::field::BuildOptions;
use fif_core::fim::{landmark_fim_from_jacobian, landmark_fim_packed};
use fif_core::sym6::unpack;
use fif_core::{
    AllLandmarks, FactorKind, Field, InformationMap, Lattice, PinholeCamera, PointCloudMap,
    PolynomialVisibility, Pose, QueryAt, Vector3,
};
use nalgebra::Rotation3;
use proptest::prelude::*;

/// Landmarks in a narrow cone in front of a camera at the origin looking along +x.
fn landmarks_in_view(seed: u64) -> (Pose, Vec<fif_core::Point3>) {
    let pose = Pose::looking(
        fif_core::Point3::origin(),
        Vector3::x(),
        Vector3::new(0.0, 0.0, -1.0),
    )
    .unwrap();
    let lm = uniform_landmarks(300, [3.0, -0.8, -0.6], [6.0, 0.8, 0.6], seed);
    (pose, lm)
}

#[test]
fn constant_visibility_field_equals_pointcloud_where_all_landmarks_are_in_the_image() {
    let (pose, lm) = landmarks_in_view(1);
    let pc = PointCloudMap::new(lm.clone(), PinholeCamera::default(), AllLandmarks, 1.0).unwrap();
    assert_eq!(
        pc.visible_count(&pose),
        lm.len(),
        "fixture: every landmark must be in the image"
    );
    let lattice = Lattice::new([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0], 0.5).unwrap();
    let model = PolynomialVisibility::constant(1.0).unwrap().into();
    let field: Field = Field::build(
        model,
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    let exact = pc.fim(&pose).unwrap();
    for at in [QueryAt::Nearest, QueryAt::Trilinear] {
        let f = field.at(at).fim(&pose).unwrap();
        assert!(
            rel(&f, &exact) < 1e-12,
            "{at:?}: rel diff {}",
            rel(&f, &exact)
        );
    }
    let tr = field.at(QueryAt::Trilinear).trace(&pose).unwrap();
    assert!((tr - exact.trace()).abs() < 1e-12 * exact.trace());
    assert!((pc.trace(&pose).unwrap() - exact.trace()).abs() < 1e-12 * exact.trace());
}

#[test]
fn pointcloud_fim_is_the_sum_of_literal_jacobian_products_over_visible_landmarks() {
    let lm = uniform_landmarks(400, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 2);
    let cam = PinholeCamera::default();
    let pc = PointCloudMap::new(lm.clone(), cam, AllLandmarks, 0.7).unwrap();
    let mut r = rng(3);
    let mut checked = 0;
    for _ in 0..20 {
        let pose = random_pose(&mut r, [-3.0; 3], [3.0; 3]);
        let rcw = pose.rotation.matrix().transpose();
        let mut sum = fif_core::Matrix6::zeros();
        let mut n = 0;
        for p in &lm {
            let pc_ = rcw * (p.coords - pose.translation);
            if pc_.z > 0.0 {
                let u = cam.fx * pc_.x / pc_.z + cam.cx;
                let v = cam.fy * pc_.y / pc_.z + cam.cy;
                if (0.0..cam.width).contains(&u) && (0.0..cam.height).contains(&v) {
                    sum += landmark_fim_from_jacobian(
                        pose.rotation.matrix(),
                        &pose.translation,
                        p,
                        0.7,
                    );
                    n += 1;
                }
            }
        }
        assert_eq!(pc.visible_count(&pose), n);
        if n == 0 {
            assert_eq!(pc.fim(&pose).unwrap(), fif_core::Matrix6::zeros());
            continue;
        }
        checked += 1;
        let fim = pc.fim(&pose).unwrap();
        assert!(rel(&fim, &sum) < 1e-11, "{}", rel(&fim, &sum));
    }
    assert!(checked >= 15, "only {checked} poses saw landmarks");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Eq. `global_fim_eq`: without the visibility window, `J^T J` does not depend on `R_wc`.
    #[test]
    fn global_frame_fim_is_rotation_invariant(
        t in prop::array::uniform3(-3.0..3.0f64),
        p in prop::array::uniform3(-5.0..5.0f64),
        a in prop::array::uniform3(-3.0..3.0f64),
        b in prop::array::uniform3(-3.0..3.0f64),
    ) {
        let t = Vector3::from(t);
        let p = fif_core::Point3::from(p);
        prop_assume!((p.coords - t).norm() > 0.1);
        let r1 = Rotation3::new(Vector3::from(a));
        let r2 = Rotation3::new(Vector3::from(b));
        let i1 = landmark_fim_from_jacobian(r1.matrix(), &t, &p, 1.0);
        let i2 = landmark_fim_from_jacobian(r2.matrix(), &t, &p, 1.0);
        prop_assert!((i1 - i2).norm() <= 1e-10 * i1.norm().max(1e-12));
        let packed = unpack(&landmark_fim_packed(&t, &p, 1.0));
        prop_assert!((packed - i1).norm() <= 1e-10 * i1.norm().max(1e-12));
    }

    /// The local-frame alternative would not be invariant: a rotated camera sees the same FIM only
    /// in the global parameterisation, so rotating a pose never changes the un-windowed sum.
    #[test]
    fn unwindowed_sum_is_rotation_invariant_for_random_sets(seed in 0u64..1000, a in prop::array::uniform3(-3.0..3.0f64)) {
        let lm = uniform_landmarks(50, [-5.0; 3], [5.0; 3], seed);
        let mut r = rng(seed + 7);
        let pose = random_pose(&mut r, [-1.0; 3], [1.0; 3]);
        let other = pose.rotated_left(Vector3::from(a));
        let sum = |q: &Pose| lm.iter().map(|p| landmark_fim_from_jacobian(q.rotation.matrix(), &q.translation, p, 1.0)).sum::<fif_core::Matrix6>();
        let (s1, s2) = (sum(&pose), sum(&other));
        prop_assert!(rel(&s2, &s1) < 1e-11);
    }
}
