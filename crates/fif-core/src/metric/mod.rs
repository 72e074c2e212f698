//! Information metrics `s(.)` of eq. `cost_info` and their analytic gradients, for any
//! [`InformationMap`].
//!
//! With `dI` the derivative of the FIM along one coordinate (see [`FimWithGradient`]):
//! `d det = tr(adj(I) dI)` ([`det`]), `d log det = tr(I^{-1} dI)`, `d lambda_min = v^T dI v` for
//! the unit eigenvector `v` of a simple smallest eigenvalue ([`mineig`]), `d Tr = Tr(dI)`
//! ([`trace`]).

pub mod det;
pub mod mineig;
pub mod trace;

use std::fmt;
use std::str::FromStr;

use crate::error::{FifError, Result};
pub use crate::information_map::MetricValue;
use crate::information_map::{FimWithGradient, InformationMap};
use crate::pose::Pose;
use crate::{Matrix6, Vector3};

/// An information metric.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// The raw determinant (D-optimality).
    Det,
    /// `ln det`; an error when `det <= 0`.
    LogDet,
    /// The signed smallest eigenvalue (E-optimality).
    MinEig,
    /// The trace (T-optimality); the only metric of a trace field.
    Trace,
}

impl Metric {
    /// All metrics.
    pub const ALL: [Metric; 4] = [Metric::Det, Metric::LogDet, Metric::MinEig, Metric::Trace];

    /// The metric of a full FIM.
    pub fn of(self, fim: &Matrix6) -> Result<f64> {
        match self {
            Metric::Det => Ok(det::det(fim)),
            Metric::LogDet => det::log_det(fim),
            Metric::MinEig => Ok(mineig::min_eig(fim)),
            Metric::Trace => Ok(fim.trace()),
        }
    }

    /// The metric and its gradient from a FIM with derivatives.
    pub fn with_gradient(self, g: &FimWithGradient) -> Result<MetricValue> {
        let (value, dir) = match self {
            Metric::Det => (det::det(&g.fim), det::adjugate(&g.fim)),
            Metric::LogDet => (det::log_det(&g.fim)?, det::inverse_for_log_det(&g.fim)?),
            Metric::MinEig => {
                let (l, v) = mineig::min_eigenpair(&g.fim);
                (l, v * v.transpose())
            }
            Metric::Trace => (g.fim.trace(), Matrix6::identity()),
        };
        // d s = <dir, dI> (Frobenius), dir symmetric.
        let inner = |m: &Matrix6| dir.component_mul(m).sum();
        Ok(MetricValue {
            value,
            dt_wc: Vector3::from_fn(|j, _| inner(&g.dt_wc[j])),
            dtheta: Vector3::from_fn(|j, _| inner(&g.dtheta[j])),
        })
    }

    /// Evaluates the metric on `map` at `pose` (the trace through the map's own trace path, so
    /// trace fields work).
    pub fn eval<M: InformationMap + ?Sized>(self, map: &M, pose: &Pose) -> Result<f64> {
        match self {
            Metric::Trace => map.trace(pose),
            m => m.of(&map.fim(pose)?),
        }
    }

    /// The metric and its analytic gradient on `map` at `pose`.
    pub fn eval_with_gradient<M: InformationMap + ?Sized>(
        self,
        map: &M,
        pose: &Pose,
    ) -> Result<MetricValue> {
        match self {
            Metric::Trace => map.trace_with_gradient(pose),
            m => m.with_gradient(&map.fim_with_gradient(pose)?),
        }
    }

    /// The CLI / table name: `det`, `logdet`, `mineig`, `trace`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Det => "det",
            Metric::LogDet => "logdet",
            Metric::MinEig => "mineig",
            Metric::Trace => "trace",
        }
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Metric {
    type Err = FifError;
    fn from_str(s: &str) -> Result<Self> {
        Metric::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| FifError::InvalidParameter {
                what: "metric".into(),
                value: s.into(),
                why: "expected det, logdet, mineig or trace".into(),
            })
    }
}

/// The value a metric takes where eq. `fim_opt` leaves it undefined, as numpy's `log` gives it:
/// `log det` at `det = 0` is `-inf`, below 0 (or NaN) it is NaN. A batch front end answers a
/// degenerate pose with this value instead of failing the whole batch; `None` for any other
/// error (it is not a value).
pub fn undefined_value(e: &FifError) -> Option<f64> {
    match e {
        FifError::DegenerateFim { det, .. } => Some(det.ln()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_undefined_log_det_is_minus_infinity_at_zero_and_nan_below_as_numpy_gives_it() {
        let zero = Metric::LogDet.of(&Matrix6::zeros()).unwrap_err();
        assert_eq!(undefined_value(&zero), Some(f64::NEG_INFINITY));
        let mut negative = Matrix6::identity();
        negative[(0, 0)] = -1.0;
        let e = Metric::LogDet.of(&negative).unwrap_err();
        assert!(undefined_value(&e).unwrap().is_nan());
        assert_eq!(undefined_value(&FifError::EmptyLandmarks), None);
        // Defined where det > 0.
        assert_eq!(
            Metric::LogDet.of(&(Matrix6::identity() * 2.0)).unwrap(),
            6.0 * 2f64.ln()
        );
    }
}
