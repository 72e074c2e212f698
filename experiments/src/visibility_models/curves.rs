//! The analytic visibility curves: `sigmoid_vis`, `quad_approx_eg_{valpha,alpha}`,
//! `sim_quad_vis` and `1st_order_poly`.

use fif_core::visibility::{QuadraticVisibility, sigmoid_visibility};
use fif_report::line::LineChart;
use fif_report::{Series, line_chart, line_charts};

use super::Config;
use crate::figure_names::{self, FigureKind};
use crate::harness::Result;
use crate::layout::Layout;

/// The theta samples (deg) of every curve.
pub fn thetas(config: &Config) -> Vec<f64> {
    let n = config.points.max(2);
    (0..n).map(|i| 180.0 * i as f64 / (n - 1) as f64).collect()
}

/// The binary visibility of half-FoV `alpha_deg`.
pub fn binary(theta_deg: f64, alpha_deg: f64) -> f64 {
    if theta_deg <= alpha_deg { 1.0 } else { 0.0 }
}

fn binary_series(name: &str, thetas: &[f64], alpha: f64) -> Series {
    Series {
        name: name.into(),
        points: thetas.iter().map(|&t| (t, binary(t, alpha))).collect(),
    }
}

fn quad(thetas: &[f64], alpha: f64, va: f64) -> Result<Vec<(f64, f64)>> {
    let q = QuadraticVisibility::new(alpha.to_radians(), va)?;
    Ok(thetas
        .iter()
        .map(|&t| (t, q.eval_cos(t.to_radians().cos())))
        .collect())
}

fn chart(layout: &Layout, kind: FigureKind, title: &str, series: &[Series]) -> Result<()> {
    line_chart(
        &layout.figure(&figure_names::stem(kind, &[])?),
        title,
        "theta (deg)",
        "visibility",
        series,
    )?;
    Ok(())
}

/// Draws the analytic figures.
pub fn draw(config: &Config, layout: &Layout) -> Result<()> {
    let thetas = thetas(config);
    let ca = 45f64.to_radians().cos();
    let mut s: Vec<Series> = config
        .k_s
        .iter()
        .map(|&k| Series {
            name: format!("k_s = {k}"),
            points: thetas
                .iter()
                .map(|&t| (t, sigmoid_visibility(t.to_radians().cos(), ca, k)))
                .collect(),
        })
        .collect();
    s.push(binary_series("binary (alpha = 45 deg)", &thetas, 45.0));
    chart(
        layout,
        FigureKind::SigmoidVis,
        "Sigmoid visibility (eq. sigmoid_vis_func), alpha = 45 deg",
        &s,
    )?;
    // quad_approx_eg: left, several v_alpha at 45 deg; right, several alpha at v_alpha 0.5.
    let mut left = Vec::new();
    for &va in &config.v_alpha {
        left.push(Series {
            name: format!("v_alpha = {va}"),
            points: quad(&thetas, 45.0, va)?,
        });
    }
    left.push(binary_series("binary", &thetas, 45.0));
    let title = "Quadratic visibility, alpha = 45 deg, varying v_alpha";
    chart(layout, FigureKind::QuadApproxValpha, title, &left)?;
    let mut right = Vec::new();
    for &a in &config.alpha_deg {
        right.push(Series {
            name: format!("alpha = {a} deg"),
            points: quad(&thetas, a, 0.5)?,
        });
    }
    let title = "Quadratic visibility, v_alpha = 0.5, varying alpha";
    chart(layout, FigureKind::QuadApproxAlpha, title, &right)?;
    // sim_quad_vis: the two used in the simulation, 90 deg FoV.
    let sim = vec![
        Series {
            name: "v_alpha = 0.5".into(),
            points: quad(&thetas, 45.0, 0.5)?,
        },
        Series {
            name: "v_alpha = 0.8".into(),
            points: quad(&thetas, 45.0, 0.8)?,
        },
        binary_series("binary", &thetas, 45.0),
    ];
    let title = "Quadratic visibility in the simulation (90 deg FoV)";
    chart(layout, FigureKind::SimQuadVis, title, &sim)?;
    first_order_poly(config, layout, &thetas)
}

/// Fig. 1st_order_poly: v = 0.5 cos + 0.5 against the binary visibility of each FoV, one panel
/// per FoV (the binary steps coincide at 0 and 1, so overlaid they hide each other).
fn first_order_poly(config: &Config, layout: &Layout, thetas: &[f64]) -> Result<()> {
    let poly = Series {
        name: "0.5 cos(theta) + 0.5".into(),
        points: thetas
            .iter()
            .map(|&t| (t, 0.5 * t.to_radians().cos() + 0.5))
            .collect(),
    };
    let panels: Vec<LineChart> = config
        .alpha_deg
        .iter()
        .map(|&a| {
            LineChart::new(
                &format!("First-order polynomial visibility (p = 1) against alpha = {a} deg"),
                "theta (deg)",
                "visibility",
                &[
                    poly.clone(),
                    binary_series(&format!("binary, alpha = {a} deg"), thetas, a),
                ],
            )
        })
        .collect();
    line_charts(
        &layout.figure(&figure_names::stem(FigureKind::FirstOrderPoly, &[])?),
        &panels,
    )?;
    Ok(())
}
