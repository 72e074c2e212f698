//! The GP and monotone-polynomial fits of the sigmoid (k_s = 15, alpha = 45 deg): their errors
//! (the rows) and Fig. `visibility_fits`. The GP is a function of the optical axis: it is
//! evaluated along a great circle away from the bearing.

use fif_core::visibility::{fit_monotone_polynomial, sigmoid_visibility};
use fif_core::{GpVisibility, Vector3, VisibilityApprox};
use fif_report::line::LineChart;
use fif_report::{Series, line_charts};
use nalgebra::{Rotation3, Unit};
use serde::{Deserialize, Serialize};

use super::VisibilityModels;
use super::curves::thetas;
use crate::figure_names::{self, FigureKind};
use crate::harness::{Ctx, Result};

/// A fitted model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Fit {
    /// The shipped GP with this many samples.
    Gp(usize),
    /// The monotone polynomial of this order.
    Poly(usize),
}

/// The errors of one fit against the sigmoid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// `gp:<N_s>` or `poly:<order> (<fit method>)`.
    pub model: String,
    /// RMS error over theta.
    pub rms_error: f64,
    /// Largest absolute error.
    pub max_error: f64,
}

fn sigmoid(thetas: &[f64]) -> Vec<(f64, f64)> {
    let ca = 45f64.to_radians().cos();
    thetas
        .iter()
        .map(|&t| (t, sigmoid_visibility(t.to_radians().cos(), ca, 15.0)))
        .collect()
}

/// The row of `fit` and its curve over `thetas`.
pub fn evaluate(fit: Fit, thetas: &[f64]) -> Result<(Row, Series)> {
    match fit {
        Fit::Gp(ns) => {
            let u = Vector3::new(0.3, -0.2, 0.93).normalize();
            let perp = Unit::new_normalize(u.cross(&Vector3::x()));
            let gp = GpVisibility::shipped(ns)?;
            let pts: Vec<(f64, f64)> = thetas
                .iter()
                .map(|&t| {
                    let axis = Rotation3::from_axis_angle(&perp, t.to_radians()) * u;
                    (t, gp.visibility(&axis, &u))
                })
                .collect();
            let err: Vec<f64> = pts
                .iter()
                .zip(sigmoid(thetas))
                .map(|(a, b)| a.1 - b.1)
                .collect();
            let row = Row {
                model: format!("gp:{ns}"),
                rms_error: (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt(),
                max_error: err.iter().fold(0.0f64, |m, e| m.max(e.abs())),
            };
            let name = format!("GP, N_s = {ns}");
            Ok((row, Series { name, points: pts }))
        }
        Fit::Poly(p) => {
            let fit = fit_monotone_polynomial(p, 45f64.to_radians(), 15.0)?;
            let points = thetas
                .iter()
                .map(|&t| (t, fit.polynomial.eval_cos(t.to_radians().cos())))
                .collect();
            let row = Row {
                model: format!("poly:{p} ({:?})", fit.method),
                rms_error: fit.rms_error,
                max_error: fit.max_error,
            };
            let name = format!("monotone poly, p = {p}");
            Ok((row, Series { name, points }))
        }
    }
}

/// Fig. `visibility_fits`: the sigmoid and every fit of the config, the GP fits and the
/// polynomial fits in two panels (overlaid, the fits hid the sigmoid they approximate).
pub fn draw(ctx: &Ctx<'_, VisibilityModels>) -> Result<()> {
    let thetas = thetas(ctx.config);
    let reference = Series {
        name: "sigmoid k_s = 15".into(),
        points: sigmoid(&thetas),
    };
    let (mut gp, mut poly) = (vec![reference.clone()], vec![reference]);
    for fit in <VisibilityModels as crate::harness::Experiment>::cases(ctx.config)? {
        let is_gp = matches!(fit, Fit::Gp(_));
        let series = evaluate(fit, &thetas)?.1;
        if is_gp {
            gp.push(series);
        } else {
            poly.push(series);
        }
    }
    let panel = |what: &str, series: &[Series]| {
        LineChart::new(
            &format!("{what} fits of the sigmoid (k_s = 15, alpha = 45 deg)"),
            "theta (deg)",
            "visibility",
            series,
        )
    };
    line_charts(
        &ctx.layout
            .figure(&figure_names::stem(FigureKind::VisibilityFits, &[])?),
        &[panel("GP", &gp), panel("Monotone polynomial", &poly)],
    )?;
    Ok(())
}
