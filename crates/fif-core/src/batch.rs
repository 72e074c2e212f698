//! Queries of many poses at once (planners query poses along a path): the same answers as one
//! call per pose, in parallel (rayon) when the batch is large enough to pay for the hand-off.

use rayon::prelude::*;

use crate::Matrix6;
use crate::error::Result;
use crate::information_map::{InformationMap, MetricValue};
use crate::metric::Metric;
use crate::pose::Pose;

/// Batches of at least this many poses run in parallel; smaller ones on the calling thread.
pub const PARALLEL_MIN_POSES: usize = 256;

/// `one(map, pose)` for every pose, in pose order: on the calling thread below
/// [`PARALLEL_MIN_POSES`], in parallel from it. The building block of the batched queries (and of
/// bindings that need their own per-pose output).
pub fn map_poses<T: Send, M: InformationMap + Sync + ?Sized>(
    map: &M,
    poses: &[Pose],
    one: impl Fn(&M, &Pose) -> Result<T> + Sync,
) -> Vec<Result<T>> {
    if poses.len() < PARALLEL_MIN_POSES {
        poses.iter().map(|p| one(map, p)).collect()
    } else {
        poses.par_iter().map(|p| one(map, p)).collect()
    }
}

/// The FIM at every pose (eq. `vis_fim`), in pose order.
pub fn fim_many<M: InformationMap + Sync + ?Sized>(
    map: &M,
    poses: &[Pose],
) -> Vec<Result<Matrix6>> {
    map_poses(map, poses, |m, p| m.fim(p))
}

/// `metric` at every pose, in pose order.
pub fn metric_many<M: InformationMap + Sync + ?Sized>(
    map: &M,
    metric: Metric,
    poses: &[Pose],
) -> Vec<Result<f64>> {
    map_poses(map, poses, |m, p| metric.eval(m, p))
}

/// `metric` and its gradient at every pose, in pose order.
pub fn metric_many_with_gradient<M: InformationMap + Sync + ?Sized>(
    map: &M,
    metric: Metric,
    poses: &[Pose],
) -> Vec<Result<MetricValue>> {
    map_poses(map, poses, |m, p| metric.eval_with_gradient(m, p))
}
