//! One interface over every map that answers "what is the FIM at this pose": the point cloud with
//! the exact camera ([`crate::PointCloudMap`]), the separable approximation summed directly over
//! the landmarks ([`DirectMap`]), a built field ([`crate::field::FieldQuery`]), and any of these
//! sampled on a lattice ([`SampledAt`]).

use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::field::rotational_theta_jacobian_pub as rotational_theta_jacobian;
use crate::field::{Lattice, QueryAt};
use crate::fim::{landmark_fim_packed, landmark_fim_position_jacobian};
use crate::metric::MetricValue;
use crate::pose::Pose;
use crate::predicate::{AllLandmarks, LandmarkSelector};
use crate::sym6::{SYM6_LEN, Sym6, axpy, trace, unpack};
use crate::visibility::{VisibilityApprox, VisibilityModel};
use crate::{Matrix6, Point3, Vector3};

/// A FIM with its derivatives with respect to the position `t_wc` (plain) and the rotation
/// (left perturbation `R <- Exp(dtheta) R`), as in the crate conventions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FimWithGradient {
    /// The FIM.
    pub fim: Matrix6,
    /// `dI / dt_j`, j = x, y, z.
    pub d_position: [Matrix6; 3],
    /// `dI / dtheta_j`.
    pub d_rotation: [Matrix6; 3],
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
            d_position: Vector3::from_fn(|j, _| g.d_position[j].trace()),
            d_rotation: Vector3::from_fn(|j, _| g.d_rotation[j].trace()),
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

/// The separable approximation summed over the landmarks at the exact pose position, no grid:
/// `I ~ sum_i v_r(z)^T v_p(u_i) I_i` (eq. `fim_separation` evaluated directly). A field queried
/// at one of its lattice points equals this map there, to round-off.
#[derive(Debug, Clone)]
pub struct DirectMap<P: LandmarkSelector = AllLandmarks> {
    /// The visibility model.
    pub model: VisibilityModel,
    /// Information (full FIM) or trace only.
    pub kind: FactorKind,
    /// The landmarks.
    pub landmarks: Vec<Point3>,
    /// The position-only predicate.
    pub selector: P,
    /// Bearing noise sigma.
    pub sigma: f64,
}

impl<P: LandmarkSelector> DirectMap<P> {
    /// A direct map; errors on an empty or out-of-range landmark set
    /// ([`crate::limits::check_landmarks`]) or a sigma out of range.
    pub fn new(
        model: VisibilityModel,
        kind: FactorKind,
        landmarks: Vec<Point3>,
        selector: P,
        sigma: f64,
    ) -> Result<Self> {
        crate::limits::check_landmarks(&landmarks)?;
        crate::limits::check_sigma(sigma)?;
        Ok(Self {
            model,
            kind,
            landmarks,
            selector,
            sigma,
        })
    }

    /// `beta = A v_r(z)`, so that the visibility of a landmark is `beta . s(u)`.
    fn dual_weights(&self, z: &Vector3) -> Vec<f64> {
        let mut beta = vec![0.0; self.model.len()];
        self.model.rotational(z, &mut beta);
        self.model.apply_positional_map(&mut beta, 1);
        beta
    }

    /// Sum of `v_i I_i` (packed) over admitted landmarks.
    fn packed(&self, pose: &Pose) -> Sym6 {
        let t = pose.translation;
        let beta = self.dual_weights(&pose.optical_axis());
        let inv_s2 = 1.0 / (self.sigma * self.sigma);
        let mut s = vec![0.0; beta.len()];
        let mut acc = [0.0; SYM6_LEN];
        for (i, p) in self.landmarks.iter().enumerate() {
            if !self.selector.admits(&t, i, p) {
                continue;
            }
            let d = p.coords - t;
            if !crate::limits::far_enough(d.norm_squared()) {
                continue;
            }
            let n = d.norm();
            self.model.positional_samples(&(d / n), &mut s);
            let v: f64 = beta.iter().zip(&s).map(|(a, b)| a * b).sum();
            axpy(&mut acc, v, &landmark_fim_packed(&t, p, inv_s2));
        }
        acc
    }

    fn packed_with_gradient(&self, pose: &Pose) -> (Sym6, [Sym6; 3], [Sym6; 3]) {
        let n_v = self.model.len();
        let t = pose.translation;
        let z = pose.optical_axis();
        let beta = self.dual_weights(&z);
        let mut jz = vec![Vector3::zeros(); n_v];
        let mut jt = vec![[0.0; 3]; n_v];
        self.model.rotational_jacobian(&z, &mut jz);
        rotational_theta_jacobian(&z, &jz, &mut jt);
        // beta_theta (column-major n_v x 3) = A d v_r / d theta
        let mut beta_t: Vec<f64> = (0..3).flat_map(|j| jt.iter().map(move |v| v[j])).collect();
        self.model.apply_positional_map(&mut beta_t, 3);
        let inv_s2 = 1.0 / (self.sigma * self.sigma);
        let mut s = vec![0.0; n_v];
        let mut js = vec![Vector3::zeros(); n_v];
        let mut f = [0.0; SYM6_LEN];
        let mut dp = [[0.0; SYM6_LEN]; 3];
        let mut dr = [[0.0; SYM6_LEN]; 3];
        for (i, p) in self.landmarks.iter().enumerate() {
            if !self.selector.admits(&t, i, p) {
                continue;
            }
            let d = p.coords - t;
            if !crate::limits::far_enough(d.norm_squared()) {
                continue;
            }
            let n = d.norm();
            let u = d / n;
            self.model.positional_samples(&u, &mut s);
            self.model.positional_samples_jacobian(&u, &mut js);
            let v: f64 = beta.iter().zip(&s).map(|(a, b)| a * b).sum();
            let gu: Vector3 = beta.iter().zip(&js).map(|(a, g)| g * *a).sum();
            // du/dt = -(I - u u^T)/n
            let dv_dt = -(gu - u * u.dot(&gu)) / n;
            let fim = landmark_fim_packed(&t, p, inv_s2);
            let dfim = landmark_fim_position_jacobian(&t, p, inv_s2);
            axpy(&mut f, v, &fim);
            for j in 0..3 {
                axpy(&mut dp[j], dv_dt[j], &fim);
                axpy(&mut dp[j], v, &dfim[j]);
                let dv_dth: f64 = beta_t[j * n_v..(j + 1) * n_v]
                    .iter()
                    .zip(&s)
                    .map(|(a, b)| a * b)
                    .sum();
                axpy(&mut dr[j], dv_dth, &fim);
            }
        }
        (f, dp, dr)
    }

    fn require_information(&self) -> Result<()> {
        match self.kind {
            FactorKind::Information => Ok(()),
            FactorKind::Trace => Err(FifError::Unsupported(
                "a trace map gives only the trace, not the full FIM".into(),
            )),
        }
    }
}

impl<P: LandmarkSelector> InformationMap for DirectMap<P> {
    fn provides_fim(&self) -> bool {
        self.kind == FactorKind::Information
    }
    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        self.require_information()?;
        Ok(unpack(&self.packed(pose)))
    }
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        self.require_information()?;
        let (f, dp, dr) = self.packed_with_gradient(pose);
        Ok(FimWithGradient {
            fim: unpack(&f),
            d_position: dp.map(|m| unpack(&m)),
            d_rotation: dr.map(|m| unpack(&m)),
        })
    }
    fn trace(&self, pose: &Pose) -> Result<f64> {
        Ok(trace(&self.packed(pose)))
    }
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let (f, dp, dr) = self.packed_with_gradient(pose);
        Ok(MetricValue {
            value: trace(&f),
            d_position: Vector3::from_fn(|j, _| trace(&dp[j])),
            d_rotation: Vector3::from_fn(|j, _| trace(&dr[j])),
        })
    }
}

/// Any map sampled on a lattice with the query's rotation: `Nearest` evaluates it at the nearest
/// lattice point, `Trilinear` interpolates its FIMs at the 8 corners of the cell. For a
/// [`DirectMap`] this is what a built field computes; for the point cloud it is the reference that
/// isolates the visibility model from the discretisation.
#[derive(Debug, Clone, Copy)]
pub struct SampledAt<M> {
    /// The sampled map.
    pub map: M,
    /// The lattice.
    pub lattice: Lattice,
    /// The query mode.
    pub at: QueryAt,
}

impl<M: InformationMap> SampledAt<M> {
    fn corners(&self, pose: &Pose) -> Result<Vec<(Pose, f64, Vector3)>> {
        match self.at {
            QueryAt::Nearest => {
                let i = self.lattice.nearest(&pose.translation)?;
                Ok(vec![(
                    pose.with_translation(self.lattice.point(i)),
                    1.0,
                    Vector3::zeros(),
                )])
            }
            QueryAt::Trilinear => {
                let cell = self.lattice.trilinear(&pose.translation)?;
                Ok((0..8)
                    .map(|c| {
                        let p = self.lattice.point(self.lattice.unflat(cell.index[c]));
                        (pose.with_translation(p), cell.weight[c], cell.d_weight[c])
                    })
                    .collect())
            }
        }
    }
}

impl<M: InformationMap> InformationMap for SampledAt<M> {
    fn provides_fim(&self) -> bool {
        self.map.provides_fim()
    }
    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        let mut f = Matrix6::zeros();
        for (p, w, _) in self.corners(pose)? {
            if w != 0.0 {
                f += self.map.fim(&p)? * w;
            }
        }
        Ok(f)
    }
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        let mut out = FimWithGradient {
            fim: Matrix6::zeros(),
            d_position: [Matrix6::zeros(); 3],
            d_rotation: [Matrix6::zeros(); 3],
        };
        for (p, w, dw) in self.corners(pose)? {
            let g = self.map.fim_with_gradient(&p)?;
            out.fim += g.fim * w;
            for j in 0..3 {
                out.d_position[j] += g.fim * dw[j];
                out.d_rotation[j] += g.d_rotation[j] * w;
            }
        }
        Ok(out)
    }
    fn trace(&self, pose: &Pose) -> Result<f64> {
        let mut t = 0.0;
        for (p, w, _) in self.corners(pose)? {
            if w != 0.0 {
                t += self.map.trace(&p)? * w;
            }
        }
        Ok(t)
    }
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let mut out = MetricValue {
            value: 0.0,
            d_position: Vector3::zeros(),
            d_rotation: Vector3::zeros(),
        };
        for (p, w, dw) in self.corners(pose)? {
            let g = self.map.trace_with_gradient(&p)?;
            out.value += g.value * w;
            out.d_position += dw * g.value;
            out.d_rotation += g.d_rotation * w;
        }
        Ok(out)
    }
}
