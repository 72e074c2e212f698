//! Timed queries of one map: each query kind over each pose set, one call per pose (`single`)
//! and through `fif_core::batch` (`batched`: `fim_many` / `metric_many`, parallel from
//! `fif_core::batch::PARALLEL_MIN_POSES` poses).

use std::hint::black_box;
use std::time::Instant;

use fif_core::batch::{fim_many, metric_many};
use fif_core::{InformationMap, Metric, Pose};

use super::run::{Head, Row, Setup};

/// A query kind: the full FIM (eq. `general_info_query`) or a metric of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Query {
    /// The 6x6 FIM.
    Fim,
    /// A metric of the FIM (the trace of a trace field: eq. `fim_trace_separation`).
    Metric(Metric),
}

impl Query {
    /// The queries of an information field or the point cloud: FIM, det, trace.
    pub fn information() -> Vec<Query> {
        vec![
            Query::Fim,
            Query::Metric(Metric::Det),
            Query::Metric(Metric::Trace),
        ]
    }

    /// The only query of a trace field.
    pub fn trace_only() -> Vec<Query> {
        vec![Query::Metric(Metric::Trace)]
    }

    /// `fim`, `det`, `trace`.
    pub fn name(self) -> &'static str {
        match self {
            Query::Fim => "fim",
            Query::Metric(m) => m.name(),
        }
    }

    /// One call per pose: a number that depends on every answer.
    fn single(self, map: &(dyn InformationMap + Sync), poses: &[Pose]) -> f64 {
        let mut acc = 0.0;
        for p in poses {
            acc += match self {
                Query::Fim => map.fim(black_box(p)).map_or(0.0, |f| f[(0, 0)]),
                Query::Metric(m) => m.eval(map, black_box(p)).unwrap_or(0.0),
            };
        }
        acc
    }

    /// One batched call over the poses.
    fn batched(self, map: &(dyn InformationMap + Sync), poses: &[Pose]) -> f64 {
        match self {
            Query::Fim => fim_many(map, black_box(poses))
                .iter()
                .map(|f| f.as_ref().map_or(0.0, |f| f[(0, 0)]))
                .sum(),
            Query::Metric(m) => metric_many(map, m, black_box(poses))
                .iter()
                .map(|v| *v.as_ref().unwrap_or(&0.0))
                .sum(),
        }
    }
}

/// Median, p10, p90 (us per pose) of `reps` timed passes of `pass` over `poses`.
pub fn time_per_pose(poses: &[Pose], reps: usize, pass: impl Fn(&[Pose]) -> f64) -> [f64; 3] {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        black_box(pass(poses));
        t.push(start.elapsed().as_secs_f64() * 1e6 / poses.len().max(1) as f64);
    }
    let s = crate::sorted(&t);
    [0.5, 0.1, 0.9].map(|q| crate::quantile(&s, q))
}

/// The rows of every query kind in `queries` over both pose sets and both modes.
pub fn query_rows(
    map: &(dyn InformationMap + Sync),
    at: &str,
    queries: &[Query],
    head: &Head,
    s: &Setup,
) -> Vec<Row> {
    let mut rows = Vec::new();
    for q in queries {
        for (set, poses) in [("random", &s.random), ("trajectory", &s.trajectory)] {
            for mode in ["single", "batched"] {
                let t = time_per_pose(poses, s.reps(), |p| match mode {
                    "single" => q.single(map, p),
                    _ => s.batch_pool.install(|| q.batched(map, p)),
                });
                let mut row = head.row("query", q.name());
                row.at = at.into();
                row.poses = set.into();
                row.mode = mode.into();
                [row.median_us, row.p10_us, row.p90_us] = t;
                row.n = s.reps() as u64;
                row.pose_count = poses.len() as u64;
                if mode == "batched" {
                    row.threads = s.batch_pool.current_num_threads() as u64;
                }
                rows.push(row);
            }
        }
    }
    rows
}
