//! One case: build a map (timed) and time its queries.

use std::hint::black_box;
use std::time::Instant;

use fif_core::{FactorKind, InformationMap, Lattice, Metric, PointCloudMap, Pose, QueryAt};
use serde::{Deserialize, Serialize};

use super::Config;
use crate::harness::Result;

/// One measurement: a build or a query kind of one map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The map (`PC` is the point cloud).
    pub map: String,
    /// `build` or `query`.
    pub stage: String,
    /// `build`, `fim`, `det`, `mineig` or `trace`.
    pub metric: String,
    /// Median time (us; per query, or the build).
    pub median_us: f64,
    /// 10th percentile (us).
    pub p10_us: f64,
    /// 90th percentile (us).
    pub p90_us: f64,
    /// Repetitions behind the percentiles.
    pub n: u64,
    /// Build time (s; builds only).
    pub build_s: f64,
    /// Memory of the map (bytes; builds only).
    pub bytes: f64,
    /// Memory per lattice point (bytes; field builds only).
    pub bytes_per_voxel: f64,
}

/// The setting: landmarks, lattice, poses, the point cloud.
pub struct Setup {
    landmarks: Vec<fif_core::Point3>,
    lattice: Lattice,
    poses: Vec<Pose>,
    pc: PointCloudMap,
    reps: usize,
}

impl Setup {
    /// The setting of `config`.
    pub fn new(config: &Config) -> Result<Self> {
        let s = fif_sim::PaperSetting::new(
            config.landmarks,
            config.landmark_seed,
            config.poses,
            config.pose_seed,
        );
        Ok(Self {
            pc: crate::point_cloud(&s.landmarks)?,
            landmarks: s.landmarks,
            lattice: s.lattice,
            poses: s.poses,
            reps: config.repetitions.max(1),
        })
    }
}

/// Median, p10, p90 (us per query) of `reps` passes of `f` over `poses`.
fn time_queries(poses: &[Pose], reps: usize, f: impl Fn(&Pose) -> f64) -> (f64, f64, f64) {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = Instant::now();
        let mut acc = 0.0;
        for p in poses {
            acc += f(black_box(p));
        }
        black_box(acc);
        t.push(start.elapsed().as_secs_f64() * 1e6 / poses.len() as f64);
    }
    let s = crate::sorted(&t);
    (
        crate::quantile(&s, 0.5),
        crate::quantile(&s, 0.1),
        crate::quantile(&s, 0.9),
    )
}

fn query_row(map: &str, metric: &str, t: (f64, f64, f64), reps: usize) -> Row {
    Row {
        map: map.into(),
        stage: "query".into(),
        metric: metric.into(),
        median_us: t.0,
        p10_us: t.1,
        p90_us: t.2,
        n: reps as u64,
        build_s: f64::NAN,
        bytes: f64::NAN,
        bytes_per_voxel: f64::NAN,
    }
}

fn ev(m: Metric, map: &dyn InformationMap, p: &Pose) -> f64 {
    m.eval(map, p).unwrap_or(f64::NAN)
}

fn fim00(map: &dyn InformationMap, p: &Pose) -> f64 {
    map.fim(p).map(|f| f[(0, 0)]).unwrap_or(0.0)
}

/// The point cloud's rows: its memory, then FIM, det, mineig and trace queries.
pub fn point_cloud(s: &Setup) -> Result<Vec<Row>> {
    let nan = f64::NAN;
    let mut rows = vec![Row {
        map: "PC".into(),
        stage: "build".into(),
        metric: "build".into(),
        median_us: nan,
        p10_us: nan,
        p90_us: nan,
        n: 0,
        build_s: 0.0,
        bytes: (s.landmarks.len() * 3 * 8) as f64,
        bytes_per_voxel: nan,
    }];
    let t = time_queries(&s.poses, s.reps, |p| fim00(&s.pc, p));
    rows.push(query_row("PC", "fim", t, s.reps));
    for m in [Metric::Det, Metric::MinEig, Metric::Trace] {
        let t = time_queries(&s.poses, s.reps, |p| ev(m, &s.pc, p));
        rows.push(query_row("PC", m.name(), t, s.reps));
    }
    Ok(rows)
}

/// A field's rows: its build, then (information fields) FIM, det and mineig, then trace.
pub fn field(map: &str, s: &Setup) -> Result<Vec<Row>> {
    let name: crate::MapName = map.parse()?;
    let start = Instant::now();
    let field = name.build(s.lattice, &s.landmarks)?;
    let secs = start.elapsed().as_secs_f64();
    let bytes = field.factor_bytes() as f64;
    let mut rows = vec![Row {
        map: map.into(),
        stage: "build".into(),
        metric: "build".into(),
        median_us: secs * 1e6,
        p10_us: secs * 1e6,
        p90_us: secs * 1e6,
        n: 1,
        build_s: secs,
        bytes,
        bytes_per_voxel: bytes / s.lattice.len() as f64,
    }];
    let near = field.at(QueryAt::Nearest);
    let tri = field.at(QueryAt::Trilinear);
    if name.kind() == Some(FactorKind::Information) {
        let t = time_queries(&s.poses, s.reps, |p| fim00(&near, p));
        rows.push(query_row(map, "fim", t, s.reps));
        for m in [Metric::Det, Metric::MinEig] {
            let t = time_queries(&s.poses, s.reps, |p| ev(m, &tri, p));
            rows.push(query_row(map, m.name(), t, s.reps));
        }
    }
    let t = time_queries(&s.poses, s.reps, |p| ev(Metric::Trace, &tri, p));
    rows.push(query_row(map, "trace", t, s.reps));
    Ok(rows)
}
