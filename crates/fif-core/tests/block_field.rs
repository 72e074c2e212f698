//! The block-sparse field (Sec. VI-C): equal to the dense field over the same points, grown
//! incrementally equal to a batch build, queries across block borders, coverage errors, files.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use fif_core::field::{BlockField, BuildOptions, QueryAt};
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, DistanceRange, FactorKind, Field, FifError, GpVisibility, InformationMap,
    Lattice, Metric, Point3, Pose, Vector3, VisibilityModel,
};

fn landmarks(n: usize, seed: u64) -> Vec<Point3> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| Point3::new(10.0 * next() - 5.0, 10.0 * next() - 5.0, 5.0 * next() - 2.5))
        .collect()
}

fn models() -> Vec<(VisibilityModel, FactorKind)> {
    vec![
        (
            GpVisibility::shipped(30).unwrap().into(),
            FactorKind::Information,
        ),
        (
            QuadraticVisibility::new(0.785, 0.5).unwrap().into(),
            FactorKind::Information,
        ),
        (GpVisibility::shipped(70).unwrap().into(), FactorKind::Trace),
    ]
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn a_fully_allocated_block_field_equals_the_dense_field_bit_for_bit() {
    let lm = landmarks(200, 1);
    let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 1.5, 1.0], 0.5).unwrap();
    let range = DistanceRange { min: 0.1, max: 4.0 };
    for (model, kind) in models() {
        let dense: Field = Field::build(
            model.clone(),
            kind,
            lattice,
            &lm,
            &range,
            BuildOptions::default(),
        )
        .unwrap();
        let mut block: BlockField = BlockField::new(model, kind, lattice.min, 0.5, 4, 1.0).unwrap();
        block.add_landmarks(&lm, &range).unwrap();
        block
            .allocate_box(lattice.min, lattice.max, &range)
            .unwrap();
        for k in 0..lattice.len() {
            let g = lattice.unflat(k).map(|v| v as i64);
            assert_eq!(
                block.factors_at(g).unwrap(),
                dense.factors_at(k),
                "{kind:?} point {k}"
            );
        }
        // Dims 9 x 8 x 5 in blocks of 4: 3 x 2 x 2 blocks.
        assert_eq!(block.n_blocks(), 12);
        let conv = BlockField::from_dense(&dense, 4).unwrap();
        for k in 0..lattice.len() {
            let g = lattice.unflat(k).map(|v| v as i64);
            assert_eq!(conv.factors_at(g), block.factors_at(g));
        }
    }
}

#[test]
fn an_incrementally_grown_field_equals_a_batch_build() {
    let lm = landmarks(240, 2);
    let range = DistanceRange { min: 0.1, max: 3.0 };
    for (model, kind) in models() {
        let mut grown: BlockField =
            BlockField::new(model.clone(), kind, [0.0; 3], 0.5, 8, 1.0).unwrap();
        // An exploration: blocks allocated around the robot, landmarks arriving in batches.
        let path = [
            [-3.0, -3.0, 0.0],
            [-1.0, -2.0, 0.0],
            [1.0, 0.0, 0.5],
            [3.0, 2.0, 0.0],
        ];
        for (step, p) in path.iter().enumerate() {
            grown
                .add_landmarks(&lm[step * 60..(step + 1) * 60], &range)
                .unwrap();
            grown
                .allocate_around(&Vector3::from(*p), 2.0, &range)
                .unwrap();
        }
        let mut batch: BlockField = BlockField::new(model, kind, [0.0; 3], 0.5, 8, 1.0).unwrap();
        batch.add_landmarks(&lm, &range).unwrap();
        batch.allocate(&grown.block_keys(), &range).unwrap();
        assert_eq!(batch.block_keys(), grown.block_keys());
        let mut worst = 0.0f64;
        for key in grown.block_keys() {
            for z in 0..8 {
                for y in 0..8 {
                    for x in 0..8 {
                        let g = [key[0] * 8 + x, key[1] * 8 + y, key[2] * 8 + z];
                        let a: Vec<f64> = grown.factors_at(g).unwrap().to_vec();
                        let b: Vec<f64> = batch.factors_at(g).unwrap().to_vec();
                        worst = worst.max(max_rel(&b, &a));
                    }
                }
            }
        }
        assert!(worst < 1e-12, "{kind:?}: max relative difference {worst}");
        // Removing the last batch equals never adding it.
        let mut removed = grown.clone();
        removed
            .remove_landmarks(&(180..240).collect::<Vec<_>>(), &range)
            .unwrap();
        let mut fewer: BlockField =
            BlockField::new(removed.model().clone(), kind, [0.0; 3], 0.5, 8, 1.0).unwrap();
        fewer.add_landmarks(&lm[..180], &range).unwrap();
        fewer.allocate(&grown.block_keys(), &range).unwrap();
        let g = [0, 0, 0];
        let d = max_rel(fewer.factors_at(g).unwrap(), removed.factors_at(g).unwrap());
        assert!(d < 1e-10, "{kind:?}: remove vs rebuild {d}");
        assert!(
            removed.remove_landmarks(&[200], &range).is_err(),
            "removed twice"
        );
    }
}

#[test]
fn queries_equal_the_dense_field_and_cross_block_borders() {
    let lm = landmarks(150, 3);
    let lattice = Lattice::new([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0], 0.5).unwrap();
    let model: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let dense: Field = Field::build(
        model.clone(),
        FactorKind::Information,
        lattice,
        &lm,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap();
    // Blocks of 2: almost every trilinear cell spans several blocks.
    let block = BlockField::from_dense(&dense, 2).unwrap();
    let mut poses = Vec::new();
    for k in 0..40 {
        let f = k as f64 / 40.0;
        let t = Vector3::new(
            -1.9 + 3.7 * f,
            1.8 - 3.3 * f,
            -0.9 + 1.7 * (7.0 * f).sin().abs(),
        );
        let r = nalgebra::Rotation3::from_euler_angles(0.3 * k as f64, 0.7, -0.2 * k as f64);
        poses.push(Pose::new(r, t));
    }
    for at in [QueryAt::Nearest, QueryAt::Trilinear] {
        let (d, b) = (dense.at(at), block.at(at));
        for p in &poses {
            assert_eq!(d.fim(p).unwrap(), b.fim(p).unwrap());
            assert_eq!(
                d.fim_with_gradient(p).unwrap(),
                b.fim_with_gradient(p).unwrap()
            );
            assert_eq!(
                Metric::LogDet.eval_with_gradient(&d, p).ok(),
                Metric::LogDet.eval_with_gradient(&b, p).ok()
            );
            assert_eq!(
                d.trace_with_gradient(p).unwrap(),
                b.trace_with_gradient(p).unwrap()
            );
        }
    }
}

#[test]
fn an_unallocated_position_is_not_covered_and_an_error() {
    let model: VisibilityModel = QuadraticVisibility::new(0.785, 0.5).unwrap().into();
    let mut f: BlockField =
        BlockField::new(model, FactorKind::Information, [0.0; 3], 1.0, 8, 1.0).unwrap();
    f.add_landmarks(&landmarks(20, 4), &AllLandmarks).unwrap();
    assert_eq!(
        f.allocate_around(&Vector3::new(3.0, 3.0, 3.0), 1.0, &AllLandmarks)
            .unwrap(),
        1
    );
    assert!(f.covered(&Vector3::new(3.5, 3.5, 3.5)));
    // The cell of x = 7.5 needs the point g = 8, in the next block.
    assert!(!f.covered(&Vector3::new(7.5, 3.0, 3.0)));
    let p = Pose::new(
        nalgebra::Rotation3::identity(),
        Vector3::new(20.0, 0.0, 0.0),
    );
    for at in [QueryAt::Nearest, QueryAt::Trilinear] {
        assert!(matches!(f.at(at).fim(&p), Err(FifError::NotCovered { .. })));
    }
    // Allocation beyond the memory budget is refused up front.
    f.set_memory_budget(Some(2 * f.block_bytes()));
    let e = f.allocate_around(&Vector3::new(30.0, 30.0, 30.0), 20.0, &AllLandmarks);
    assert!(matches!(e, Err(FifError::MemoryBudget { .. })), "{e:?}");
    assert_eq!(f.n_blocks(), 1);
}

#[test]
fn a_block_field_file_round_trips_and_every_bit_flip_is_refused() {
    let model: VisibilityModel = QuadraticVisibility::new(0.785, 0.5).unwrap().into();
    let mut f: BlockField<f32> =
        BlockField::new(model, FactorKind::Trace, [0.5; 3], 1.0, 2, 1.0).unwrap();
    let range = DistanceRange { min: 0.1, max: 3.0 };
    f.add_landmarks(&landmarks(6, 5), &range).unwrap();
    f.allocate_around(&Vector3::zeros(), 1.5, &range).unwrap();
    f.remove_landmarks(&[2], &range).unwrap();
    let bytes = f.to_bytes();
    let back = BlockField::<f32>::from_bytes(&bytes, "b.fifb").unwrap();
    assert_eq!(back.to_bytes(), bytes);
    assert_eq!(back.block_keys(), f.block_keys());
    assert!(!back.is_active(2) && back.is_active(3));
    for byte in 0..bytes.len() {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[byte] ^= 1 << bit;
            assert!(
                BlockField::<f32>::from_bytes(&b, "x.fifb").is_err(),
                "byte {byte} bit {bit}"
            );
        }
    }
    assert!(
        BlockField::<f64>::from_bytes(&bytes, "x.fifb").is_err(),
        "precision mismatch"
    );
    let dir = std::env::temp_dir().join(format!("fif-block-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("f.fifb");
    f.save(&p).unwrap();
    assert_eq!(BlockField::<f32>::load(&p).unwrap().to_bytes(), bytes);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn keys_around_bounds_and_the_dense_extent_describe_the_allocated_blocks() {
    let range = DistanceRange { min: 0.1, max: 3.0 };
    let model: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let mut f: BlockField =
        BlockField::new(model, FactorKind::Trace, [0.5; 3], 1.0, 4, 1.0).unwrap();
    let centre = Vector3::new(2.0, 2.0, 2.0);
    let keys = f.keys_around(&centre, 1.0);
    assert_eq!(f.allocate_around(&centre, 1.0, &range).unwrap(), keys.len());
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, f.block_keys());
    // Points 0.5, 1.5, 2.5, 3.5 per axis: the ball of radius 1 around 2 stays in block 0.
    assert_eq!(f.block_keys(), vec![[0, 0, 0]]);
    let (lo, hi) = f.block_bounds([0, 0, 0]);
    assert_eq!(
        (lo, hi),
        (Vector3::new(0.5, 0.5, 0.5), Vector3::new(3.5, 3.5, 3.5))
    );
    assert_eq!(f.dense_extent_bytes(), f.factor_bytes());
    // Two blocks on a diagonal: the dense box over their extent has 8 blocks' points.
    f.allocate(&[[1, 1, 1]], &range).unwrap();
    assert_eq!(f.dense_extent_bytes(), 4 * f.factor_bytes());
    assert_eq!(f.block_bounds([1, 1, 1]).0, Vector3::new(4.5, 4.5, 4.5));
}

#[test]
fn the_relative_difference_of_block_fields_sees_a_changed_landmark_and_refuses_other_blocks() {
    let lm = landmarks(80, 5);
    let range = DistanceRange { min: 0.1, max: 3.0 };
    let model: VisibilityModel = GpVisibility::shipped(30).unwrap().into();
    let make = |pts: &[Point3]| {
        let mut f: BlockField = BlockField::new(
            model.clone(),
            FactorKind::Information,
            [0.0; 3],
            0.5,
            4,
            1.0,
        )
        .unwrap();
        f.add_landmarks(pts, &range).unwrap();
        f.allocate_box([-1.0; 3], [1.0; 3], &range).unwrap();
        f
    };
    let a = make(&lm);
    assert_eq!(a.max_relative_difference(&a.clone()).unwrap(), 0.0);
    let mut moved = lm.clone();
    moved[0] = Point3::new(0.2, 0.1, 0.4);
    let b = make(&moved);
    let d = a.max_relative_difference(&b).unwrap();
    assert!(d > 1e-6, "a moved landmark must show: {d}");
    let mut c = make(&lm);
    c.allocate(&[[5, 5, 5]], &range).unwrap();
    assert!(a.max_relative_difference(&c).is_err());
}
