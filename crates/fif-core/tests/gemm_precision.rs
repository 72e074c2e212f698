//! The f32 GEMM of the build (`GemmPrecision::F32`, issue 15): it runs only where the build
//! multiplies (the information factor above `OUTER_PRODUCT_MAX_COMPONENTS` components), its
//! result stays within f32 rounding of the f64 one, chunks are summed in f64, and a field built
//! with it stores what its factors say.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use fif_core::factor::{FactorKind, FactorScratch, positional_factor};
use fif_core::field::BuildOptions;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, Field, GemmPrecision, GpVisibility, Lattice, Point3, QueryAt, Vector3,
    VisibilityApprox, VisibilityModel,
};

use common::{max_rel, spiral_landmarks as landmarks};

fn factor(
    model: &VisibilityModel,
    kind: FactorKind,
    lm: &[Point3],
    cap: usize,
    g: GemmPrecision,
) -> Vec<f64> {
    common::factor_at(model, kind, lm, cap, g)
}

#[test]
fn the_f32_gemm_is_within_f32_rounding_of_the_f64_one_and_only_where_the_build_multiplies() {
    let lm = landmarks(300);
    let gp: VisibilityModel = GpVisibility::shipped(70).unwrap().into();
    let exact = factor(&gp, FactorKind::Information, &lm, 1000, GemmPrecision::F64);
    let f32 = factor(&gp, FactorKind::Information, &lm, 1000, GemmPrecision::F32);
    let d = max_rel(&exact, &f32);
    // It did run in f32 (an f64 GEMM would agree to ~1e-15), and stays near f32's epsilon
    // (6e-8) times the conditioning of the GP's positional map.
    assert!(d > 1e-12, "the f32 GEMM left no trace: {d}");
    assert!(d < 1e-4, "f32 GEMM relative difference {d}");
    // Chunks of 64 and 7 landmarks (some below the GEMM threshold) are summed in f64: the same
    // within the same rounding.
    for cap in [7, 64] {
        let chunked = factor(&gp, FactorKind::Information, &lm, cap, GemmPrecision::F32);
        let d = max_rel(&exact, &chunked);
        assert!(d < 1e-4, "cap {cap}: {d}");
    }
    // The trace factor and the quadratic (10 components: outer products) never multiply a GEMM.
    let quad: VisibilityModel = QuadraticVisibility::new(0.785, 0.5).unwrap().into();
    for (model, kind) in [(&gp, FactorKind::Trace), (&quad, FactorKind::Information)] {
        assert_eq!(
            factor(model, kind, &lm, 1000, GemmPrecision::F64),
            factor(model, kind, &lm, 1000, GemmPrecision::F32),
            "{kind:?} with {} components",
            model.len()
        );
    }
}

#[test]
fn a_field_built_with_the_f32_gemm_holds_its_positional_factors_rounded_to_f32() {
    let lm = landmarks(120);
    let gp: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let lattice = Lattice::new([-1.0, -1.0, -0.5], [1.0, 1.0, 0.5], 0.5).unwrap();
    let options = || BuildOptions {
        gemm: GemmPrecision::F32,
        ..BuildOptions::default()
    };
    let f = Field::<f32>::build(
        gp.clone(),
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        options(),
    )
    .unwrap();
    let reference = Field::<f64>::build(
        gp.clone(),
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    let stride = gp.len() * FactorKind::Information.width();
    for k in [0, lattice.len() / 2, lattice.len() - 1] {
        let t = lattice.point_flat(k);
        let mut scratch = FactorScratch::new(&gp, lm.len()).with_gemm(GemmPrecision::F32);
        let mut want = vec![0.0; stride];
        positional_factor(
            &gp,
            FactorKind::Information,
            &t,
            &lm,
            &AllLandmarks,
            1.0,
            &mut scratch,
            &mut want,
        );
        let got: Vec<f64> = f.factors_at(k).iter().map(|v| f64::from(*v)).collect();
        let rounded: Vec<f64> = want.iter().map(|v| f64::from(*v as f32)).collect();
        assert_eq!(got, rounded, "lattice point {k}");
    }
    // And the query of the f32 field stays close to the f64 field's.
    let pose = fif_core::Pose::from_translation(Vector3::zeros());
    let a = f.at(QueryAt::Trilinear);
    let b = reference.at(QueryAt::Trilinear);
    use fif_core::InformationMap;
    let (fa, fb) = (a.fim(&pose).unwrap(), b.fim(&pose).unwrap());
    let d = fif_core::fim_rel_diff::fim_rel_diff(&fa, &fb);
    assert!(d > 0.0 && d < 1e-4, "{d}");
}
