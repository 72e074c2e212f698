//! Arguments from Python: points, poses and the string options of the queries, each refused
//! with a `ValueError` that names the argument and the value.

use fif_core::{DistanceRange, LandmarkSelector, Point3, Pose, QueryAt, Vector3, ViewCone};
use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::{to_py, value_error};
use crate::poses::poses_from;

/// Contiguous `(N, 3)` float64 points.
pub fn points(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Point3>> {
    if a.shape()[1] != 3 {
        return Err(value_error(format!(
            "{what} must have shape (N, 3), got {:?}",
            a.shape()
        )));
    }
    let s = a
        .as_slice()
        .map_err(|e| value_error(format!("{what}: {e}")))?;
    Ok(s.chunks_exact(3)
        .map(|p| Point3::new(p[0], p[1], p[2]))
        .collect())
}

pub fn vec3(v: (f64, f64, f64)) -> [f64; 3] {
    [v.0, v.1, v.2]
}

/// What to do with a pose outside the field's box.
#[derive(Clone, Copy, PartialEq)]
pub enum Outside {
    Raise,
    Nan,
}

/// What a query gives at a pose where the metric is undefined (log det at det <= 0).
#[derive(Clone, Copy, PartialEq)]
pub enum Degenerate {
    /// numpy's value (`fif_core::metric::undefined_value`: -inf at det = 0, NaN below), NaN
    /// gradients.
    Value,
    /// Raise `ValueError` naming the pose.
    Raise,
}

/// How a query answers the poses where no number can be computed.
#[derive(Clone, Copy)]
pub struct Policy {
    pub outside: Outside,
    pub degenerate: Degenerate,
}

pub fn outside_mode(s: &str) -> PyResult<Outside> {
    match s {
        "raise" => Ok(Outside::Raise),
        "nan" => Ok(Outside::Nan),
        _ => Err(value_error(format!(
            "outside must be 'raise' or 'nan', got '{s}'"
        ))),
    }
}

fn degenerate_mode(s: &str) -> PyResult<Degenerate> {
    match s {
        "value" => Ok(Degenerate::Value),
        "raise" => Ok(Degenerate::Raise),
        _ => Err(value_error(format!(
            "degenerate must be 'value' or 'raise', got '{s}'"
        ))),
    }
}

pub fn policy(outside: &str, degenerate: &str) -> PyResult<Policy> {
    Ok(Policy {
        outside: outside_mode(outside)?,
        degenerate: degenerate_mode(degenerate)?,
    })
}

/// A field's query scheme (`"nearest"` or `"trilinear"`).
pub fn query_at(s: &str) -> PyResult<QueryAt> {
    match s {
        "nearest" => Ok(QueryAt::Nearest),
        "trilinear" => Ok(QueryAt::Trilinear),
        _ => Err(value_error(format!(
            "at must be 'nearest' or 'trilinear', got '{s}'"
        ))),
    }
}

/// The point cloud's only scheme: the exact pose.
pub fn direct_only(at: &str) -> PyResult<()> {
    if at == "direct" {
        Ok(())
    } else {
        Err(value_error(format!(
            "the point cloud is evaluated at the exact pose (at='direct'), not '{at}'"
        )))
    }
}

/// Poses from the flat contiguous float64 array the Python layer passes with its shape.
pub fn poses_arg(flat: &PyReadonlyArray1<'_, f64>, shape: &[usize]) -> PyResult<Vec<Pose>> {
    let s = flat
        .as_slice()
        .map_err(|e| value_error(format!("poses: {e}")))?;
    if shape.iter().product::<usize>() != s.len() {
        return Err(value_error(format!(
            "poses: shape {shape:?} does not match {} numbers",
            s.len()
        )));
    }
    poses_from(s, shape)
}

/// One pose `[tx, ty, tz, qw, qx, qy, qz]` (the single-pose fast path: the checks of a batch
/// row, no allocation unless it is refused).
pub fn pose7(r: &[f64; 7]) -> PyResult<Pose> {
    let t = [r[0], r[1], r[2]];
    fif_core::limits::check_position("pose", &Vector3::from(t)).map_err(to_py)?;
    Pose::from_quaternion(t, [r[3], r[4], r[5], r[6]])
        .map_err(|e| value_error(format!("pose: {e}")))
}

/// The position-only landmark predicate of a build.
pub fn selector(
    landmarks: usize,
    view_dirs: Option<Vec<Point3>>,
    view_cone_deg: f64,
    range: (f64, f64),
) -> PyResult<Box<dyn LandmarkSelector + Send>> {
    let dist = DistanceRange {
        min: range.0,
        max: range.1,
    };
    if !(range.0 >= 0.0 && range.1 >= range.0) {
        return Err(value_error(format!(
            "range ({}, {}): need 0 <= min <= max",
            range.0, range.1
        )));
    }
    let Some(d) = view_dirs else {
        return Ok(Box::new(dist));
    };
    if d.len() != landmarks {
        return Err(value_error(format!(
            "view_dirs has {} rows for {landmarks} landmarks",
            d.len()
        )));
    }
    if !(view_cone_deg > 0.0 && view_cone_deg <= 180.0) {
        return Err(value_error(format!(
            "view_cone_deg {view_cone_deg} must be in (0, 180]"
        )));
    }
    let directions: Vec<Vector3> = d.iter().map(|p| p.coords.normalize()).collect();
    if directions.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
        return Err(value_error("view_dirs has a zero or non-finite row"));
    }
    Ok(Box::new(fif_core::predicate::Both(
        dist,
        ViewCone {
            directions,
            max_angle: view_cone_deg.to_radians(),
        },
    )))
}
