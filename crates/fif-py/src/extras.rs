//! Sec. V-B helpers (the information threshold and potential) and the procedural warehouse for
//! examples (its boxes and the exact signed distance to them).

use fif_core::potential::InfoPotential;
use fif_core::threshold::information_threshold;
use fif_core::{AllLandmarks, DirectMap, Metric, ModelSpec, PinholeCamera, PointCloudMap};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::{to_py, value_error};
use crate::maps::Camera;

/// `eps_FIM` of Sec. V-B: the mean `metric` at the identity pose over `sets` random sets of `m`
/// landmarks in the field of view at depths `[d_min, d_max]` (seeded).
#[pyfunction]
#[pyo3(signature = (model, metric="det", m=10, d_min=1.0, d_max=3.0, sets=50, seed=0, camera=None, memory_budget=None))]
pub fn threshold(
    model: &str,
    metric: &str,
    m: usize,
    d_min: f64,
    d_max: f64,
    sets: usize,
    seed: u64,
    camera: Option<Camera>,
    memory_budget: Option<usize>,
) -> PyResult<f64> {
    let spec: ModelSpec = model.parse().map_err(to_py)?;
    let metric: Metric = metric.parse().map_err(to_py)?;
    if !(1..=100_000).contains(&m) || !(1..=1_000_000).contains(&sets) {
        return Err(value_error(format!(
            "m {m} must be in 1..=1e5 and sets {sets} in 1..=1e6"
        )));
    }
    if !(d_min > 0.0 && d_max >= d_min && d_max <= fif_core::limits::MAX_COORDINATE) {
        return Err(value_error(format!(
            "need 0 < d_min <= d_max <= 1e6 (got {d_min}, {d_max})"
        )));
    }
    // The sets are held together (`sets x m` landmarks of 24 bytes): refused before they are
    // drawn when they exceed the budget (`fif threshold`'s default, half of physical memory).
    fif_core::limits::check_bytes(
        &format!("sets {sets} x m {m} landmarks"),
        sets.saturating_mul(m),
        24,
        Some(memory_budget.unwrap_or_else(crate::budget::default_budget)),
    )
    .map_err(to_py)?;
    let camera = camera.map_or_else(PinholeCamera::default, |c| c.inner);
    let s = fif_sim::threshold_landmark_sets(m, d_min, d_max, camera.half_hfov(), sets, seed);
    let est = match spec.visibility(Some(&camera), None).map_err(to_py)? {
        None => information_threshold(&s, metric, |x| {
            PointCloudMap::new(x.to_vec(), camera, AllLandmarks, 1.0)
        }),
        Some(vis) => {
            let kind = spec
                .kind()
                .ok_or_else(|| value_error("a field model has a kind"))?;
            information_threshold(&s, metric, |x| {
                DirectMap::new(vis.clone(), kind, x.to_vec(), AllLandmarks, 1.0)
            })
        }
    }
    .map_err(to_py)?;
    Ok(est.epsilon)
}

/// Fits the GP visibility's hyperparameters for `samples` axes and a camera of half FoV
/// `hfov_deg` (the `fif fit-gp` twin, the same limits): the JSON text of a GP parameter file, for
/// `Field.build(..., gp_params=...)`. Seeded; the GIL is released during the fit.
#[pyfunction]
#[pyo3(signature = (samples, hfov_deg=45.0, landmarks=1000, seed=0, k_s=15.0))]
pub fn fit_gp(
    py: Python<'_>,
    samples: usize,
    hfov_deg: f64,
    landmarks: usize,
    seed: u64,
    k_s: f64,
) -> PyResult<String> {
    let config = fif_gp::FitConfig {
        n_samples: samples,
        n_landmarks: landmarks,
        seed,
        k_s,
        hfov_deg,
        ..Default::default()
    };
    let report = py
        .detach(|| fif_gp::fit(&config, None))
        .map_err(|e| value_error(e.to_string()))?;
    fif_gp::params_json(&report.params, "fit_gp").map_err(|e| value_error(e.to_string()))
}

/// The information potential of Sec. V-B at each metric value: `0` above `epsilon`,
/// `K (x - epsilon)^2` between 0 and epsilon (`K = 100 / epsilon^2`), linear below 0. With
/// `derivative`, `d cost / d x` instead.
#[pyfunction]
#[pyo3(signature = (values, epsilon, derivative=false))]
pub fn potential<'py>(
    py: Python<'py>,
    values: PyReadonlyArray1<'py, f64>,
    epsilon: f64,
    derivative: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = InfoPotential::new(epsilon).map_err(to_py)?;
    let v = values
        .as_slice()
        .map_err(|e| value_error(format!("values: {e}")))?;
    let out: Vec<f64> = v
        .iter()
        .map(|&x| {
            if derivative {
                p.derivative(x)
            } else {
                p.cost(x)
            }
        })
        .collect();
    Ok(PyArray1::from_vec(py, out))
}

/// A procedural scene of analytic boxes (the warehouse of Sec. VI-B, or the small room).
#[pyclass(module = "fif", frozen)]
pub struct Scene {
    inner: fif_scene::Scene,
}

#[pymethods]
impl Scene {
    /// The seeded procedural warehouse.
    #[staticmethod]
    #[pyo3(signature = (seed=0))]
    fn warehouse(seed: u64) -> Self {
        Self {
            inner: fif_scene::Scene::warehouse(seed),
        }
    }
    /// The small room.
    #[staticmethod]
    #[pyo3(signature = (seed=0))]
    fn room(seed: u64) -> Self {
        Self {
            inner: fif_scene::Scene::room(seed),
        }
    }
    /// `(B, 2, 3)` box corners `[min, max]`.
    fn boxes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = self.inner.boxes();
        let v: Vec<f64> = b
            .iter()
            .flat_map(|a| a.min.into_iter().chain(a.max))
            .collect();
        Ok(PyArray1::from_vec(py, v)
            .reshape([b.len(), 2, 3])?
            .into_any())
    }
    /// Exact signed distance (m) of each `(N, 3)` point to the scene's surfaces (negative inside
    /// a box).
    fn signed_distance<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v: Vec<f64> = crate::args::points(&points, "points")?
            .iter()
            .map(|p| {
                self.inner
                    .signed_distance(&fif_scene::Vec3::new(p.x, p.y, p.z))
            })
            .collect();
        Ok(PyArray1::from_vec(py, v))
    }
}
