//! Fig. `cont_motion_info_<trajectory>_<metric>`: every map's curve, in two panels: the
//! authors' normalisation (the log of the metric mapped to [0, 1]) and ours (the metric itself
//! mapped to [0, 1]).

use fif_report::line::LineChart;
use fif_report::{Series, line_charts};

use super::run::{Curve, Row, TRAJECTORIES, curves};
use super::{Smoothness, measure};
use crate::figure_names::{self, FigureKind};
use crate::harness::{Ctx, Result};

fn series(cs: &[&Curve<'_>], norm: fn(&[f64]) -> Vec<f64>, log: bool) -> Vec<Series> {
    cs.iter()
        .map(|c| {
            let left_out = measure::nonpositive(&c.values);
            let name = if log && left_out > 0 {
                format!("{} ({left_out} values <= 0 left out)", c.map)
            } else {
                c.map.to_string()
            };
            Series {
                name,
                points: c.xs.iter().copied().zip(norm(&c.values)).collect(),
            }
        })
        .collect()
}

/// Draws one figure per (trajectory, metric) from `rows` in table order.
pub fn draw(rows: &[Row], ctx: &Ctx<'_, Smoothness>) -> Result<()> {
    let all = curves(rows);
    for (tname, xlabel) in TRAJECTORIES {
        for metric in ctx.config.metrics()? {
            let metric = metric.name();
            let cs: Vec<&Curve<'_>> = all
                .iter()
                .filter(|c| c.trajectory == tname && c.metric == metric)
                .collect();
            let panels = [
                LineChart::new(
                    &format!(
                        "{metric} along a pure {tname}: log({metric}) normalised to [0, 1] (the paper's)"
                    ),
                    xlabel,
                    &format!("normalised log {metric}"),
                    &series(&cs, measure::log_normalised, true),
                ),
                LineChart::new(
                    &format!("{metric} along a pure {tname}: {metric} normalised to [0, 1] (ours)"),
                    xlabel,
                    &format!("normalised {metric}"),
                    &series(&cs, measure::normalised, false),
                ),
            ];
            let stem = figure_names::stem(FigureKind::ContMotionInfo, &[tname, metric])?;
            line_charts(&ctx.layout.figure(&stem), &panels)?;
        }
    }
    Ok(())
}
