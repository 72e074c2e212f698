//! One interface over every map that answers "what is the FIM at this pose" (eq. `vis_fim`): the
//! point cloud with the exact camera ([`crate::PointCloudMap`]), the separable approximation
//! summed directly over the landmarks ([`crate::direct_map::DirectMap`]), a built field
//! ([`crate::field::FieldQuery`]), and any of these sampled on a lattice
//! ([`crate::sampled::SampledAt`]); with the value types of their gradients.

use crate::error::Result;
use crate::pose::Pose;
use crate::{Matrix6, Vector3};

/// A metric value with its gradient with respect to position and rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricValue {
    /// The metric.
    pub value: f64,
    /// `d s / d t_wc`.
    pub dt_wc: Vector3,
    /// `d s / d theta` for `R_wc <- Exp(theta) R_wc`.
    pub dtheta: Vector3,
}

/// A FIM with its derivatives with respect to the position `t_wc` (plain) and the rotation
/// (left perturbation `R <- Exp(dtheta) R`), as in the crate conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FimWithGradient {
    /// The FIM.
    pub fim: Matrix6,
    /// `dI / dt_j`, j = x, y, z.
    pub dt_wc: [Matrix6; 3],
    /// `dI / dtheta_j`.
    pub dtheta: [Matrix6; 3],
}

/// A map that gives the (approximated) FIM of eq. `vis_fim` at a 6-DoF pose.
pub trait InformationMap {
    /// Whether the full FIM is available (false for trace fields, which only give the trace).
    fn provides_fim(&self) -> bool {
        true
    }
    /// The FIM at `pose`.
    fn fim(&self, pose: &Pose) -> Result<Matrix6>;
    /// The FIM and its analytic derivatives.
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient>;
    /// `Tr(I)` at `pose`.
    fn trace(&self, pose: &Pose) -> Result<f64> {
        Ok(self.fim(pose)?.trace())
    }
    /// `Tr(I)` and its derivatives.
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let g = self.fim_with_gradient(pose)?;
        Ok(MetricValue {
            value: g.fim.trace(),
            dt_wc: Vector3::from_fn(|j, _| g.dt_wc[j].trace()),
            dtheta: Vector3::from_fn(|j, _| g.dtheta[j].trace()),
        })
    }
}

impl<M: InformationMap + ?Sized> InformationMap for &M {
    fn provides_fim(&self) -> bool {
        (**self).provides_fim()
    }
    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        (**self).fim(pose)
    }
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        (**self).fim_with_gradient(pose)
    }
    fn trace(&self, pose: &Pose) -> Result<f64> {
        (**self).trace(pose)
    }
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        (**self).trace_with_gradient(pose)
    }
}

thread_local! {
    static QUERY_SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Runs `f` on a scratch slice of length `n` (contents unspecified: callers overwrite it), on the
/// stack when small, else a per-thread buffer reused across queries (no zeroing, no allocation).
#[inline(always)]
pub(crate) fn with_buffers<R>(n: usize, f: impl FnOnce(&mut [f64]) -> R) -> R {
    if n <= 32 {
        let mut buf = [0.0f64; 32];
        return f(&mut buf[..n]);
    }
    QUERY_SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut v) => {
            if v.len() < n {
                v.resize(n, 0.0);
            }
            f(&mut v[..n])
        }
        // Re-entered (a query inside a query): a fresh buffer.
        Err(_) => f(&mut vec![0.0; n]),
    })
}
