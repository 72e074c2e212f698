//! The separable approximation summed directly over the landmarks (no grid).

use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::fim::{landmark_fim_packed, landmark_fim_position_jacobian};
use crate::information_map::{FimWithGradient, InformationMap, MetricValue};
use crate::pose::Pose;
use crate::predicate::{AllLandmarks, LandmarkSelector};
use crate::rotational::RotationalTerms;
use crate::sym6::{SYM6_LEN, Sym6, axpy, trace, unpack};
use crate::visibility::{VisibilityApprox, VisibilityModel};
use crate::{Matrix6, Point3, Vector3};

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
        // beta_theta (column-major n_v x 3) = A d v_r / d theta
        let mut beta_t: Vec<f64> = RotationalTerms::new(&self.model, &z)
            .dtheta_rotational
            .concat();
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
            dt_wc: dp.map(|m| unpack(&m)),
            dtheta: dr.map(|m| unpack(&m)),
        })
    }
    fn trace(&self, pose: &Pose) -> Result<f64> {
        Ok(trace(&self.packed(pose)))
    }
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let (f, dp, dr) = self.packed_with_gradient(pose);
        Ok(MetricValue {
            value: trace(&f),
            dt_wc: Vector3::from_fn(|j, _| trace(&dp[j])),
            dtheta: Vector3::from_fn(|j, _| trace(&dr[j])),
        })
    }
}
