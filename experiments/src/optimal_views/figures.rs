//! Figs. `sim_orient_boxplot_<metric>` (Tukey box plots of the rows) and
//! `sim_viz_<layout>_<metric>_<map>` (top views of the optimal views over structured layouts,
//! drawn from `views.csv`; see [`super::views`]).

use fif_report::quiver::{ColourBar, Quiver};
use fif_report::{Arrow, Table, box_plot, quiver};

use super::OptimalViews;
use super::run::{METRICS, Row, groups};
use crate::figure_names::{self, FigureKind};
use crate::harness::{Ctx, HarnessError, Result};

/// One box plot per metric: every map's angles.
pub fn box_plots(rows: &[Row], ctx: &Ctx<'_, OptimalViews>) -> Result<()> {
    let all = groups(rows);
    for metric in METRICS {
        let name = metric.name();
        let g: Vec<(String, Vec<f64>)> = all
            .iter()
            .filter(|g| g.1 == name)
            .map(|g| (g.0.to_string(), g.2.clone()))
            .collect();
        box_plot(
            &ctx.layout
                .figure(&figure_names::stem(FigureKind::OrientBoxplot, &[name])?),
            &format!(
                "Optimal-view difference to the point cloud ({name}); Tukey boxes, circles: outliers"
            ),
            "angle to the PC optimum (deg)",
            &g,
        )?;
    }
    Ok(())
}

fn err(e: fif_report::ReportError) -> HarnessError {
    HarnessError::Table(e.to_string())
}

/// Fig. `sim_viz`: one top view per (layout, metric, map) of `views.csv`, segments 0.7 m long
/// along the horizontal part of the optimal axis, coloured by the metric's value on a bar
/// spanning that figure's values.
pub fn top_views(ctx: &Ctx<'_, OptimalViews>) -> Result<()> {
    let t = Table::read_csv(&ctx.results().join("views.csv")).map_err(err)?;
    let strs = |c: &str| t.str_column(c).map_err(err);
    let nums = |c: &str| t.f64_column(c).map_err(err);
    let (layouts, maps, metrics) = (strs("layout")?, strs("map")?, strs("metric")?);
    let (x, y, ax, ay) = (nums("x")?, nums("y")?, nums("axis_x")?, nums("axis_y")?);
    let (elev, value) = (nums("elevation_deg")?, nums("value")?);
    let cfg = ctx.config;
    for layout in &cfg.layouts {
        let lm = fif_sim::named_layout(layout, cfg.layout_landmarks, cfg.landmark_seed)
            .ok_or_else(|| HarnessError::Experiment(format!("unknown layout {layout}")))?;
        let top: Vec<(f64, f64)> = lm.iter().map(|p| (p.x, p.y)).collect();
        for map in &cfg.layout_maps {
            for metric in super::views::VIZ_METRICS.map(|m| m.name()) {
                let idx: Vec<usize> = (0..layouts.len())
                    .filter(|&i| &layouts[i] == layout && &maps[i] == map && metrics[i] == metric)
                    .collect();
                let lo = idx.iter().map(|&i| value[i]).fold(f64::INFINITY, f64::min);
                let hi = idx
                    .iter()
                    .map(|&i| value[i])
                    .fold(f64::NEG_INFINITY, f64::max);
                let arrows = idx
                    .iter()
                    .map(|&i| Arrow {
                        x: x[i],
                        y: y[i],
                        dx: 0.7 * ax[i],
                        dy: 0.7 * ay[i],
                        value: if hi > lo {
                            (value[i] - lo) / (hi - lo)
                        } else {
                            1.0
                        },
                        elevation_deg: elev[i],
                    })
                    .collect();
                let q = Quiver {
                    title: format!(
                        "{map}: optimal views ({metric}), layout {layout}, positions at z = 0"
                    ),
                    landmarks: top.clone(),
                    arrows,
                    area: [-5.5, 5.5, -5.5, 5.5],
                    colour_bar: ColourBar {
                        label: format!("{metric} at the view"),
                        lo,
                        hi,
                    },
                };
                let stem = figure_names::stem(FigureKind::Viz, &[layout, metric, map])?;
                quiver(&ctx.layout.figure(&stem), &q)?;
            }
        }
    }
    Ok(())
}
