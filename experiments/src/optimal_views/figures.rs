//! Figs. `sim_orient_boxplot_<metric>` (from the rows) and `sim_viz_<layout>_<metric>_<map>`
//! (top views of the optimal views over structured layouts, positions on a 1 m grid at z = 0).

use fif_core::map::SampledAt;
use fif_core::{Metric, QueryAt, Vector3};
use fif_report::{Arrow, box_plot, quiver_plot};
use rayon::prelude::*;

use super::OptimalViews;
use super::run::{METRICS, Row, groups};
use super::search::best_axis;
use crate::MapName;
use crate::harness::{Ctx, Result};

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
            &ctx.layout.figure(&format!("sim_orient_boxplot_{name}")),
            &format!("Optimal-view difference to the point cloud ({name})"),
            "angle to the PC optimum (deg)",
            &g,
        )?;
    }
    Ok(())
}

/// The arrows of one top view: the best axis at every grid position, values scaled to [0, 1].
fn arrows(grid: &[Vector3], best: &[(Vector3, f64)]) -> Vec<Arrow> {
    let vmax = best.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
    let vmin = best.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
    grid.iter()
        .zip(best)
        .map(|(t, (z, v))| Arrow {
            x: t.x,
            y: t.y,
            dx: 0.7 * z.x,
            dy: 0.7 * z.y,
            value: if vmax > vmin {
                (v - vmin) / (vmax - vmin)
            } else {
                1.0
            },
        })
        .collect()
}

/// Fig. `sim_viz`: per layout, map and metric (trace, det).
pub fn top_views(ctx: &Ctx<'_, OptimalViews>) -> Result<()> {
    let cfg = ctx.config;
    let coarse = fif_sim::sphere_axes(cfg.coarse_axes.max(8));
    let lattice = crate::paper_lattice();
    let rounds = cfg.refine_rounds.min(2);
    let grid: Vec<Vector3> = (-4..=4)
        .flat_map(|x| (-4..=4).map(move |y| Vector3::new(x as f64, y as f64, 0.0)))
        .collect();
    for layout in &cfg.layouts {
        let lm = fif_sim::named_layout(layout, cfg.layout_landmarks, cfg.landmark_seed)
            .ok_or_else(|| format!("unknown layout {layout}"))?;
        let top: Vec<(f64, f64)> = lm.iter().map(|p| (p.x, p.y)).collect();
        let pc = crate::point_cloud(&lm)?;
        let pc_near = SampledAt {
            map: &pc,
            lattice,
            at: QueryAt::Nearest,
        };
        for name in &cfg.layout_maps {
            let m: MapName = name.parse()?;
            let field = if m.label == "PC" {
                None
            } else {
                Some(m.build(lattice, &lm)?)
            };
            for metric in [Metric::Trace, Metric::Det] {
                let best: Vec<(Vector3, f64)> = grid
                    .par_iter()
                    .map(|t| match &field {
                        None => best_axis(&pc_near, *t, metric, &coarse, rounds),
                        Some(f) => best_axis(&f.at(QueryAt::Nearest), *t, metric, &coarse, rounds),
                    })
                    .collect();
                let mname = metric.name();
                quiver_plot(
                    &ctx.layout
                        .figure(&format!("sim_viz_{layout}_{mname}_{}", m.label)),
                    &format!(
                        "{}: optimal views ({mname}), layout {layout} (top view; brighter = larger)",
                        m.label
                    ),
                    &top,
                    &arrows(&grid, &best),
                    [-5.5, 5.5, -5.5, 5.5],
                )?;
            }
        }
    }
    Ok(())
}
