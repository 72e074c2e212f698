//! `fif._fif`: the Rust side of the `fif` Python package (pyo3 + rust-numpy). The Python layer in
//! `python/fif/__init__.py` normalises arguments (float64, contiguous, shapes) and documents the
//! API; this module does the work, releasing the GIL and running batches in parallel.

mod args;
mod batch;
mod budget;
mod errors;
mod extras;
mod field;
mod interrupt;
mod maps;
mod pointcloud;
mod poses;

use pyo3::prelude::*;

#[pymodule]
fn _fif(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<maps::Camera>()?;
    m.add_class::<maps::Model>()?;
    m.add_class::<field::Field>()?;
    m.add_class::<pointcloud::PointCloud>()?;
    m.add_class::<extras::Scene>()?;
    m.add_function(wrap_pyfunction!(extras::threshold, m)?)?;
    m.add_function(wrap_pyfunction!(extras::potential, m)?)?;
    m.add_function(wrap_pyfunction!(extras::fit_gp, m)?)?;
    m.add(
        "FieldFileError",
        m.py().get_type::<errors::FieldFileError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
