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
    /// `alpha = atan(cx / fx)` of `camera` (the paper's camera, [`PinholeCamera::default`], when
    /// none is given); the GP uses `gp_params` when given (its `n_samples` must match), else the
    /// shipped parameters for `N_s`. A GP's visibility is fitted for one half FoV (`hfov_deg`)
    /// and does not follow the camera, so a given camera whose half FoV differs from it by more
    /// than [`GP_FOV_TOLERANCE_DEG`] is refused ([`check_gp_camera`]): every front end (CLI,
    /// Python, harness) builds its model here and gets the same refusal.
    pub fn visibility(
        &self,
        camera: Option<&PinholeCamera>,
        gp_params: Option<&GpParams>,
    ) -> Result<Option<VisibilityModel>> {
        if gp_params.is_some() && !matches!(self, ModelSpec::Gp { .. }) {
            // Every front end gets this refusal: GP parameters with another model would be
            // silently ignored.
            return Err(FifError::InvalidParameter {
                what: "GP parameters".into(),
                value: format!("given with model {self}"),
                why: "GP parameters apply to gp models only".into(),
            });
        }
        let paper = PinholeCamera::default();
        let lens = camera.unwrap_or(&paper);
        Ok(Some(match *self {
            ModelSpec::PointCloud => return Ok(None),
            ModelSpec::Quadratic { v_alpha, .. } => {
                QuadraticVisibility::new(lens.half_hfov(), v_alpha)?.into()
            }
            ModelSpec::Polynomial { order, .. } => {
                fit_monotone_polynomial(order, lens.half_hfov(), PAPER_K_S)?
                    .polynomial
                    .into()
            }
            ModelSpec::Gp { n_samples, .. } => {
                let gp = match gp_params {
                    Some(p) if p.n_samples != n_samples => {
                        return Err(FifError::InvalidParameter {
                            what: "GP parameter file field n_samples".into(),
                            value: p.n_samples.to_string(),
                            why: format!("the model asks for gp:{n_samples}"),
                        });
                    }
                    Some(p) => GpVisibility::new(p.clone())?,
                    None => GpVisibility::shipped(n_samples)?,
                };
                if let Some(c) = camera {
                    check_gp_camera(gp.params(), c)?;
                }
                gp.into()
            }
        }))
    }
}

/// Largest difference (deg) between a camera's half FoV and a GP's `hfov_deg`.
pub const GP_FOV_TOLERANCE_DEG: f64 = 0.01;

/// Refuses a camera whose half FoV `atan(cx / fx)` differs from the half FoV the GP parameters
/// were fitted for (eq. `sigmoid_vis_func`'s `alpha`) by more than [`GP_FOV_TOLERANCE_DEG`]: the
/// GP's visibility would silently describe another camera.
pub fn check_gp_camera(params: &GpParams, camera: &PinholeCamera) -> Result<()> {
    let cam_deg = camera.half_hfov().to_degrees();
    if (cam_deg - params.hfov_deg).abs() <= GP_FOV_TOLERANCE_DEG {
        return Ok(());
    }
    Err(FifError::InvalidParameter {
        what: "camera half FoV atan(cx/fx)".into(),
        value: format!("{cam_deg:.4} deg"),
        why: format!(
            "the GP parameters of gp:{} are fitted for hfov_deg {} and the GP visibility does not \
             follow the camera; fit parameters for this camera (`fif fit-gp --samples {} \
             --hfov-deg {cam_deg:.4} --out gp.json`, or `fif.fit_gp({}, hfov_deg={cam_deg:.4})` \
             in Python) and pass them as the GP parameters",
            params.n_samples, params.hfov_deg, params.n_samples, params.n_samples
        ),
    })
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

    /// Issue 29, cause 4: GP parameters with another model were ignored by every front end but
    /// the CLI; the refusal is here now, for all of them.
    #[test]
    fn gp_parameters_with_a_model_other_than_gp_are_refused() {
        let gp = GpVisibility::shipped(30).unwrap().params().clone();
        for s in ["quad:0.5", "poly:4", "quad-trace:0.8", "pc"] {
            let spec: ModelSpec = s.parse().unwrap();
            let e = spec.visibility(None, Some(&gp)).unwrap_err().to_string();
            assert!(e.contains("gp models only") && e.contains(s), "{s}: {e}");
            assert!(spec.visibility(None, None).is_ok(), "{s} without them");
        }
        let gp30: ModelSpec = "gp:30".parse().unwrap();
        assert!(gp30.visibility(None, Some(&gp)).unwrap().is_some());
    }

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

    #[test]
    fn a_gp_model_refuses_a_given_camera_of_another_fov_and_takes_the_paper_camera() {
        let spec: ModelSpec = "gp:30".parse().unwrap();
        // The shipped parameters are fitted for the paper's camera (half FoV 45 deg).
        assert!(spec.visibility(None, None).unwrap().is_some());
        let paper = PinholeCamera::default();
        assert!(spec.visibility(Some(&paper), None).unwrap().is_some());
        // A 900 px wide camera with fx 320: half FoV atan(450 / 320) = 54.6 deg.
        let wide = PinholeCamera {
            cx: 450.0,
            width: 900.0,
            ..PinholeCamera::default()
        };
        let e = spec.visibility(Some(&wide), None).unwrap_err().to_string();
        assert!(e.contains("54.5") && e.contains("hfov_deg 45"), "{e}");
        assert!(e.contains("fit_gp") && e.contains("fit-gp"), "{e}");
        // Parameters fitted for that FoV are accepted; the quadratic follows any camera.
        let mut p = GpParams::shipped(30).unwrap();
        p.hfov_deg = wide.half_hfov().to_degrees();
        assert!(spec.visibility(Some(&wide), Some(&p)).unwrap().is_some());
        let quad: ModelSpec = "quad:0.5".parse().unwrap();
        assert!(quad.visibility(Some(&wide), None).unwrap().is_some());
    }
}
