//! # fif-gp: hyperparameters of the GP visibility model
//!
//! Fits the length scale `l` and variance `s2` of the squared-exponential kernel on unit vectors,
//! `k(a, b) = s2 exp(-|a - b|^2 / (2 l^2))`, used by the GP visibility approximation of Sec. IV
//! "GP Regression" (eq. `gp_vis_approx`) of Zhang & Scaramuzza, *Fisher Information Field*, by
//! maximising the GP log marginal likelihood (Rasmussen & Williams eq. 2.30, gradient eq. 5.9) of
//! the sigmoid visibility (eq. `sigmoid_vis_func`) at the golden-spiral sample axes, one fit per
//! random landmark, then the median over landmarks (the authors' protocol).
//!
//! - [`log_marginal_likelihood`]: value and analytic gradient w.r.t. `(log l, log s2)`.
//! - [`fit_one`]: one landmark's maximum-likelihood `(l, s2)` ([`LandmarkFit`]).
//! - [`fit`]: the whole protocol ([`FitConfig`] -> [`FitReport`] with a `GpParams`).
//! - [`write_params`]: the parameter file, written atomically.
//!
//! Numerics: Cholesky factorisations only (with the jitter policy of [`MAX_RELATIVE_JITTER`],
//! reported per fit), log-parameterised search, a bracketed 1-D search and a backtracking line
//! search that never accept a point outside the valid region. Deterministic: the same
//! configuration gives bit-identical results whatever the thread count.

mod error;
mod fit;
mod lml;
mod optim;

pub use error::{GpFitError, Result};
pub use fit::{
    FitConfig, FitOptions, FitReport, Fitter, LANDMARK_RADIUS, LandmarkFit, MAX_FIT_LANDMARKS,
    MAX_FIT_SAMPLES, VARIANCE_RANGE, fit, fit_one, fit_one_with, fit_with_options,
    landmark_bearings, params_json, quantile, sigmoid_targets, write_params,
};
pub use lml::{MAX_RELATIVE_JITTER, PIVOT_FLOOR_FACTOR, log_marginal_likelihood};
