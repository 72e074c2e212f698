//! Issue 10, "memory at scale": the positional factor processes admitted landmarks in chunks of
//! the scratch's capacity, so scratch memory is bounded whatever the landmark count. Chunking must
//! not change the result: bit-identical on the outer-product path (same order of additions), and
//! equal to 1e-12 relative on the GEMM and trace paths (sums of chunk products).
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;
use common::max_rel;

use fif_core::factor::{FACTOR_CHUNK, FactorKind, FactorScratch};
use fif_core::visibility::QuadraticVisibility;
use fif_core::{GemmPrecision, GpVisibility, Point3, VisibilityModel};

fn landmarks(n: usize) -> Vec<Point3> {
    common::spiral_landmarks(n)
}

fn factor(model: &VisibilityModel, kind: FactorKind, lm: &[Point3], cap: usize) -> Vec<f64> {
    common::factor_at(model, kind, lm, cap, GemmPrecision::F64)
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
