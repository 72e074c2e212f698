//! The data of Fig. `sim_viz`: over each structured layout, the optimal view of each map and
//! metric (trace, det) at every position of a 1 m grid at z = 0, with its value. Written as
//! `results/optimal_views/views.csv`; the figures and the page's steep-view counts read it.

use fif_core::map::SampledAt;
use fif_core::{Metric, QueryAt, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::OptimalViews;
use super::search::best_axis;
use crate::MapName;
use crate::harness::{Ctx, HarnessError, Result};

/// The metrics of Fig. `sim_viz`, in its row order.
pub const VIZ_METRICS: [Metric; 2] = [Metric::Det, Metric::Trace];

/// The optimal view at one grid position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewRow {
    /// The landmark layout.
    pub layout: String,
    /// The map (`PC`: the point cloud).
    pub map: String,
    /// The metric.
    pub metric: String,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// The optimal axis (unit), x.
    pub axis_x: f64,
    /// Its y.
    pub axis_y: f64,
    /// Its z (vertical).
    pub axis_z: f64,
    /// Its elevation above the horizontal plane (deg).
    pub elevation_deg: f64,
    /// The metric's value there.
    pub value: f64,
}

/// The grid positions: -4..4 m in x and y at z = 0.
pub fn grid() -> Vec<Vector3> {
    (-4..=4)
        .flat_map(|x| (-4..=4).map(move |y| Vector3::new(x as f64, y as f64, 0.0)))
        .collect()
}

/// The rows of every layout, map and metric of the config.
pub fn compute(ctx: &Ctx<'_, OptimalViews>) -> Result<Vec<ViewRow>> {
    let cfg = ctx.config;
    let coarse = fif_sim::sphere_axes(cfg.coarse_axes.max(8));
    let lattice = crate::paper_lattice();
    let rounds = cfg.refine_rounds.min(2);
    let grid = grid();
    let mut rows = Vec::new();
    for layout in &cfg.layouts {
        let lm = fif_sim::named_layout(layout, cfg.layout_landmarks, cfg.landmark_seed)
            .ok_or_else(|| HarnessError::Experiment(format!("unknown layout {layout}")))?;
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
            for metric in VIZ_METRICS {
                let best: Vec<(Vector3, f64)> = grid
                    .par_iter()
                    .map(|t| match &field {
                        None => best_axis(&pc_near, *t, metric, &coarse, rounds),
                        Some(f) => best_axis(&f.at(QueryAt::Nearest), *t, metric, &coarse, rounds),
                    })
                    .collect();
                rows.extend(grid.iter().zip(best).map(|(t, (z, v))| ViewRow {
                    layout: layout.clone(),
                    map: m.label.clone(),
                    metric: metric.name().into(),
                    x: t.x,
                    y: t.y,
                    axis_x: z.x,
                    axis_y: z.y,
                    axis_z: z.z,
                    elevation_deg: elevation_deg(&z),
                    value: v,
                }));
            }
        }
    }
    Ok(rows)
}

/// The elevation of unit vector `z` above the horizontal plane (deg, negative below).
pub fn elevation_deg(z: &Vector3) -> f64 {
    z.z.clamp(-1.0, 1.0).asin().to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elevations_of_horizontal_and_vertical_axes() {
        assert!(elevation_deg(&Vector3::x()).abs() < 1e-12);
        assert!((elevation_deg(&-Vector3::z()) + 90.0).abs() < 1e-12);
        let g = grid();
        assert_eq!(g.len(), 81);
        assert!(g.iter().all(|p| p.z == 0.0 && p.x.abs() <= 4.0));
    }
}
