//! Regression: a GP information field whose lattice points admit only a few landmarks each (the
//! warehouse's line-of-sight selection) crashed inside the GEMM of the factor build; the factor
//! at every point must equal the direct sum there.
//!
//! Cause: nalgebra 0.35's GEMM fallback for dimensions <= 5 overruns strided columns
//! (dimforge/nalgebra#1616), and `S^T` is strided. In a release build the overrun corrupts the
//! heap silently, so this test can only catch it in a debug build, where the standard library's
//! precondition checks abort on the out-of-bounds `get_unchecked`: CI runs it that way too
//! (`.ci/run`). With the outer-product path disabled (`GEMM_MIN_LANDMARKS = 0`) it aborts there.
#![allow(clippy::unwrap_used)]

use fif_core::field::BuildOptions;
use fif_core::{
    DirectMap, DistanceRange, FactorKind, Field, GpVisibility, InformationMap, Lattice, Point3,
    Pose, Vector3,
};

#[test]
fn gp_information_field_with_one_to_a_few_landmarks_per_point() {
    let gp: fif_core::VisibilityModel = GpVisibility::shipped(70).unwrap().into();
    // Landmarks 0.2 m apart on a line; a 0.6 m distance window admits 0 to 5 of them per lattice
    // point, the sizes at which nalgebra's GEMM takes its faulty fallback.
    let landmarks: Vec<Point3> = (0..26)
        .map(|i| Point3::new(0.2 * i as f64, 0.3, 0.2))
        .collect();
    let admitted = |p: Point3| landmarks.iter().filter(|l| (*l - p).norm() <= 0.6).count();
    let selector = DistanceRange { min: 0.0, max: 0.6 };
    let lattice = Lattice::new([0.0, 0.0, 0.0], [5.0, 1.0, 1.0], 0.5).unwrap();
    let field: Field = Field::build(
        gp.clone(),
        FactorKind::Information,
        lattice,
        &landmarks,
        &selector,
        BuildOptions::default(),
    )
    .unwrap();
    let direct = DirectMap::new(
        gp,
        FactorKind::Information,
        landmarks.clone(),
        selector,
        1.0,
    )
    .unwrap();
    let few = (0..lattice.len())
        .filter(|&k| (1..=5).contains(&admitted(lattice.point_flat(k).into())))
        .count();
    assert!(
        few >= 20,
        "only {few} lattice points admit 1 to 5 landmarks"
    );
    for k in 0..lattice.len() {
        let pose = Pose::from_translation(lattice.point_flat(k))
            .rotated_left(Vector3::new(0.2, -0.4, 0.1));
        let a = field.at(fif_core::QueryAt::Nearest).fim(&pose).unwrap();
        let b = direct.fim(&pose).unwrap();
        assert!((a - b).norm() <= 1e-9 * (1.0 + b.norm()), "point {k}");
    }
}
