//! Build and query times in the paper's simulation setting: 1000 landmarks uniform in
//! 10 x 10 x 5 m, field over 9 x 9 x 4 m at 0.5 m (19 x 19 x 9 = 3249 lattice points), 200 random
//! query poses with positions in 0.8x the field range. Run with `cargo bench -p fif-core` or
//! `just bench-core`. Query benches time one pass over the 200 poses (divide by 200 for per-query).

#![allow(clippy::unwrap_used)] // a benchmark of fixed, valid inputs

use std::hint::black_box;
use std::sync::LazyLock;

use fif_core::field::BuildOptions;
use fif_core::visibility::QuadraticVisibility;
use fif_core::{
    AllLandmarks, FactorKind, Field, GpVisibility, InformationMap, Lattice, Metric, PinholeCamera,
    Point3, PointCloudMap, Pose, QueryAt, Vector3, VisibilityModel,
};
use nalgebra::UnitQuaternion;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn main() {
    divan::main();
}

struct Setting {
    landmarks: Vec<Point3>,
    lattice: Lattice,
    poses: Vec<Pose>,
}

static SETTING: LazyLock<Setting> = LazyLock::new(|| {
    let mut r = StdRng::seed_from_u64(0);
    let landmarks = (0..1000)
        .map(|_| {
            Point3::new(
                r.random_range(-5.0..5.0),
                r.random_range(-5.0..5.0),
                r.random_range(-2.5..2.5),
            )
        })
        .collect();
    let lattice = Lattice::new([-4.5, -4.5, -2.0], [4.5, 4.5, 2.0], 0.5).unwrap();
    let poses = (0..200)
        .map(|_| {
            let t = Vector3::new(
                r.random_range(-3.6..3.6),
                r.random_range(-3.6..3.6),
                r.random_range(-1.6..1.6),
            );
            let q = UnitQuaternion::from_euler_angles(
                r.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                r.random_range(-1.5..1.5),
                r.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            );
            Pose::new(q.to_rotation_matrix(), t)
        })
        .collect();
    Setting {
        landmarks,
        lattice,
        poses,
    }
});

fn model(name: &str) -> VisibilityModel {
    match name {
        "Q" => QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5)
            .unwrap()
            .into(),
        "G30" => GpVisibility::shipped(30).unwrap().into(),
        "G70" => GpVisibility::shipped(70).unwrap().into(),
        "G150" => GpVisibility::shipped(150).unwrap().into(),
        _ => unreachable!(),
    }
}

fn build(name: &str, kind: FactorKind) -> Field {
    let s = &*SETTING;
    Field::build(
        model(name),
        kind,
        s.lattice,
        &s.landmarks,
        &AllLandmarks,
        BuildOptions::default(),
    )
    .unwrap()
}

#[divan::bench(args = ["Q", "G30", "G70", "G150"], sample_count = 3, sample_size = 1)]
fn build_information(name: &str) -> Field {
    build(name, FactorKind::Information)
}

#[divan::bench(args = ["Q", "G30", "G70", "G150"], sample_count = 3, sample_size = 1)]
fn build_trace(name: &str) -> Field {
    build(name, FactorKind::Trace)
}

fn pc() -> PointCloudMap {
    PointCloudMap::new(
        SETTING.landmarks.clone(),
        PinholeCamera::default(),
        AllLandmarks,
        1.0,
    )
    .unwrap()
}

fn over_poses(bencher: divan::Bencher, f: impl Fn(&Pose) -> f64 + Sync) {
    let poses = &SETTING.poses;
    bencher.bench(|| {
        let mut acc = 0.0;
        for p in poses {
            acc += f(black_box(p));
        }
        acc
    });
}

#[divan::bench(args = ["fim", "det", "mineig", "trace"])]
fn query_pc(bencher: divan::Bencher, what: &str) {
    let map = pc();
    over_poses(bencher, |p| match what {
        "fim" => map.fim(p).unwrap()[(0, 0)],
        "det" => Metric::Det.eval(&map, p).unwrap(),
        "mineig" => Metric::MinEig.eval(&map, p).unwrap(),
        _ => Metric::Trace.eval(&map, p).unwrap(),
    });
}

/// Queries of information fields: `fim` at the nearest point, metrics trilinear (as in the
/// paper's Table `tb:sim_complexity`).
#[divan::bench(args = ["Q/fim", "Q/det", "Q/mineig", "Q/trace", "G30/fim", "G30/det", "G70/fim", "G70/det", "G70/mineig", "G70/trace", "G150/fim", "G150/det"])]
fn query_information_field(bencher: divan::Bencher, arg: &str) {
    let (name, what) = arg.split_once('/').unwrap();
    let field = build(name, FactorKind::Information);
    let near = field.at(QueryAt::Nearest);
    let tri = field.at(QueryAt::Trilinear);
    over_poses(bencher, |p| match what {
        "fim" => near.fim(p).unwrap()[(0, 0)],
        "det" => Metric::Det.eval(&tri, p).unwrap(),
        "mineig" => Metric::MinEig.eval(&tri, p).unwrap(),
        _ => Metric::Trace.eval(&tri, p).unwrap(),
    });
}

#[divan::bench(args = ["Q", "G30", "G70", "G150"])]
fn query_trace_field(bencher: divan::Bencher, name: &str) {
    let field = build(name, FactorKind::Trace);
    let tri = field.at(QueryAt::Trilinear);
    over_poses(bencher, |p| tri.trace(p).unwrap());
}

#[divan::bench(args = ["G70/det", "G70/trace"])]
fn query_gradient(bencher: divan::Bencher, arg: &str) {
    let (name, what) = arg.split_once('/').unwrap();
    let kind = if what == "trace" {
        FactorKind::Trace
    } else {
        FactorKind::Information
    };
    let field = build(name, kind);
    let tri = field.at(QueryAt::Trilinear);
    let metric: Metric = what.parse().unwrap();
    over_poses(bencher, |p| {
        metric.eval_with_gradient(&tri, p).unwrap().dtheta.x
    });
}

/// One call of the GP positional-sample kernel: 1000 bearings x N_s axes (single thread).
#[divan::bench(args = [30, 150])]
fn kernel_gp_samples_1000(bencher: divan::Bencher, n_s: usize) {
    let gp = GpVisibility::shipped(n_s).unwrap();
    let us: Vec<Vector3> = SETTING
        .landmarks
        .iter()
        .map(|p| p.coords.normalize())
        .collect();
    let (ux, uy, uz): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        us.iter().map(|u| u.x).collect(),
        us.iter().map(|u| u.y).collect(),
        us.iter().map(|u| u.z).collect(),
    );
    let mut out = vec![0.0; 1000 * n_s];
    bencher.bench_local(|| {
        fif_core::VisibilityApprox::positional_samples_batch(&gp, &ux, &uy, &uz, &mut out, 1000);
        out[7]
    });
}
