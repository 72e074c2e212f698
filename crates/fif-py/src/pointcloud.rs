//! The exact point cloud from Python: every landmark through the pinhole camera, behind the
//! same queries as a field.

use fif_core::{InformationMap, LandmarkSelector, PinholeCamera, PointCloudMap};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::args::{direct_only, outside_mode, points, policy, pose7, poses_arg, selector};
use crate::batch::{Source, fim_batch, metric_batch, metric_single};
use crate::errors::to_py;
use crate::maps::Camera;

type Cloud = PointCloudMap<Box<dyn LandmarkSelector + Send>>;

/// The exact point cloud with the pinhole camera (the reference map). Immutable, so queries
/// from any thread share it.
#[pyclass(module = "fif", frozen)]
pub struct PointCloud {
    inner: Cloud,
}

impl Source for Cloud {
    fn run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> PyResult<R> {
        Ok(f(self))
    }
    fn try_run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> Option<PyResult<R>> {
        Some(Ok(f(self)))
    }
}

#[pymethods]
impl PointCloud {
    #[new]
    #[pyo3(signature = (landmarks, camera=None, range=(0.0, f64::INFINITY), sigma=1.0))]
    fn new(
        landmarks: PyReadonlyArray2<'_, f64>,
        camera: Option<Camera>,
        range: (f64, f64),
        sigma: f64,
    ) -> PyResult<Self> {
        let lm = points(&landmarks, "landmarks")?;
        let camera = camera.map_or_else(PinholeCamera::default, |c| c.inner);
        let sel = selector(lm.len(), None, 60.0, range)?;
        Ok(Self {
            inner: PointCloudMap::new(lm, camera, sel, sigma).map_err(to_py)?,
        })
    }

    #[pyo3(signature = (poses, shape, at="direct", outside="raise"))]
    fn _fim<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray1<'py, f64>,
        shape: Vec<usize>,
        at: &str,
        outside: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        direct_only(at)?;
        let o = outside_mode(outside)?;
        fim_batch(py, &self.inner, &poses_arg(&poses, &shape)?, o)
    }

    #[pyo3(signature = (poses, shape, metric, grad=false, at="direct", outside="raise", degenerate="value"))]
    fn _metric<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray1<'py, f64>,
        shape: Vec<usize>,
        metric: &str,
        grad: bool,
        at: &str,
        outside: &str,
        degenerate: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        direct_only(at)?;
        let p = policy(outside, degenerate)?;
        metric_batch(
            py,
            &self.inner,
            &poses_arg(&poses, &shape)?,
            metric,
            grad,
            p,
        )
    }

    /// A metric at one pose `[tx, ty, tz, qw, qx, qy, qz]`, as floats (no arrays).
    #[pyo3(signature = (pose, metric="logdet", grad=false, at="direct", outside="raise", degenerate="value"))]
    fn metric_at<'py>(
        &self,
        py: Python<'py>,
        pose: [f64; 7],
        metric: &str,
        grad: bool,
        at: &str,
        outside: &str,
        degenerate: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        direct_only(at)?;
        let p = policy(outside, degenerate)?;
        metric_single(py, &self.inner, &pose7(&pose)?, metric, grad, p)
    }

    /// Landmarks visible from each pose (the exact camera).
    fn _visible_count<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray1<'py, f64>,
        shape: Vec<usize>,
    ) -> PyResult<Bound<'py, PyArray1<u64>>> {
        let p = poses_arg(&poses, &shape)?;
        let v: Vec<u64> = py.detach(|| {
            p.par_iter()
                .map(|q| self.inner.visible_count(q) as u64)
                .collect()
        });
        Ok(PyArray1::from_vec(py, v))
    }
}
