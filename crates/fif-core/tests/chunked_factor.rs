//! Issue 10, "memory at scale": the positional factor processes admitted landmarks in chunks of
//! the scratch's capacity, so scratch memory is bounded whatever the landmark count. Chunking must
//! not change the result: bit-identical on the outer-product path (same order of additions), and
//! equal to 1e-12 relative on the GEMM and trace paths (sums of chunk products).
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use fif_core::factor::{FACTOR_CHUNK, FactorKind, FactorScratch, positional_factor};
use fif_core::visibility::QuadraticVisibility;
use fif_core::{AllLandmarks, GpVisibility, Point3, Vector3, VisibilityApprox, VisibilityModel};

fn landmarks(n: usize) -> Vec<Point3> {
    (0..n)
        .map(|i| {
            let a = i as f64 * 0.7;
            Point3::new(
                3.0 * a.cos(),
                2.0 * (1.3 * a).sin(),
                1.0 + (i % 7) as f64 * 0.4,
            )
        })
        .collect()
}

fn factor(model: &VisibilityModel, kind: FactorKind, lm: &[Point3], cap: usize) -> Vec<f64> {
    let mut scratch = FactorScratch::with_capacity(model, cap);
    let mut out = vec![0.0; model.len() * kind.width()];
    let t = Vector3::new(0.1, -0.2, 0.05);
    positional_factor(
        model,
        kind,
        &t,
        lm,
        &AllLandmarks,
        1.0,
        &mut scratch,
        &mut out,
    );
    out
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn chunked_factors_equal_a_single_pass() {
    let lm = landmarks(300);
    let gp: VisibilityModel = GpVisibility::shipped(70).unwrap().into();
    let quad: VisibilityModel = QuadraticVisibility::new(0.785, 0.5).unwrap().into();
    for (model, kind, exact) in [
        (&gp, FactorKind::Information, false),
        (&gp, FactorKind::Trace, false),
        (&quad, FactorKind::Information, true),
        (&quad, FactorKind::Trace, false),
    ] {
        let one = factor(model, kind, &lm, 1000);
        // 300 = 4 x 64 + 44 and 300 = 42 x 7 + 6: chunks on the GEMM path and below the GEMM
        // threshold (<= 8 landmarks, outer products) mixed in one factor.
        for cap in [7, 64, 299] {
            let chunked = factor(model, kind, &lm, cap);
            if exact {
                assert_eq!(one, chunked, "{kind:?} cap {cap}: must be bit-identical");
            } else {
                let d = max_rel(&one, &chunked);
                assert!(d < 1e-12, "{kind:?} cap {cap}: relative difference {d}");
            }
        }
    }
}

#[test]
fn the_default_scratch_is_bounded_by_the_chunk() {
    let gp: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    assert_eq!(FactorScratch::new(&gp, 2_000_000).capacity(), FACTOR_CHUNK);
    let lm = landmarks(FACTOR_CHUNK + 5);
    // A scratch for more landmarks than a chunk still holds one chunk; the result equals a
    // scratch that holds them all.
    let bounded = factor(&gp, FactorKind::Information, &lm, FACTOR_CHUNK);
    let all = factor(&gp, FactorKind::Information, &lm, lm.len());
    assert!(max_rel(&all, &bounded) < 1e-12);
}
