//! A built Fisher Information Field from Python. The field sits behind a read-write lock:
//! queries from any number of threads share it (with the GIL released), an update
//! (`add_landmarks`, `remove_landmarks`) waits for the running queries and holds the queries
//! that start meanwhile until it is done. It pickles and copies through the field file's bytes,
//! and a build stops on Ctrl-C.

use std::sync::RwLock;
use std::sync::atomic::AtomicBool;

use fif_core::field::BuildOptions;
use fif_core::io::AnyField;
use fif_core::{InformationMap, LandmarkSelector, Lattice, ModelSpec, Point3, QueryAt};
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use crate::args::{outside_mode, points, policy, pose7, poses_arg, query_at, selector, vec3};
use crate::batch::{Source, fim_batch, metric_batch, metric_single};
use crate::errors::{to_py, value_error};
use crate::interrupt::interruptible;
use crate::maps::Camera;

/// `(box_min, box_max, res, dims)` as Python tuples.
type LatticeBox = ((f64, f64, f64), (f64, f64, f64), f64, (usize, usize, usize));

/// A built Fisher Information Field (a dense box; f64 or f32 factors).
#[pyclass(module = "fif", frozen)]
pub struct Field {
    inner: RwLock<AnyField>,
}

/// A field reached under its read lock with a query scheme.
struct FieldAt<'a> {
    field: &'a Field,
    at: QueryAt,
}

fn poisoned() -> PyErr {
    value_error(
        "the field was left inconsistent by an update that failed part-way: load or build it again",
    )
}

fn on<R>(f: &AnyField, at: QueryAt, run: impl Fn(&(dyn InformationMap + Sync)) -> R) -> R {
    match f {
        AnyField::F64(f) => run(&f.at(at)),
        AnyField::F32(f) => run(&f.at(at)),
    }
}

impl Source for FieldAt<'_> {
    fn run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> PyResult<R> {
        let g = self.field.inner.read().map_err(|_| poisoned())?;
        Ok(on(&g, self.at, f))
    }
    fn try_run<R>(&self, f: impl Fn(&(dyn InformationMap + Sync)) -> R) -> Option<PyResult<R>> {
        match self.field.inner.try_read() {
            Ok(g) => Some(Ok(on(&g, self.at, f))),
            Err(std::sync::TryLockError::Poisoned(_)) => Some(Err(poisoned())),
            Err(std::sync::TryLockError::WouldBlock) => None,
        }
    }
}

impl Field {
    /// The field under its read lock; call with the GIL released (the lock may wait for an
    /// update).
    fn read(&self) -> PyResult<std::sync::RwLockReadGuard<'_, AnyField>> {
        self.inner.read().map_err(|_| poisoned())
    }
    /// `f` of the field, waiting for an update with the GIL released.
    fn peek<R: Send>(&self, py: Python<'_>, f: impl Fn(&AnyField) -> R + Sync) -> PyResult<R> {
        py.detach(|| self.read().map(|g| f(&g)))
    }
    fn lattice(&self, py: Python<'_>) -> PyResult<Lattice> {
        self.peek(py, |g| *g.lattice())
    }
    fn at(&self, at: &str) -> PyResult<FieldAt<'_>> {
        Ok(FieldAt {
            field: self,
            at: query_at(at)?,
        })
    }
    fn of(inner: AnyField) -> Self {
        Self {
            inner: RwLock::new(inner),
        }
    }
    /// Adds (`add`) or removes landmarks under the write lock, the GIL released.
    fn update(
        &self,
        py: Python<'_>,
        landmarks: &PyReadonlyArray2<'_, f64>,
        add: bool,
    ) -> PyResult<()> {
        let lm = points(landmarks, "landmarks")?;
        let sel = fif_core::AllLandmarks;
        py.detach(|| {
            let mut g = self.inner.write().map_err(|_| poisoned())?;
            match (&mut *g, add) {
                (AnyField::F64(f), true) => f.add_landmarks(&lm, &sel),
                (AnyField::F32(f), true) => f.add_landmarks(&lm, &sel),
                (AnyField::F64(f), false) => f.remove_landmarks(&lm, &sel),
                (AnyField::F32(f), false) => f.remove_landmarks(&lm, &sel),
            }
            .map_err(to_py)
        })
    }
}

/// The build itself: the field of `spec` over `lattice` from `lm` admitted by `sel`.
struct Build<'a> {
    vis: fif_core::VisibilityModel,
    kind: fif_core::FactorKind,
    lattice: Lattice,
    lm: &'a [Point3],
    sel: &'a (dyn LandmarkSelector + Send),
    f32: bool,
}

impl Build<'_> {
    fn run<'o>(self, opts: impl Fn() -> BuildOptions<'o>) -> fif_core::error::Result<AnyField> {
        if self.f32 {
            fif_core::Field::build(self.vis, self.kind, self.lattice, self.lm, self.sel, opts())
                .map(AnyField::F32)
        } else {
            fif_core::Field::build(self.vis, self.kind, self.lattice, self.lm, self.sel, opts())
                .map(AnyField::F64)
        }
    }
}

#[pymethods]
impl Field {
    /// Builds a field (see the `fif` package docs for the arguments).
    #[staticmethod]
    #[pyo3(signature = (landmarks, model, box_min, box_max, res, camera=None, gp_params=None, view_dirs=None, view_cone_deg=60.0, range=(0.0, f64::INFINITY), sigma=1.0, f32=false, threads=None, memory_budget=None, progress=false))]
    fn build(
        py: Python<'_>,
        landmarks: PyReadonlyArray2<'_, f64>,
        model: &str,
        box_min: (f64, f64, f64),
        box_max: (f64, f64, f64),
        res: f64,
        camera: Option<Camera>,
        gp_params: Option<&str>,
        view_dirs: Option<PyReadonlyArray2<'_, f64>>,
        view_cone_deg: f64,
        range: (f64, f64),
        sigma: f64,
        f32: bool,
        threads: Option<usize>,
        memory_budget: Option<usize>,
        progress: bool,
    ) -> PyResult<Self> {
        let spec: ModelSpec = model.parse().map_err(to_py)?;
        let camera = camera.map(|c| c.inner);
        let gp = match gp_params {
            Some(text) => Some(fif_core::GpParams::from_json(text, "gp_params").map_err(to_py)?),
            None => None,
        };
        let vis = spec
            .visibility(camera.as_ref(), gp.as_ref())
            .map_err(to_py)?
            .ok_or_else(|| value_error("model 'pc' has no field: use fif.PointCloud"))?;
        let kind = spec
            .kind()
            .ok_or_else(|| value_error("a field model has a kind"))?;
        let lattice = Lattice::new(vec3(box_min), vec3(box_max), res).map_err(to_py)?;
        let lm = points(&landmarks, "landmarks")?;
        let dirs = view_dirs.map(|d| points(&d, "view_dirs")).transpose()?;
        let sel = selector(lm.len(), dirs, view_cone_deg, range)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| value_error(format!("threads: {e}")))?;
        // Progress on stderr: lattice points done, now and then (from the worker threads).
        let report = |done: usize, total: usize| {
            eprint!("\rfif: building {done}/{total} lattice points");
            if done == total {
                eprintln!();
            }
        };
        let cancel = AtomicBool::new(false);
        let opts = || BuildOptions {
            sigma: Some(sigma),
            progress: progress.then_some(&report as &(dyn Fn(usize, usize) + Sync)),
            memory_budget,
            cancel: Some(&cancel),
            ..BuildOptions::default()
        };
        let build = Build {
            vis,
            kind,
            lattice,
            lm: &lm,
            sel: &*sel,
            f32,
        };
        let inner = interruptible(py, &cancel, || {
            pool.install(|| build.run(opts)).map_err(to_py)
        })?;
        Ok(Self::of(inner))
    }

    /// Loads a field file written by `fif build` or `Field.save` (fully validated).
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| AnyField::load(&path)).map_err(to_py)?;
        Ok(Self::of(inner))
    }

    /// Saves atomically (the same file format as the CLI).
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        py.detach(|| self.read()?.save(&path).map_err(to_py))
    }

    /// The field file's bytes (what `save` writes).
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let mut v = Vec::new();
        py.detach(|| {
            self.read()?
                .write_to(&mut v)
                .map_err(|e| value_error(e.to_string()))
        })?;
        Ok(PyBytes::new(py, &v))
    }

    /// A field from the bytes of a field file (validated as `load` validates a file).
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let inner = py
            .detach(|| AnyField::from_bytes(data, "<bytes>"))
            .map_err(to_py)?;
        Ok(Self::of(inner))
    }

    /// An independent copy (updating one leaves the other unchanged).
    fn copy(&self, py: Python<'_>) -> PyResult<Self> {
        let inner = py.detach(|| self.read().map(|g| g.clone()))?;
        Ok(Self::of(inner))
    }

    /// `(M, 6, 6)` FIMs at `poses`.
    #[pyo3(signature = (poses, shape, at="trilinear", outside="raise"))]
    fn _fim<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray1<'py, f64>,
        shape: Vec<usize>,
        at: &str,
        outside: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (src, o) = (self.at(at)?, outside_mode(outside)?);
        fim_batch(py, &src, &poses_arg(&poses, &shape)?, o)
    }

    /// A metric at `poses`; with `grad`, `(value, dt_wc, dtheta)`.
    #[pyo3(signature = (poses, shape, metric, grad=false, at="trilinear", outside="raise", degenerate="value"))]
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
        let (src, p) = (self.at(at)?, policy(outside, degenerate)?);
        metric_batch(py, &src, &poses_arg(&poses, &shape)?, metric, grad, p)
    }

    /// A metric at one pose `[tx, ty, tz, qw, qx, qy, qz]`, as floats (no arrays).
    #[pyo3(signature = (pose, metric="logdet", grad=false, at="trilinear", outside="raise", degenerate="value"))]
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
        let (src, p) = (self.at(at)?, policy(outside, degenerate)?);
        metric_single(py, &src, &pose7(&pose)?, metric, grad, p)
    }

    /// Whether each `(M, 3)` position lies in the field's box.
    fn covers<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let l = self.lattice(py)?;
        let pts = points(&positions, "positions")?;
        Ok(PyArray1::from_vec(
            py,
            pts.iter()
                .map(|p| l.check_inside(&p.coords).is_ok())
                .collect(),
        ))
    }

    /// Adds landmarks (all admitted; the factor is a sum over landmarks).
    fn add_landmarks(&self, py: Python<'_>, landmarks: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        self.update(py, &landmarks, true)
    }

    /// Removes landmarks that were added (all admitted).
    fn remove_landmarks(
        &self,
        py: Python<'_>,
        landmarks: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        self.update(py, &landmarks, false)
    }

    /// The model string.
    #[getter]
    fn model(&self, py: Python<'_>) -> PyResult<String> {
        self.peek(py, |f| {
            let name = fif_core::VisibilityApprox::name(f.model());
            if f.kind() == fif_core::FactorKind::Trace {
                name.replacen(':', "-trace:", 1)
            } else {
                name
            }
        })
    }
    /// Landmarks in the field: built with, plus added, minus removed.
    #[getter]
    fn landmarks(&self, py: Python<'_>) -> PyResult<i64> {
        self.peek(py, |f| f.provenance().net_landmarks)
    }
    /// The landmark predicate of the build, as the field file records it.
    #[getter]
    fn selector(&self, py: Python<'_>) -> PyResult<String> {
        self.peek(py, |f| f.provenance().selector.clone())
    }
    /// The bearing noise sigma.
    #[getter]
    fn sigma(&self, py: Python<'_>) -> PyResult<f64> {
        self.peek(py, |f| f.sigma())
    }
    /// Half the camera's horizontal FoV the visibility model stands for (degrees; `None` for a
    /// polynomial given by its coefficients).
    #[getter]
    fn half_fov_deg(&self, py: Python<'_>) -> PyResult<Option<f64>> {
        self.peek(py, |f| f.model().half_fov_deg())
    }
    /// `(box_min, box_max, res, dims)` of the lattice.
    #[getter]
    fn lattice_box(&self, py: Python<'_>) -> PyResult<LatticeBox> {
        let l = self.lattice(py)?;
        let t = |a: [f64; 3]| (a[0], a[1], a[2]);
        Ok((t(l.min), t(l.max), l.res, (l.dims[0], l.dims[1], l.dims[2])))
    }
    /// `f64` or `f32`.
    #[getter]
    fn precision(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.peek(py, AnyField::precision)
    }
    /// Bytes of factor storage.
    #[getter]
    fn nbytes(&self, py: Python<'_>) -> PyResult<usize> {
        self.peek(py, |f| f.factor_bytes())
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (a, b, r, d) = self.lattice_box(py)?;
        Ok(format!(
            "Field(model='{}', landmarks={}, box={a:?}..{b:?}, res={r}, dims={d:?}, {})",
            self.model(py)?,
            self.landmarks(py)?,
            self.precision(py)?
        ))
    }
}
