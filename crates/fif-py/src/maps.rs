//! The maps: a built field ([`Field`]) and the exact point cloud ([`PointCloud`]) behind the same
//! batch methods (`fim`, `metric`, `trace`), so a script can switch maps. Batch calls release the
//! GIL and run in parallel (rayon) over poses.

use fif_core::field::BuildOptions;
use fif_core::io::AnyField;
use fif_core::{
    DistanceRange, FifError, InformationMap, LandmarkSelector, Lattice, Metric, ModelSpec,
    PinholeCamera, Point3, PointCloudMap, Pose, QueryAt, Vector3, ViewCone,
};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;

use crate::errors::{to_py, value_error};
use crate::poses::poses_from;

/// A pinhole camera `{fx, fy, cx, cy, width, height}` (px), validated as the CLI's camera files.
#[pyclass(module = "fif", frozen, from_py_object)]
#[derive(Clone, Copy)]
pub struct Camera {
    pub(crate) inner: PinholeCamera,
}

#[pymethods]
impl Camera {
    #[new]
    #[pyo3(signature = (fx=320.0, fy=320.0, cx=320.0, cy=240.0, width=640.0, height=480.0))]
    fn new(fx: f64, fy: f64, cx: f64, cy: f64, width: f64, height: f64) -> PyResult<Self> {
        let inner = PinholeCamera {
            fx,
            fy,
            cx,
            cy,
            width,
            height,
        };
        inner.validate().map_err(to_py)?;
        Ok(Self { inner })
    }
    /// Half the horizontal field of view, `atan(cx / fx)` (rad).
    #[getter]
    fn half_hfov(&self) -> f64 {
        self.inner.half_hfov()
    }
    fn __repr__(&self) -> String {
        let c = self.inner;
        format!(
            "Camera(fx={}, fy={}, cx={}, cy={}, width={}, height={})",
            c.fx, c.fy, c.cx, c.cy, c.width, c.height
        )
    }
}

/// A map model as the CLI writes it: `pc`, `quad:<v_alpha>`, `gp:<N_s>`, `poly:<order>` and the
/// `-trace` variants.
#[pyclass(module = "fif", frozen, from_py_object)]
#[derive(Clone, Copy)]
pub struct Model {
    pub(crate) spec: ModelSpec,
}

#[pymethods]
impl Model {
    /// Parses a model string (every string `fif --model` takes).
    #[staticmethod]
    fn parse(s: &str) -> PyResult<Self> {
        Ok(Self {
            spec: s.parse().map_err(to_py)?,
        })
    }
    /// Whether it stores trace factors only.
    #[getter]
    fn is_trace(&self) -> bool {
        self.spec.kind() == Some(fif_core::FactorKind::Trace)
    }
    fn __str__(&self) -> String {
        self.spec.to_string()
    }
    fn __repr__(&self) -> String {
        format!("Model.parse('{}')", self.spec)
    }
}

/// Contiguous `(N, 3)` float64 points.
fn points(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Point3>> {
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

fn vec3(v: (f64, f64, f64)) -> [f64; 3] {
    [v.0, v.1, v.2]
}

/// What to do with a pose outside the field's box.
#[derive(Clone, Copy, PartialEq)]
enum Outside {
    Raise,
    Nan,
}

/// What a batch gives at a pose where the metric is undefined (log det at det <= 0).
#[derive(Clone, Copy, PartialEq)]
enum Degenerate {
    /// numpy's value (`fif_core::metric::undefined_value`: -inf at det = 0, NaN below), NaN
    /// gradients.
    Value,
    /// Raise `ValueError` naming the pose.
    Raise,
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

fn outside_mode(s: &str) -> PyResult<Outside> {
    match s {
        "raise" => Ok(Outside::Raise),
        "nan" => Ok(Outside::Nan),
        _ => Err(value_error(format!(
            "outside must be 'raise' or 'nan', got '{s}'"
        ))),
    }
}

fn policy(outside: &str, degenerate: &str) -> PyResult<Policy> {
    Ok(Policy {
        outside: outside_mode(outside)?,
        degenerate: degenerate_mode(degenerate)?,
    })
}

fn query_at(s: &str) -> PyResult<QueryAt> {
    match s {
        "nearest" => Ok(QueryAt::Nearest),
        "trilinear" => Ok(QueryAt::Trilinear),
        _ => Err(value_error(format!(
            "at must be 'nearest' or 'trilinear', got '{s}'"
        ))),
    }
}

/// How a batch answers the poses where no number can be computed.
#[derive(Clone, Copy)]
struct Policy {
    outside: Outside,
    degenerate: Degenerate,
}

/// Per-pose results of a batch: `k` numbers per pose; NaN for outside poses, and numpy's value
/// for degenerate ones (then NaN for the rest of the row), where the policy allows. The poses go
/// through `fif_core::batch::map_poses` (in parallel for large batches), with the GIL released.
fn batch<M: InformationMap + Sync + ?Sized>(
    py: Python<'_>,
    map: &M,
    poses: &[Pose],
    k: usize,
    policy: Policy,
    one: impl Fn(&M, &Pose, &mut [f64]) -> fif_core::error::Result<()> + Sync,
) -> PyResult<Vec<f64>> {
    let Policy {
        outside,
        degenerate,
    } = policy;
    let rows = py.detach(|| {
        fif_core::batch::map_poses(map, poses, |m, p| {
            let mut row = vec![0.0; k];
            one(m, p, &mut row).map(|()| row)
        })
    });
    let mut out = Vec::with_capacity(poses.len() * k);
    for (i, r) in rows.into_iter().enumerate() {
        match r {
            Ok(row) => out.extend(row),
            Err(FifError::OutsideField { .. }) if outside == Outside::Nan => {
                out.extend(std::iter::repeat_n(f64::NAN, k));
            }
            Err(e @ FifError::OutsideField { .. }) => {
                return Err(value_error(format!(
                    "poses row {i}: {e} (pass outside='nan' to get NaN rows instead)"
                )));
            }
            Err(e @ FifError::DegenerateFim { .. }) if degenerate == Degenerate::Value => {
                out.push(fif_core::metric::undefined_value(&e).unwrap_or(f64::NAN));
                out.extend(std::iter::repeat_n(f64::NAN, k - 1));
            }
            Err(e @ FifError::DegenerateFim { .. }) => {
                return Err(value_error(format!(
                    "poses row {i}: {e} (pass degenerate='value' to get -inf / NaN there instead)"
                )));
            }
            Err(e) => return Err(value_error(format!("poses row {i}: {e}"))),
        }
    }
    Ok(out)
}

/// The shared batch methods over any map.
fn fim_batch<'py, M: InformationMap + Sync + ?Sized>(
    py: Python<'py>,
    map: &M,
    poses: &[Pose],
    outside: Outside,
) -> PyResult<Bound<'py, PyAny>> {
    let policy = Policy {
        outside,
        degenerate: Degenerate::Raise,
    };
    if !map.provides_fim() {
        return Err(value_error(
            "this map stores trace factors only: use metric(poses, 'trace')",
        ));
    }
    let v = batch(py, map, poses, 36, policy, |m, p, row| {
        let f = m.fim(p)?;
        for k in 0..36 {
            row[k] = f[(k / 6, k % 6)];
        }
        Ok(())
    })?;
    Ok(PyArray1::from_vec(py, v)
        .reshape([poses.len(), 6, 6])?
        .into_any())
}

fn metric_batch<'py, M: InformationMap + Sync + ?Sized>(
    py: Python<'py>,
    map: &M,
    poses: &[Pose],
    metric: &str,
    grad: bool,
    policy: Policy,
) -> PyResult<Bound<'py, PyAny>> {
    let metric: Metric = metric.parse().map_err(to_py)?;
    let n = poses.len();
    if !grad {
        let v = batch(py, map, poses, 1, policy, |m, p, row| {
            row[0] = metric.eval(m, p)?;
            Ok(())
        })?;
        return Ok(PyArray1::from_vec(py, v).into_any());
    }
    let v = batch(py, map, poses, 7, policy, |m, p, row| {
        let g = metric.eval_with_gradient(m, p)?;
        row[0] = g.value;
        for j in 0..3 {
            row[1 + j] = g.dt_wc[j];
            row[4 + j] = g.dtheta[j];
        }
        Ok(())
    })?;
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

/// Poses from the flat contiguous float64 array the Python layer passes with its shape.
fn poses_arg(flat: &PyReadonlyArray1<'_, f64>, shape: &[usize]) -> PyResult<Vec<Pose>> {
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

/// `(box_min, box_max, res, dims)` as Python tuples.
type LatticeBox = ((f64, f64, f64), (f64, f64, f64), f64, (usize, usize, usize));

/// A built Fisher Information Field (a dense box; f64 or f32 factors).
#[pyclass(module = "fif")]
pub struct Field {
    inner: AnyField,
}

/// The position-only landmark predicate of a build.
fn selector(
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
    match view_dirs {
        None => Ok(Box::new(dist)),
        Some(d) => {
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
    }
}

impl Field {
    fn lattice(&self) -> Lattice {
        match &self.inner {
            AnyField::F64(f) => *f.lattice(),
            AnyField::F32(f) => *f.lattice(),
        }
    }
}

macro_rules! with_query {
    ($self:expr, $at:expr, |$q:ident| $body:expr) => {
        match &$self.inner {
            AnyField::F64(f) => {
                let $q = f.at($at);
                $body
            }
            AnyField::F32(f) => {
                let $q = f.at($at);
                $body
            }
        }
    };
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
        let opts = || BuildOptions {
            sigma: Some(sigma),
            progress: progress.then_some(&report as &(dyn Fn(usize, usize) + Sync)),
            memory_budget,
            ..BuildOptions::default()
        };
        let inner = py
            .detach(|| {
                pool.install(|| {
                    if f32 {
                        fif_core::Field::build(vis, kind, lattice, &lm, &*sel, opts())
                            .map(AnyField::F32)
                    } else {
                        fif_core::Field::build(vis, kind, lattice, &lm, &*sel, opts())
                            .map(AnyField::F64)
                    }
                })
            })
            .map_err(to_py)?;
        Ok(Self { inner })
    }

    /// Loads a field file written by `fif build` or `Field.save` (fully validated).
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| AnyField::load(&path)).map_err(to_py)?;
        Ok(Self { inner })
    }

    /// Saves atomically (the same file format as the CLI).
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        py.detach(|| self.inner.save(&path)).map_err(to_py)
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
        let (p, at, o) = (
            poses_arg(&poses, &shape)?,
            query_at(at)?,
            outside_mode(outside)?,
        );
        with_query!(self, at, |q| fim_batch(py, &q, &p, o))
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
        let (p, at, o) = (
            poses_arg(&poses, &shape)?,
            query_at(at)?,
            policy(outside, degenerate)?,
        );
        with_query!(self, at, |q| metric_batch(py, &q, &p, metric, grad, o))
    }

    /// Whether each `(M, 3)` position lies in the field's box.
    fn covers<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let l = self.lattice();
        let pts = points(&positions, "positions")?;
        Ok(PyArray1::from_vec(
            py,
            pts.iter()
                .map(|p| l.check_inside(&p.coords).is_ok())
                .collect(),
        ))
    }

    /// Adds landmarks (all admitted; the factor is a sum over landmarks).
    fn add_landmarks(
        &mut self,
        py: Python<'_>,
        landmarks: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let lm = points(&landmarks, "landmarks")?;
        let sel = fif_core::AllLandmarks;
        py.detach(|| match &mut self.inner {
            AnyField::F64(f) => f.add_landmarks(&lm, &sel),
            AnyField::F32(f) => f.add_landmarks(&lm, &sel),
        })
        .map_err(to_py)
    }

    /// Removes landmarks that were added (all admitted).
    fn remove_landmarks(
        &mut self,
        py: Python<'_>,
        landmarks: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let lm = points(&landmarks, "landmarks")?;
        let sel = fif_core::AllLandmarks;
        py.detach(|| match &mut self.inner {
            AnyField::F64(f) => f.remove_landmarks(&lm, &sel),
            AnyField::F32(f) => f.remove_landmarks(&lm, &sel),
        })
        .map_err(to_py)
    }

    /// The model string.
    #[getter]
    fn model(&self) -> String {
        let (name, kind) = match &self.inner {
            AnyField::F64(f) => (fif_core::VisibilityApprox::name(f.model()), f.kind()),
            AnyField::F32(f) => (fif_core::VisibilityApprox::name(f.model()), f.kind()),
        };
        if kind == fif_core::FactorKind::Trace {
            name.replacen(':', "-trace:", 1)
        } else {
            name
        }
    }
    /// `(box_min, box_max, res, dims)` of the lattice.
    #[getter]
    fn lattice_box(&self) -> LatticeBox {
        let l = self.lattice();
        let t = |a: [f64; 3]| (a[0], a[1], a[2]);
        (t(l.min), t(l.max), l.res, (l.dims[0], l.dims[1], l.dims[2]))
    }
    /// `f64` or `f32`.
    #[getter]
    fn precision(&self) -> &'static str {
        match &self.inner {
            AnyField::F64(_) => "f64",
            AnyField::F32(_) => "f32",
        }
    }
    /// Bytes of factor storage.
    #[getter]
    fn nbytes(&self) -> usize {
        match &self.inner {
            AnyField::F64(f) => f.factor_bytes(),
            AnyField::F32(f) => f.factor_bytes(),
        }
    }
    fn __repr__(&self) -> String {
        let (a, b, r, d) = self.lattice_box();
        format!(
            "Field(model='{}', box={a:?}..{b:?}, res={r}, dims={d:?}, {})",
            self.model(),
            self.precision()
        )
    }
}

/// The exact point cloud with the pinhole camera (the reference map).
#[pyclass(module = "fif")]
pub struct PointCloud {
    inner: PointCloudMap<Box<dyn LandmarkSelector + Send>>,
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
        fim_batch(
            py,
            &self.inner,
            &poses_arg(&poses, &shape)?,
            outside_mode(outside)?,
        )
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
        metric_batch(
            py,
            &self.inner,
            &poses_arg(&poses, &shape)?,
            metric,
            grad,
            policy(outside, degenerate)?,
        )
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

fn direct_only(at: &str) -> PyResult<()> {
    if at == "direct" {
        Ok(())
    } else {
        Err(value_error(format!(
            "the point cloud is evaluated at the exact pose (at='direct'), not '{at}'"
        )))
    }
}
