//! Regression: a GP information field whose lattice points admit only a few landmarks each (the
//! warehouse's line-of-sight selection) crashed inside the GEMM of the factor build; the factor
//! at every point must equal the direct sum there.
#![allow(clippy::unwrap_used)]

use fif_core::field::BuildOptions;
use fif_core::{
    DirectMap, DistanceRange, FactorKind, Field, GpVisibility, InformationMap, Lattice, Point3,
    Pose, Vector3,
};

#[test]
fn gp_information_field_with_one_to_a_few_landmarks_per_point() {
    let gp: fif_core::VisibilityModel = GpVisibility::shipped(70).unwrap().into();
    // Landmarks on a line; a 0.6 m distance window admits 0 to 3 of them per lattice point.
    let landmarks: Vec<Point3> = (0..549)
        .map(|i| Point3::new(0.01 * i as f64, 0.3, 0.2))
        .collect();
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
    let direct = DirectMap::new(gp, FactorKind::Information, landmarks, selector, 1.0).unwrap();
    for k in 0..lattice.len() {
        let pose = Pose::from_translation(lattice.point_flat(k))
            .rotated_left(Vector3::new(0.2, -0.4, 0.1));
        let a = field.at(fif_core::QueryAt::Nearest).fim(&pose).unwrap();
        let b = direct.fim(&pose).unwrap();
        assert!((a - b).norm() <= 1e-9 * (1.0 + b.norm()), "point {k}");
    }
}
