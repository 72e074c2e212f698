//! The field reader against hostile bytes (issue 10): arbitrary bytes never panic, and every
//! single-bit flip of a valid file is refused (the checksum covers magic, version, header and
//! factors; FNV-1a changes under any one-byte change).
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use fif_core::field::BuildOptions;
use fif_core::io::AnyField;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{AllLandmarks, FactorKind, Field, GpVisibility, Lattice, Point3};
use proptest::prelude::*;

fn landmarks() -> Vec<Point3> {
    (0..12)
        .map(|i| {
            Point3::new(
                (i % 4) as f64 - 1.5,
                (i / 4) as f64 - 1.0,
                3.0 + 0.1 * i as f64,
            )
        })
        .collect()
}

fn small_file(gp: bool) -> Vec<u8> {
    let lattice = Lattice::new([-0.5; 3], [0.5; 3], 0.5).unwrap();
    let model = if gp {
        GpVisibility::shipped(30).unwrap().into()
    } else {
        QuadraticVisibility::new(0.785, 0.5).unwrap().into()
    };
    let f: Field<f32> = Field::build(
        model,
        FactorKind::Trace,
        lattice,
        &landmarks(),
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    f.to_bytes()
}

#[test]
fn every_single_bit_flip_of_a_valid_file_is_refused() {
    for gp in [false, true] {
        let good = small_file(gp);
        assert!(AnyField::from_bytes(&good, "good.fif").is_ok());
        for byte in 0..good.len() {
            for bit in 0..8 {
                let mut b = good.clone();
                b[byte] ^= 1 << bit;
                assert!(
                    AnyField::from_bytes(&b, "flipped.fif").is_err(),
                    "flip of bit {bit} of byte {byte} (of {}) accepted",
                    good.len()
                );
            }
        }
    }
}

#[test]
fn truncations_and_extensions_are_refused() {
    let good = small_file(false);
    for n in 0..good.len() {
        assert!(
            AnyField::from_bytes(&good[..n], "cut.fif").is_err(),
            "cut at {n}"
        );
    }
    let mut longer = good.clone();
    longer.push(0);
    assert!(AnyField::from_bytes(&longer, "long.fif").is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = AnyField::from_bytes(&bytes, "fuzz.fif");
    }

    #[test]
    fn a_valid_prefix_with_arbitrary_rest_never_panics_nor_passes(
        cut in 0usize..400,
        rest in proptest::collection::vec(any::<u8>(), 0..400),
    ) {
        let good = small_file(false);
        let cut = cut.min(good.len() - 1);
        let mut b = good[..cut].to_vec();
        b.extend(&rest);
        prop_assume!(b != good);
        prop_assert!(AnyField::from_bytes(&b, "fuzz.fif").is_err());
    }
}
