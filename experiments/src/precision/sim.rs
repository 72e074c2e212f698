//! The paper's setting: one field in one precision, built (timed, one thread), queried (timed,
//! trilinear, one call per pose) and compared with the f64 field at the accuracy experiment's
//! poses.

use std::time::Instant;

use fif_core::field::{BuildOptions, FactorScalar};
use fif_core::{
    AllLandmarks, FactorKind, Field, GemmPrecision, InformationMap, Lattice, Metric, Point3, Pose,
    QueryAt,
};

use super::Row;
use crate::MapName;
use crate::harness::{HarnessError, Result};
use crate::scaling::queries::time_per_pose;

/// What the sim cases share.
pub struct SimSetup {
    lattice: Lattice,
    landmarks: Vec<Point3>,
    poses: Vec<Pose>,
    build_pool: rayon::ThreadPool,
    build_repetitions: usize,
    repetitions: usize,
}

impl SimSetup {
    /// The paper's setting of `config` (the accuracy experiment's generator).
    pub fn new(config: &super::Config) -> Result<Self> {
        let s = fif_sim::PaperSetting::new(
            config.landmarks,
            config.landmark_seed,
            config.poses,
            config.pose_seed,
        );
        Ok(Self {
            lattice: s.lattice,
            landmarks: s.landmarks,
            poses: s.poses,
            build_pool: rayon::ThreadPoolBuilder::new()
                .num_threads(config.build_threads)
                .build()
                .map_err(|e| HarnessError::Experiment(format!("thread pool: {e}")))?,
            build_repetitions: config.build_repetitions,
            repetitions: config.repetitions,
        })
    }
}

/// The storage scalar and GEMM precision of a precision's name.
fn gemm_of(precision: &str) -> GemmPrecision {
    match precision {
        "f32" => GemmPrecision::F32,
        _ => GemmPrecision::F64,
    }
}

/// Builds `name` in `S` with `gemm` `reps` times on the setup's pool; the last field and the
/// median seconds.
fn build<S: FactorScalar>(
    name: &MapName,
    gemm: GemmPrecision,
    s: &SimSetup,
    reps: usize,
) -> Result<(Field<S>, f64)> {
    let model = name
        .model()
        .map_err(HarnessError::Experiment)?
        .ok_or_else(|| HarnessError::Experiment(format!("{}: not a field", name.label)))?;
    let kind = name.kind().ok_or("a field has a kind")?;
    let mut seconds = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps.max(1) {
        let options = BuildOptions {
            gemm,
            ..BuildOptions::default()
        };
        let t = Instant::now();
        let f = s.build_pool.install(|| {
            Field::<S>::build(
                model.clone(),
                kind,
                s.lattice,
                &s.landmarks,
                &AllLandmarks,
                options,
            )
        })?;
        seconds.push(t.elapsed().as_secs_f64());
        last = Some(f);
    }
    let field = last.ok_or("no build")?;
    Ok((field, crate::quantile(&crate::sorted(&seconds), 0.5)))
}

/// Median and largest of `v`; NaN when it is empty or holds a non-finite value (an error that
/// is not a number must not vanish from the maximum).
pub fn median_max(v: &[f64]) -> (f64, f64) {
    if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    let s = crate::sorted(v);
    (crate::quantile(&s, 0.5), s[s.len() - 1])
}

/// `|a - b| / |b|`.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The row of `map` in `precision`.
pub fn run(map: &str, precision: &str, s: &SimSetup) -> Result<Vec<Row>> {
    let name: MapName = map.parse().map_err(HarnessError::Experiment)?;
    let kind = name.kind().ok_or("a field has a kind")?;
    let (reference, _) = build::<f64>(&name, GemmPrecision::F64, s, 1)?;
    let gemm = gemm_of(precision);
    let mut row = Row::new("sim", map, precision);
    match precision {
        "f64" => {
            let (f, secs) = build::<f64>(&name, gemm, s, s.build_repetitions)?;
            row.bytes = f.factor_bytes() as f64;
            row.build_s = secs;
            measure(&mut row, &f.at(QueryAt::Trilinear), kind, &reference, s)?;
        }
        _ => {
            let (f, secs) = build::<f32>(&name, gemm, s, s.build_repetitions)?;
            row.bytes = f.factor_bytes() as f64;
            row.build_s = secs;
            measure(&mut row, &f.at(QueryAt::Trilinear), kind, &reference, s)?;
        }
    }
    Ok(vec![row])
}

/// Query times and errors against `reference` (trilinear) at the setup's poses.
fn measure(
    row: &mut Row,
    map: &(dyn InformationMap + Sync),
    kind: FactorKind,
    reference: &Field<f64>,
    s: &SimSetup,
) -> Result<()> {
    let exact = reference.at(QueryAt::Trilinear);
    let reps = s.repetitions;
    let time = |q: &dyn Fn(&Pose) -> f64| {
        time_per_pose(&s.poses, reps, |ps| ps.iter().map(q).sum::<f64>())[0]
    };
    let metric = match kind {
        FactorKind::Information => Metric::Det,
        FactorKind::Trace => Metric::Trace,
    };
    if kind == FactorKind::Information {
        row.fim_us = time(&|p| map.fim(p).map_or(0.0, |f| f[(0, 0)]));
        let mut errs = Vec::with_capacity(s.poses.len());
        for p in &s.poses {
            errs.push(fif_core::fim_rel_diff::fim_rel_diff(
                &map.fim(p)?,
                &exact.fim(p)?,
            ));
        }
        (row.fim_err_median, row.fim_err_max) = median_max(&errs);
    }
    row.metric = metric.name().into();
    row.metric_us = time(&|p| metric.eval(map, p).unwrap_or(0.0));
    let mut errs = Vec::with_capacity(s.poses.len());
    for p in &s.poses {
        errs.push(rel(metric.eval(map, p)?, metric.eval(&exact, p)?));
    }
    (row.metric_err_median, row.metric_err_max) = median_max(&errs);
    Ok(())
}
