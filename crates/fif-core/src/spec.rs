//! Map specifications as written on the command line and in configs:
//! `pc`, `quad:<v_alpha>`, `gp:<N_s>`, `poly:<order>`, and the trace variants `quad-trace:<v_alpha>`,
//! `gp-trace:<N_s>`, `poly-trace:<order>`.

use std::fmt;
use std::str::FromStr;

use crate::camera::PinholeCamera;
use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::visibility::{
    GpParams, GpVisibility, QuadraticVisibility, VisibilityModel, fit_monotone_polynomial,
};

/// The sigmoid steepness of the paper (eq. `sigmoid_vis_func`), used for polynomial fits.
pub const PAPER_K_S: f64 = 15.0;

/// Which map to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelSpec {
    /// The point cloud with the exact camera.
    PointCloud,
    /// Quadratic visibility with boundary value `v_alpha`.
    Quadratic {
        /// `v_alpha`.
        v_alpha: f64,
        /// Information or trace factor.
        kind: FactorKind,
    },
    /// GP visibility with `n_samples` axes.
    Gp {
        /// `N_s`.
        n_samples: usize,
        /// Information or trace factor.
        kind: FactorKind,
    },
    /// Monotone polynomial of `order`, fitted to the sigmoid.
    Polynomial {
        /// The order `p`.
        order: usize,
        /// Information or trace factor.
        kind: FactorKind,
    },
}

impl ModelSpec {
    /// The factor kind (`None` for the point cloud).
    pub fn kind(&self) -> Option<FactorKind> {
        match *self {
            ModelSpec::PointCloud => None,
            ModelSpec::Quadratic { kind, .. }
            | ModelSpec::Gp { kind, .. }
            | ModelSpec::Polynomial { kind, .. } => Some(kind),
        }
    }

    /// The visibility model (`None` for the point cloud). The quadratic and polynomial use
    /// `alpha = atan(cx / fx)` of `camera`; the GP uses `gp_params` when given (its `n_samples`
    /// must match), else the shipped parameters for `N_s`.
    pub fn visibility(
        &self,
        camera: &PinholeCamera,
        gp_params: Option<&GpParams>,
    ) -> Result<Option<VisibilityModel>> {
        Ok(Some(match *self {
            ModelSpec::PointCloud => return Ok(None),
            ModelSpec::Quadratic { v_alpha, .. } => {
                QuadraticVisibility::new(camera.half_hfov(), v_alpha)?.into()
            }
            ModelSpec::Polynomial { order, .. } => {
                fit_monotone_polynomial(order, camera.half_hfov(), PAPER_K_S)?
                    .polynomial
                    .into()
            }
            ModelSpec::Gp { n_samples, .. } => match gp_params {
                Some(p) if p.n_samples != n_samples => {
                    return Err(FifError::InvalidParameter {
                        what: "GP parameter file field n_samples".into(),
                        value: p.n_samples.to_string(),
                        why: format!("the model asks for gp:{n_samples}"),
                    });
                }
                Some(p) => GpVisibility::new(p.clone())?.into(),
                None => GpVisibility::shipped(n_samples)?.into(),
            },
        }))
    }
}

impl fmt::Display for ModelSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = |k: &FactorKind| {
            if *k == FactorKind::Trace {
                "-trace"
            } else {
                ""
            }
        };
        match self {
            ModelSpec::PointCloud => write!(f, "pc"),
            ModelSpec::Quadratic { v_alpha, kind } => write!(f, "quad{}:{v_alpha}", t(kind)),
            ModelSpec::Gp { n_samples, kind } => write!(f, "gp{}:{n_samples}", t(kind)),
            ModelSpec::Polynomial { order, kind } => write!(f, "poly{}:{order}", t(kind)),
        }
    }
}

impl FromStr for ModelSpec {
    type Err = FifError;
    fn from_str(s: &str) -> Result<Self> {
        let bad = |why: &str| FifError::InvalidParameter {
            what: "model".into(),
            value: s.into(),
            why: why.into(),
        };
        if s == "pc" {
            return Ok(ModelSpec::PointCloud);
        }
        let (head, arg) = s.split_once(':').ok_or_else(|| {
            bad("expected pc, quad:<v_alpha>, gp:<N_s>, poly:<order> or a -trace variant")
        })?;
        let (family, kind) = match head.strip_suffix("-trace") {
            Some(f) => (f, FactorKind::Trace),
            None => (head, FactorKind::Information),
        };
        match family {
            "quad" => {
                let v_alpha: f64 = arg.parse().map_err(|_| bad("v_alpha must be a number"))?;
                if !(v_alpha > 0.0 && v_alpha < 1.0) {
                    return Err(bad(
                        "v_alpha, the visibility at the FoV boundary, must be in (0, 1)",
                    ));
                }
                Ok(ModelSpec::Quadratic { v_alpha, kind })
            }
            "gp" => {
                let n_samples: usize = arg
                    .parse()
                    .map_err(|_| bad("N_s must be a positive integer"))?;
                if !(1..=crate::limits::MAX_GP_SAMPLES).contains(&n_samples) {
                    return Err(bad(&format!(
                        "N_s must be in 1..={}",
                        crate::limits::MAX_GP_SAMPLES
                    )));
                }
                Ok(ModelSpec::Gp { n_samples, kind })
            }
            "poly" => {
                let order: usize = arg
                    .parse()
                    .map_err(|_| bad("order must be a non-negative integer"))?;
                let max = crate::visibility::MAX_POLYNOMIAL_ORDER;
                if order > max {
                    return Err(bad(&format!("order must be in 0..={max}")));
                }
                Ok(ModelSpec::Polynomial { order, kind })
            }
            _ => Err(bad("unknown model family (pc, quad, gp, poly)")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_strings_round_trip() {
        for s in [
            "pc",
            "quad:0.5",
            "gp:70",
            "poly:4",
            "quad-trace:0.8",
            "gp-trace:30",
            "poly-trace:2",
        ] {
            assert_eq!(s.parse::<ModelSpec>().unwrap().to_string(), s);
        }
        for s in [
            "quad",
            "gp:x",
            "gp:0",
            "cubic:3",
            "quad:nan",
            "",
            "quad:-1",
            "quad:2",
            "quad:0",
            "quad:1",
            "gp:200000",
            "poly:99",
        ] {
            assert!(s.parse::<ModelSpec>().is_err(), "{s}");
        }
    }
}
