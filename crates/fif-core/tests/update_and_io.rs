//! Incremental add/remove equals a rebuild; save/load round-trips bit-exactly; a file of another
//! version is refused.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use common::*;
use fif_core::field::{BuildOptions, FactorScalar};
use fif_core::io::{AnyField, FIELD_FILE_VERSION};
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, FactorKind, Field, FifError, GpVisibility, InformationMap, Lattice, Point3,
    QueryAt, VisibilityModel,
};

fn lattice() -> Lattice {
    Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 1.0).unwrap()
}

/// The field of `model` and `kind` over the test lattice from `landmarks`, every landmark
/// admitted, default options.
fn build<S: FactorScalar>(
    model: VisibilityModel,
    kind: FactorKind,
    landmarks: &[Point3],
) -> Field<S> {
    Field::build(
        model,
        kind,
        lattice(),
        landmarks,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap()
}

fn max_rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn add_then_remove_equals_rebuild() {
    let all = uniform_landmarks(300, [-5.0; 3], [5.0; 3], 31);
    let (first, second) = all.split_at(180);
    for model in [
        VisibilityModel::from(GpVisibility::shipped(30).unwrap()),
        QuadraticVisibility::new(0.785, 0.5).unwrap().into(),
    ] {
        for kind in [FactorKind::Information, FactorKind::Trace] {
            let full: Field = build(model.clone(), kind, &all);
            let mut inc: Field = build(model.clone(), kind, first);
            inc.add_landmarks(second, &AllLandmarks).unwrap();
            assert!(
                max_rel_diff(inc.data(), full.data()) < 1e-12,
                "add: {}",
                max_rel_diff(inc.data(), full.data())
            );
            assert_eq!(inc.provenance().net_landmarks, 300);
            inc.remove_landmarks(second, &AllLandmarks).unwrap();
            let part: Field = build(model.clone(), kind, first);
            assert!(
                max_rel_diff(inc.data(), part.data()) < 1e-12,
                "remove: {}",
                max_rel_diff(inc.data(), part.data())
            );
        }
    }
}

#[test]
fn save_load_round_trips_bit_exactly_in_both_precisions() {
    let lm = uniform_landmarks(100, [-5.0; 3], [5.0; 3], 32);
    let dir = std::env::temp_dir().join(format!("fif-io-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model: VisibilityModel = GpVisibility::shipped(50).unwrap().into();
    let f64field: Field<f64> = build(model.clone(), FactorKind::Information, &lm);
    let path = dir.join("a.fif");
    f64field.save(&path).unwrap();
    let back = Field::<f64>::load(&path).unwrap();
    assert_eq!(
        back.data().iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        f64field
            .data()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    );
    assert_eq!(back.lattice(), f64field.lattice());
    let pose = random_pose(&mut rng(1), [-1.0; 3], [1.0; 3]);
    assert_eq!(
        back.at(QueryAt::Trilinear).fim(&pose).unwrap(),
        f64field.at(QueryAt::Trilinear).fim(&pose).unwrap()
    );

    let f32field: Field<f32> = build(model, FactorKind::Trace, &lm);
    assert_eq!(f32field.bytes_per_point(), 50 * 4);
    let p32 = dir.join("b.fif");
    f32field.save(&p32).unwrap();
    match AnyField::load(&p32).unwrap() {
        AnyField::F32(f) => assert_eq!(f.data(), f32field.data()),
        AnyField::F64(_) => panic!("precision lost"),
    }
    assert!(matches!(
        Field::<f64>::load(&p32),
        Err(FifError::FieldFile { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_file_of_another_version_is_refused_with_a_clear_message() {
    let lm = uniform_landmarks(20, [-5.0; 3], [5.0; 3], 33);
    let field: Field = build(
        QuadraticVisibility::new(0.785, 0.8).unwrap().into(),
        FactorKind::Trace,
        &lm,
    );
    let mut bytes = field.to_bytes();
    bytes[8..12].copy_from_slice(&(FIELD_FILE_VERSION + 1).to_le_bytes());
    let err = Field::<f64>::from_bytes(&bytes, "x.fif")
        .unwrap_err()
        .to_string();
    assert!(err.contains("x.fif") && err.contains("version 2"), "{err}");
    let mut corrupt = field.to_bytes();
    let n = corrupt.len();
    corrupt[n - 20] ^= 1;
    assert!(
        Field::<f64>::from_bytes(&corrupt, "y.fif")
            .unwrap_err()
            .to_string()
            .contains("checksum")
    );
    assert!(
        Field::<f64>::from_bytes(b"hello", "z.fif")
            .unwrap_err()
            .to_string()
            .contains("magic")
    );
}

#[test]
fn memory_per_point_is_exact() {
    let lm = uniform_landmarks(10, [-5.0; 3], [5.0; 3], 34);
    let q: Field = build(
        QuadraticVisibility::new(0.785, 0.5).unwrap().into(),
        FactorKind::Information,
        &lm,
    );
    assert_eq!(q.bytes_per_point(), 10 * 21 * 8);
    assert_eq!(q.factor_bytes(), q.lattice().len() * 10 * 21 * 8);
    let g: Field = build(
        GpVisibility::shipped(70).unwrap().into(),
        FactorKind::Trace,
        &lm,
    );
    assert_eq!(g.bytes_per_point(), 70 * 8);
}

#[test]
fn empty_landmarks_and_outside_queries_are_errors_not_panics() {
    let model: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let e = Field::<f64>::build(
        model.clone(),
        FactorKind::Information,
        lattice(),
        &[],
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e, FifError::EmptyLandmarks);
    let lm = uniform_landmarks(10, [-5.0; 3], [5.0; 3], 35);
    let f: Field = build(model, FactorKind::Information, &lm);
    let pose = fif_core::Pose::from_translation(fif_core::Vector3::new(2.5, 0.0, 0.0));
    assert!(matches!(
        f.at(QueryAt::Trilinear).fim(&pose),
        Err(FifError::OutsideField { .. })
    ));
    assert!(matches!(
        f.at(QueryAt::Nearest).trace(&pose),
        Err(FifError::OutsideField { .. })
    ));
    let nan = fif_core::Pose::from_translation(fif_core::Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(f.at(QueryAt::Nearest).fim(&nan).is_err());
}

/// Issue 29, cause 12: the field loader sized its input by the file's metadata, so a field read
/// from a pipe (length 0) was refused with a misleading message, and `AnyField::load` read the
/// pipe twice (header, then field). Both now read a FIFO like a file.
#[cfg(unix)]
#[test]
fn a_field_reads_from_a_fifo_as_from_a_file() {
    let lm = uniform_landmarks(60, [-5.0; 3], [5.0; 3], 33);
    let dir = std::env::temp_dir().join(format!("fif-io-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let field: Field<f64> = build(
        QuadraticVisibility::new(0.785, 0.5).unwrap().into(),
        FactorKind::Information,
        &lm,
    );
    let bytes = field.to_bytes();
    let fifo = dir.join("pipe.fif");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("SKIPPED: mkfifo is not available");
        return;
    }
    let feed = |bytes: Vec<u8>| {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::write(fifo, bytes).unwrap())
    };
    let writer = feed(bytes.clone());
    let back = Field::<f64>::load(&fifo).unwrap();
    writer.join().unwrap();
    assert_eq!(back.data(), field.data());
    let writer = feed(bytes);
    match AnyField::load(&fifo).unwrap() {
        AnyField::F64(f) => assert_eq!(f.data(), field.data()),
        AnyField::F32(_) => panic!("precision changed"),
    }
    writer.join().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_set_cancel_flag_stops_the_build_and_a_clear_one_changes_nothing() {
    use std::sync::atomic::AtomicBool;
    let lm = uniform_landmarks(200, [-5.0; 3], [5.0; 3], 7);
    let model: VisibilityModel = QuadraticVisibility::new(0.785, 0.5).unwrap().into();
    let with_flag = |flag: &AtomicBool| {
        Field::<f64>::build(
            model.clone(),
            FactorKind::Information,
            lattice(),
            &lm,
            &AllLandmarks,
            BuildOptions {
                cancel: Some(flag),
                ..BuildOptions::default()
            },
        )
    };
    let err = with_flag(&AtomicBool::new(true)).unwrap_err();
    assert!(matches!(err, FifError::Cancelled { .. }), "{err}");
    let clear = with_flag(&AtomicBool::new(false)).unwrap();
    let plain: Field = build(model.clone(), FactorKind::Information, &lm);
    assert_eq!(clear.data(), plain.data());
}
