//! The small value types of the package: the pinhole [`Camera`] and the map [`Model`] (both
//! pickle and copy as values).

use fif_core::{ModelSpec, PinholeCamera};
use pyo3::prelude::*;

use crate::errors::to_py;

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
    /// Pickles as `Camera(fx, fy, cx, cy, width, height)`.
    fn __getnewargs__(&self) -> (f64, f64, f64, f64, f64, f64) {
        let c = self.inner;
        (c.fx, c.fy, c.cx, c.cy, c.width, c.height)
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
    /// `Model(s)` is `Model.parse(s)`.
    #[new]
    fn new(s: &str) -> PyResult<Self> {
        Self::parse(s)
    }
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
    /// Pickles as `Model(str(model))`.
    fn __getnewargs__(&self) -> (String,) {
        (self.spec.to_string(),)
    }
}
