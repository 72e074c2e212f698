//! One case: build a map (timed) and time its queries.

use std::hint::black_box;
use std::time::Instant;

use fif_core::{FactorKind, InformationMap, Lattice, Metric, PointCloudMap, Pose, QueryAt};
use serde::{Deserialize, Serialize};

use super::Config;
use super::limits::{exp_rate, fma_peak_gflops, triad_gbs};
use super::work::{build_work, field_query_bytes, point_cloud_query_bytes};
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
    /// Threads of the build (builds and limits; 0 for queries, which run on one thread).
    pub threads: u64,
    /// Achieved GFLOP/s of the build's products (FLOPs counted from the sizes, [`super::work`],
    /// over the whole build time; a lower bound of the products' own rate). For the `limits`
    /// row `fma_peak`: the measured single-core peak.
    pub gflops: f64,
    /// `gflops` over the measured peak times `threads` (filled when the tables are made).
    pub peak_ratio: f64,
    /// Achieved exp/s of a GP build (one exp per landmark and sample axis). For the `limits`
    /// row `exp_rate`: the measured single-core rate.
    pub exps_per_s: f64,
    /// `exps_per_s` over the measured rate times `threads`.
    pub exp_ratio: f64,
    /// Bytes of factors (or landmarks) one query reads.
    pub bytes_read: f64,
    /// Achieved GB/s of a query (`bytes_read` per median time). For the `limits` row `triad`:
    /// the measured single-core bandwidth.
    pub gb_per_s: f64,
    /// `gb_per_s` over the measured bandwidth.
    pub bw_ratio: f64,
    /// Queries: the bytes the timed poses touch (the poses times `bytes_read`, or the whole
    /// field or point cloud if smaller).
    pub touched_bytes: f64,
    /// The `read_*` limits: their level's capacity (bytes; `bytes_read` is the array read).
    pub level_bytes: f64,
    /// Queries: the level whose read bandwidth they are set against (`read_l3`: the smallest of
    /// [`super::limits::read_levels`] holding `touched_bytes`).
    pub level: String,
    /// Queries: `gb_per_s` over that read bandwidth (filled when the tables are made).
    pub level_ratio: f64,
}

/// The setting: landmarks, lattice, poses, the point cloud.
pub struct Setup {
    landmarks: Vec<fif_core::Point3>,
    lattice: Lattice,
    poses: Vec<Pose>,
    pc: PointCloudMap,
    reps: usize,
    limit_passes: usize,
    triad_mb: f64,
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
            limit_passes: config.limit_passes.max(1),
            triad_mb: config.triad_mb,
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
        ..Row::limits_free()
    }
}

impl Row {
    /// The new columns, not measured (NaN; 0 threads).
    fn limits_free() -> Row {
        let nan = f64::NAN;
        Row {
            map: String::new(),
            stage: String::new(),
            metric: String::new(),
            median_us: nan,
            p10_us: nan,
            p90_us: nan,
            n: 0,
            build_s: nan,
            bytes: nan,
            bytes_per_voxel: nan,
            threads: 0,
            gflops: nan,
            peak_ratio: nan,
            exps_per_s: nan,
            exp_ratio: nan,
            bytes_read: nan,
            gb_per_s: nan,
            bw_ratio: nan,
            touched_bytes: nan,
            level_bytes: nan,
            level: String::new(),
            level_ratio: nan,
        }
    }

    /// This query row with `bytes` read per query, over `poses` poses of a map of `map_bytes`.
    fn reading(mut self, bytes: f64, poses: usize, map_bytes: f64) -> Row {
        self.bytes_read = bytes;
        self.gb_per_s = bytes / self.median_us / 1e3;
        self.touched_bytes = (bytes * poses as f64).min(map_bytes);
        self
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
        ..Row::limits_free()
    }];
    let read = point_cloud_query_bytes(s.landmarks.len());
    let n = s.poses.len();
    let t = time_queries(&s.poses, s.reps, |p| fim00(&s.pc, p));
    rows.push(query_row("PC", "fim", t, s.reps).reading(read, n, read));
    for m in [Metric::Det, Metric::MinEig, Metric::Trace] {
        let t = time_queries(&s.poses, s.reps, |p| ev(m, &s.pc, p));
        rows.push(query_row("PC", m.name(), t, s.reps).reading(read, n, read));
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
    let n_v = fif_core::VisibilityApprox::len(field.model());
    let kind = field.kind();
    let work = build_work(
        n_v,
        kind,
        map.starts_with("G-"),
        s.lattice.len(),
        s.landmarks.len(),
    );
    let threads = rayon::current_num_threads() as u64;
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
        threads,
        gflops: work.flops / secs / 1e9,
        exps_per_s: if work.exps > 0.0 {
            work.exps / secs
        } else {
            f64::NAN
        },
        ..Row::limits_free()
    }];
    rows.extend(phase_rows(map, &field, s, map.starts_with("G-"))?);
    let read = |trilinear: bool| field_query_bytes(n_v, kind, trilinear, 8);
    let near = field.at(QueryAt::Nearest);
    let tri = field.at(QueryAt::Trilinear);
    if name.kind() == Some(FactorKind::Information) {
        let t = time_queries(&s.poses, s.reps, |p| fim00(&near, p));
        rows.push(query_row(map, "fim", t, s.reps).reading(read(false), s.poses.len(), bytes));
        for m in [Metric::Det, Metric::MinEig] {
            let t = time_queries(&s.poses, s.reps, |p| ev(m, &tri, p));
            rows.push(query_row(map, m.name(), t, s.reps).reading(
                read(true),
                s.poses.len(),
                bytes,
            ));
        }
    }
    let t = time_queries(&s.poses, s.reps, |p| ev(Metric::Trace, &tri, p));
    rows.push(query_row(map, "trace", t, s.reps).reading(read(true), s.poses.len(), bytes));
    let t = time_queries(&s.poses, s.reps, |p| ev(Metric::Trace, &near, p));
    rows.push(query_row(map, TRACE_NEAREST, t, s.reps).reading(read(false), s.poses.len(), bytes));
    Ok(rows)
}

/// The build's phases on one thread (stage `phase`, metric the phase; `median_us` per lattice
/// point), each with the work that sizes it ([`super::work::phase_work`]): the samples' `exp`s,
/// the product's and the positional map's FLOPs.
fn phase_rows(map: &str, field: &fif_core::Field, s: &Setup, gp: bool) -> Result<Vec<Row>> {
    let profile = fif_core::field::profile_build(
        field.model(),
        field.kind(),
        &s.lattice,
        &s.landmarks,
        &fif_core::AllLandmarks,
        1.0,
    )
    .map_err(|e| crate::harness::HarnessError::Experiment(format!("{map}: profile: {e}")))?;
    let n_v = fif_core::VisibilityApprox::len(field.model());
    let points = profile.points as f64;
    Ok(fif_core::factor::Phase::ALL
        .iter()
        .map(|&phase| {
            let secs = profile.of(phase);
            let us = secs * 1e6 / points;
            let w = super::work::phase_work(phase, n_v, field.kind(), gp, &profile);
            let rate = |x: f64| if x > 0.0 { x / secs } else { f64::NAN };
            Row {
                map: map.into(),
                stage: "phase".into(),
                metric: phase.name().into(),
                median_us: us,
                p10_us: us,
                p90_us: us,
                n: profile.points as u64,
                build_s: secs,
                threads: 1,
                gflops: rate(w.flops) / 1e9,
                exps_per_s: rate(w.exps),
                ..Row::limits_free()
            }
        })
        .collect())
}

/// The `limits` case: the measured single-core FMA peak, exp rate and triad bandwidth (map
/// `limits`, stage `limit`; `median_us` is the best pass).
pub fn limits(s: &Setup) -> Result<Vec<Row>> {
    let row = |metric: &str, l: super::limits::Limit| Row {
        map: LIMITS.into(),
        stage: "limit".into(),
        metric: metric.into(),
        median_us: l.seconds * 1e6,
        n: s.limit_passes as u64,
        threads: 1,
        ..Row::limits_free()
    };
    let fma = fma_peak_gflops(20_000, s.limit_passes);
    let exp = exp_rate(4096, 2000, s.limit_passes);
    let elements = ((s.triad_mb * 1e6 / 24.0) as usize).max(1024);
    let triad = triad_gbs(elements, s.limit_passes);
    let reads = super::limits::read_levels().into_iter().map(|level| {
        let l = super::limits::read_gbs(level.array, 1 << 30, s.limit_passes);
        Row {
            gb_per_s: l.value,
            bytes_read: level.array as f64,
            level_bytes: level.capacity as f64,
            ..row(&level.name, l)
        }
    });
    let mut out = vec![
        Row {
            gflops: fma.value,
            ..row("fma_peak", fma)
        },
        Row {
            exps_per_s: exp.value,
            ..row("exp_rate", exp)
        },
        Row {
            gb_per_s: triad.value,
            bytes_read: (elements * 24) as f64,
            ..row("triad", triad)
        },
    ];
    out.extend(reads);
    Ok(out)
}

/// The map name of the limits case.
pub const LIMITS: &str = "limits";

/// The metric of the trace query at the nearest lattice point (the table's `trace` is
/// trilinear, as the paper's).
pub const TRACE_NEAREST: &str = "trace_nearest";

/// Fills the ratio columns of `rows` from its `limits` rows (NaN where a limit is missing).
pub fn with_ratios(rows: &[Row]) -> Vec<Row> {
    let limit = |metric: &str, f: fn(&Row) -> f64| {
        rows.iter()
            .find(|r| r.map == LIMITS && r.metric == metric)
            .map_or(f64::NAN, f)
    };
    let peak = limit("fma_peak", |r| r.gflops);
    let exp = limit("exp_rate", |r| r.exps_per_s);
    let bw = limit("triad", |r| r.gb_per_s);
    // The smallest level that holds what the queries touch (memory if none does).
    let level = |bytes: f64| {
        let reads: Vec<&Row> = rows
            .iter()
            .filter(|r| r.map == LIMITS && r.metric.starts_with("read_"))
            .collect();
        reads
            .iter()
            .filter(|r| r.level_bytes >= bytes)
            .min_by(|a, b| a.level_bytes.total_cmp(&b.level_bytes))
            .or_else(|| {
                reads
                    .iter()
                    .max_by(|a, b| a.level_bytes.total_cmp(&b.level_bytes))
            })
            .map(|r| (r.metric.clone(), r.gb_per_s))
    };
    rows.iter()
        .map(|r| {
            let mut r = r.clone();
            if r.stage == "build" || r.stage == "phase" {
                let t = r.threads.max(1) as f64;
                r.peak_ratio = r.gflops / (peak * t);
                r.exp_ratio = r.exps_per_s / (exp * t);
            } else if r.stage == "query" {
                r.bw_ratio = r.gb_per_s / bw;
                if let Some((name, gbs)) = level(r.touched_bytes) {
                    r.level = name;
                    r.level_ratio = r.gb_per_s / gbs;
                }
            }
            r
        })
        .collect()
}
