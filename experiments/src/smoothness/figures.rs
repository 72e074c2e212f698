//! Fig. `cont_motion_info_<trajectory>_<metric>`: every map's normalised curve.

use fif_report::{Series, line_chart};

use super::run::{Row, TRAJECTORIES, curves};
use super::{Smoothness, measure};
use crate::harness::{Ctx, Result};

/// Draws one figure per (trajectory, metric) from `rows` in table order.
pub fn draw(rows: &[Row], ctx: &Ctx<'_, Smoothness>) -> Result<()> {
    let all = curves(rows);
    for (tname, xlabel) in TRAJECTORIES {
        for metric in ctx.config.metrics()? {
            let metric = metric.name();
            let series: Vec<Series> = all
                .iter()
                .filter(|c| c.trajectory == tname && c.metric == metric)
                .map(|c| Series {
                    name: c.map.to_string(),
                    points: c
                        .xs
                        .iter()
                        .copied()
                        .zip(measure::normalised(&c.values))
                        .collect(),
                })
                .collect();
            line_chart(
                &ctx.layout
                    .figure(&format!("cont_motion_info_{tname}_{metric}")),
                &format!("{metric} along a pure {tname} (normalised to [0, 1])"),
                xlabel,
                &format!("normalised {metric}"),
                &series,
            )?;
        }
    }
    Ok(())
}
