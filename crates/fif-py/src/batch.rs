//! Queries over any map, batch or single pose: the map is reached through a [`Source`] (a
//! field under its read lock, or the point cloud), batches run with the GIL released and stop
//! on Ctrl-C ([`interruptible`]), and every pose gets an answer
//! under the caller's [`Policy`] (a number, NaN, numpy's value of an undefined log, or an error
//! naming the pose).

use std::sync::atomic::{AtomicBool, Ordering};

use fif_core::{FifError, InformationMap, Metric, Pose};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::args::{Degenerate, Outside, Policy};
use crate::errors::{to_py, value_error};
use crate::interrupt::interruptible;

/// A map as a query reaches it.
pub trait Source: Sync {
    /// Runs `f` on the map, waiting for a field's update to finish (call it with the GIL
    /// released).
    fn run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> PyResult<R>;
    /// Runs `f` on the map if no update holds it now (`None` otherwise).
    fn try_run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> Option<PyResult<R>>;
}

/// Computes `k` numbers of one pose into `row`.
type RowFn<'a> = &'a (
        dyn Fn(&(dyn InformationMap + Sync), &Pose, &mut [f64]) -> fif_core::error::Result<()>
            + Sync
    );

/// Appends the answer of pose `i` of a batch (`None`: the one pose of a single-pose call) to `out` under `policy`: its numbers; NaN for an outside pose and
/// numpy's value of an undefined log det (then NaN for the rest of the row) where the policy
/// allows; otherwise an error naming the pose.
fn push_answer(
    out: &mut Vec<f64>,
    i: Option<usize>,
    r: fif_core::error::Result<Vec<f64>>,
    k: usize,
    policy: Policy,
) -> PyResult<()> {
    let who = || i.map_or_else(|| "pose".to_string(), |i| format!("poses row {i}"));
    match r {
        Ok(row) => out.extend(row),
        Err(FifError::OutsideField { .. }) if policy.outside == Outside::Nan => {
            out.extend(std::iter::repeat_n(f64::NAN, k));
        }
        Err(e @ FifError::OutsideField { .. }) => {
            return Err(value_error(format!(
                "{}: {e} (pass outside='nan' to get NaN rows instead)",
                who()
            )));
        }
        Err(e @ FifError::DegenerateFim { .. }) if policy.degenerate == Degenerate::Value => {
            out.push(fif_core::metric::undefined_value(&e).unwrap_or(f64::NAN));
            out.extend(std::iter::repeat_n(f64::NAN, k - 1));
        }
        Err(e @ FifError::DegenerateFim { .. }) => {
            return Err(value_error(format!(
                "{}: {e} (pass degenerate='value' to get -inf / NaN there instead)",
                who()
            )));
        }
        Err(e) => return Err(value_error(format!("{}: {e}", who()))),
    }
    Ok(())
}

fn row_of(
    m: &(dyn InformationMap + Sync),
    p: &Pose,
    k: usize,
    one: RowFn<'_>,
) -> fif_core::error::Result<Vec<f64>> {
    let mut row = vec![0.0; k];
    one(m, p, &mut row).map(|()| row)
}

/// `k` numbers per pose, in pose order: `fif_core::batch::map_poses` under one hold of the map
/// (so a batch sees a field before or after an update, never both) with the GIL released, in
/// parallel for large batches; a large batch runs [`interruptible`]: Ctrl-C skips the poses not
/// yet started and raises `KeyboardInterrupt`.
pub fn batch<S: Source>(
    py: Python<'_>,
    src: &S,
    poses: &[Pose],
    k: usize,
    policy: Policy,
    one: RowFn<'_>,
) -> PyResult<Vec<f64>> {
    // The results are allocated once, fallibly (a MemoryError, not an abort); the per-pose rows
    // live only for one chunk of poses at a time.
    let n = poses.len().checked_mul(k).ok_or_else(|| {
        to_py(FifError::OutOfMemory {
            what: "the batch's results".into(),
            bytes: usize::MAX,
        })
    })?;
    let cancel = AtomicBool::new(false);
    let work = |m: &(dyn InformationMap + Sync)| -> PyResult<Vec<f64>> {
        let mut out =
            fif_core::limits::try_with_capacity::<f64>("the batch's results", n).map_err(to_py)?;
        for (c, chunk) in poses.chunks(BATCH_CHUNK).enumerate() {
            let rows = fif_core::batch::map_poses(m, chunk, |m, p| {
                if cancel.load(Ordering::Relaxed) {
                    return Err(FifError::Cancelled {
                        what: "the batch".into(),
                    });
                }
                row_of(m, p, k, one)
            });
            for (i, r) in rows.into_iter().enumerate() {
                push_answer(&mut out, Some(c * BATCH_CHUNK + i), r, k, policy)?;
            }
        }
        Ok(out)
    };
    if poses.len() < fif_core::batch::PARALLEL_MIN_POSES {
        py.detach(|| src.run(work))?
    } else {
        interruptible(py, &cancel, || src.run(work))?
    }
}

/// Poses per chunk of a batch: the per-pose rows of one chunk at a time (at most 64 Ki poses,
/// 20 MB for FIMs) beside the results.
const BATCH_CHUNK: usize = 1 << 16;

/// `f` on the map: at once with the GIL held if no update holds the map, else after waiting for
/// it with the GIL released.
fn with_map<S: Source, R: Send>(
    py: Python<'_>,
    src: &S,
    f: impl Fn(&(dyn InformationMap + Sync)) -> R + Sync,
) -> PyResult<R> {
    match src.try_run(&f) {
        Some(r) => r,
        None => py.detach(|| src.run(&f)),
    }
}

/// One pose's `k` numbers, with the GIL held unless an update holds the map.
pub fn single<S: Source>(
    py: Python<'_>,
    src: &S,
    pose: &Pose,
    k: usize,
    policy: Policy,
    one: RowFn<'_>,
) -> PyResult<Vec<f64>> {
    let r = with_map(py, src, |m| row_of(m, pose, k, one))?;
    let mut out = Vec::with_capacity(k);
    push_answer(&mut out, None, r, k, policy)?;
    Ok(out)
}

/// Refuses the FIM of a trace-only map.
fn check_fim<S: Source>(py: Python<'_>, src: &S) -> PyResult<()> {
    if with_map(py, src, |m| m.provides_fim())? {
        Ok(())
    } else {
        Err(value_error(
            "this map stores trace factors only: use metric(poses, 'trace')",
        ))
    }
}

fn fim_row(
    m: &(dyn InformationMap + Sync),
    p: &Pose,
    row: &mut [f64],
) -> fif_core::error::Result<()> {
    let f = m.fim(p)?;
    for (k, v) in row.iter_mut().enumerate() {
        *v = f[(k / 6, k % 6)];
    }
    Ok(())
}

/// `(M, 6, 6)` FIMs.
pub fn fim_batch<'py, S: Source>(
    py: Python<'py>,
    src: &S,
    poses: &[Pose],
    outside: Outside,
) -> PyResult<Bound<'py, PyAny>> {
    check_fim(py, src)?;
    let policy = Policy {
        outside,
        degenerate: Degenerate::Raise,
    };
    let v = batch(py, src, poses, 36, policy, &fim_row)?;
    Ok(PyArray1::from_vec(py, v)
        .reshape([poses.len(), 6, 6])?
        .into_any())
}

/// The metric's value (`k = 1`) or value and gradient (`k = 7`: value, `dt_wc`, `dtheta`).
fn metric_row(
    metric: Metric,
    grad: bool,
) -> impl Fn(&(dyn InformationMap + Sync), &Pose, &mut [f64]) -> fif_core::error::Result<()> + Sync
{
    move |m, p, row| {
        if !grad {
            row[0] = metric.eval(m, p)?;
            return Ok(());
        }
        let g = metric.eval_with_gradient(m, p)?;
        row[0] = g.value;
        for j in 0..3 {
            row[1 + j] = g.dt_wc[j];
            row[4 + j] = g.dtheta[j];
        }
        Ok(())
    }
}

fn width(grad: bool) -> usize {
    if grad { 7 } else { 1 }
}

/// A metric at `poses`: `(M,)`, or with `grad` the tuple `(value (M,), dt_wc (M, 3), dtheta
/// (M, 3))`.
pub fn metric_batch<'py, S: Source>(
    py: Python<'py>,
    src: &S,
    poses: &[Pose],
    metric: &str,
    grad: bool,
    policy: Policy,
) -> PyResult<Bound<'py, PyAny>> {
    let metric: Metric = metric.parse().map_err(crate::errors::to_py)?;
    let n = poses.len();
    let v = batch(
        py,
        src,
        poses,
        width(grad),
        policy,
        &metric_row(metric, grad),
    )?;
    if !grad {
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    let pick = |cols: std::ops::Range<usize>| -> Vec<f64> {
        v.chunks_exact(7)
            .flat_map(|r| r[cols.clone()].to_vec())
            .collect()
    };
    let value = PyArray1::from_vec(py, pick(0..1));
    let dp = PyArray1::from_vec(py, pick(1..4)).reshape([n, 3])?;
    let dr = PyArray1::from_vec(py, pick(4..7)).reshape([n, 3])?;
    Ok(PyTuple::new(py, [value.into_any(), dp.into_any(), dr.into_any()])?.into_any())
}

/// A metric at one pose as plain Python floats: `value`, or with `grad` the tuple `(value,
/// (dx, dy, dz), (rx, ry, rz))`; no array is allocated.
pub fn metric_single<'py, S: Source>(
    py: Python<'py>,
    src: &S,
    pose: &Pose,
    metric: &str,
    grad: bool,
    policy: Policy,
) -> PyResult<Bound<'py, PyAny>> {
    let metric: Metric = metric.parse().map_err(crate::errors::to_py)?;
    let v = single(
        py,
        src,
        pose,
        width(grad),
        policy,
        &metric_row(metric, grad),
    )?;
    if !grad {
        return Ok(v[0].into_pyobject(py)?.into_any());
    }
    let dp = PyTuple::new(py, &v[1..4])?;
    let dr = PyTuple::new(py, &v[4..7])?;
    Ok((v[0], dp, dr).into_pyobject(py)?.into_any())
}
