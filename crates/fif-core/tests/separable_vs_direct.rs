//! The separable decomposition (eq. `fim_separation`) equals the direct sum
//! `sum_i v(T, p_i) I_i` to round-off, for every model, at lattice points and interpolated.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use common::*;
use fif_core::field::BuildOptions;
use fif_core::fim::landmark_fim_packed;
use fif_core::map::SampledAt;
use fif_core::sym6::unpack;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, DirectMap, DistanceRange, FactorKind, Field, GpVisibility, InformationMap,
    Lattice, PolynomialVisibility, QueryAt, VisibilityApprox, VisibilityModel,
};
use proptest::prelude::*;

fn models() -> Vec<VisibilityModel> {
    vec![
        QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5)
            .unwrap()
            .into(),
        QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.8)
            .unwrap()
            .into(),
        PolynomialVisibility::from_coefficients(vec![0.05, 0.2, 0.5, 0.3, -0.1])
            .unwrap()
            .into(),
        GpVisibility::shipped(30).unwrap().into(),
        GpVisibility::shipped(70).unwrap().into(),
    ]
}

fn setting() -> (Vec<fif_core::Point3>, Lattice) {
    let lm = uniform_landmarks(200, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 11);
    let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 1.0).unwrap();
    (lm, lattice)
}

#[test]
fn direct_map_equals_sum_of_model_visibility_times_landmark_fim() {
    let (lm, _) = setting();
    let mut r = rng(5);
    for model in models() {
        let direct = DirectMap::new(
            model.clone(),
            FactorKind::Information,
            lm.clone(),
            AllLandmarks,
            1.0,
        )
        .unwrap();
        for _ in 0..5 {
            let pose = random_pose(&mut r, [-2.0, -2.0, -1.0], [2.0, 2.0, 1.0]);
            let z = pose.optical_axis();
            let mut sum = fif_core::Matrix6::zeros();
            for p in &lm {
                let d = p.coords - pose.translation;
                let v = model.visibility(&z, &(d / d.norm()));
                sum += unpack(&landmark_fim_packed(&pose.translation, p, 1.0)) * v;
            }
            let f = direct.fim(&pose).unwrap();
            assert!(rel(&f, &sum) < 1e-10, "{}: {}", model.name(), rel(&f, &sum));
        }
    }
}

#[test]
fn field_equals_direct_sum_at_lattice_points_and_interpolated_for_every_model() {
    let (lm, lattice) = setting();
    let mut r = rng(6);
    for model in models() {
        for kind in [FactorKind::Information, FactorKind::Trace] {
            let field: Field = Field::build(
                model.clone(),
                kind,
                lattice,
                &lm,
                &AllLandmarks,
                BuildOptions::default(),
            )
            .unwrap();
            let direct =
                DirectMap::new(model.clone(), kind, lm.clone(), AllLandmarks, 1.0).unwrap();
            for _ in 0..8 {
                let pose = random_pose(&mut r, [-2.0, -2.0, -1.0], [2.0, 2.0, 1.0]);
                for at in [QueryAt::Nearest, QueryAt::Trilinear] {
                    let reference = SampledAt {
                        map: &direct,
                        lattice,
                        at,
                    };
                    let (tf, tr) = (
                        field.at(at).trace(&pose).unwrap(),
                        reference.trace(&pose).unwrap(),
                    );
                    assert!(
                        (tf - tr).abs() <= 1e-10 * tr.abs().max(1.0),
                        "{} {kind:?} {at:?} trace {tf} vs {tr}",
                        model.name()
                    );
                    if kind == FactorKind::Information {
                        let (a, b) = (
                            field.at(at).fim(&pose).unwrap(),
                            reference.fim(&pose).unwrap(),
                        );
                        assert!(
                            rel(&a, &b) < 1e-10,
                            "{} {at:?}: {}",
                            model.name(),
                            rel(&a, &b)
                        );
                    } else {
                        assert!(
                            field.at(at).fim(&pose).is_err(),
                            "trace field must refuse a full FIM"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn distance_predicate_is_applied_per_lattice_point() {
    let (lm, lattice) = setting();
    let sel = DistanceRange { min: 0.5, max: 3.0 };
    let model: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let field: Field = Field::build(
        model.clone(),
        FactorKind::Information,
        lattice,
        &lm,
        &sel,
        BuildOptions::default(),
    )
    .unwrap();
    let direct = DirectMap::new(model, FactorKind::Information, lm.clone(), sel, 1.0).unwrap();
    let mut r = rng(9);
    for _ in 0..10 {
        let pose = random_pose(&mut r, [-2.0, -2.0, -1.0], [2.0, 2.0, 1.0]);
        let reference = SampledAt {
            map: &direct,
            lattice,
            at: QueryAt::Nearest,
        };
        let (a, b) = (
            field.at(QueryAt::Nearest).fim(&pose).unwrap(),
            reference.fim(&pose).unwrap(),
        );
        assert!(rel(&a, &b) < 1e-10);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn quadratic_field_matches_direct_at_random_lattice_points(seed in 0u64..10_000, ix in 0usize..5, iy in 0usize..5, iz in 0usize..3) {
        let lm = uniform_landmarks(60, [-5.0; 3], [5.0; 3], seed);
        let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 1.0).unwrap();
        let model: VisibilityModel = QuadraticVisibility::new(0.7, 0.6).unwrap().into();
        let field: Field = Field::build(model.clone(), FactorKind::Information, lattice, &lm, &AllLandmarks, BuildOptions::default()).unwrap();
        let direct = DirectMap::new(model, FactorKind::Information, lm, AllLandmarks, 1.0).unwrap();
        let mut r = rng(seed);
        let pose = random_pose(&mut r, [0.0; 3], [1.0; 3]).with_translation(lattice.point([ix, iy, iz]));
        let (a, b) = (field.at(QueryAt::Nearest).fim(&pose).unwrap(), direct.fim(&pose).unwrap());
        prop_assert!(rel(&a, &b) < 1e-10);
    }
}
