//! Cumulative localization error (Figs. `traj_opt_acc`, and its RRT* analogue): per planner,
//! condition and landmark set, one line per map; the x axis ends at the largest error of an
//! accepted view, and unaccepted views count as infinitely wrong (the curves end below 100 % by
//! the unaccepted share).

use fif_report::{Series, cumulative, line_chart};

use super::PlanEval;
use super::run::Row;
use crate::harness::{Ctx, HarnessError, Result};
use crate::rrt::stem;

/// Draws every figure.
pub fn draw(rows: &[Row], ctx: &Ctx<'_, PlanEval>) -> Result<()> {
    let mut cells: Vec<(String, String, String)> = Vec::new();
    for r in rows {
        let c = (r.planner.clone(), r.condition.clone(), r.landmarks.clone());
        if !cells.contains(&c) {
            cells.push(c);
        }
    }
    for (planner, cond, lm) in cells {
        let sel: Vec<&Row> = rows
            .iter()
            .filter(|r| r.planner == planner && r.condition == cond && r.landmarks == lm)
            .collect();
        let mut maps: Vec<String> = Vec::new();
        for r in &sel {
            if !maps.contains(&r.map) {
                maps.push(r.map.clone());
            }
        }
        let base = if planner == "rrt" {
            "rrt_loc_acc"
        } else {
            "traj_opt_acc"
        };
        for (what, label) in [
            ("pos", "position error (m)"),
            ("rot", "rotation error (deg)"),
        ] {
            let err = |r: &Row| match (r.rejected_by.as_str(), what) {
                ("none", "pos") => r.position_error_m,
                ("none", _) => r.rotation_error_deg,
                _ => f64::INFINITY,
            };
            let max = sel
                .iter()
                .map(|r| err(r))
                .filter(|e| e.is_finite())
                .fold(0.0f64, f64::max)
                .max(1e-3)
                * 1.05;
            // A curve equal to an earlier map's (an inert run repeats No Info's views) is drawn
            // under the later one: its name says so.
            let mut series: Vec<Series> = Vec::with_capacity(maps.len());
            for m in &maps {
                let v: Vec<f64> = sel.iter().filter(|r| &r.map == m).map(|r| err(r)).collect();
                let points = cumulative(&v, max, 60);
                let name = match series.iter().find(|s| s.points == points) {
                    Some(same) => format!("{m} (= {})", same.name),
                    None => m.clone(),
                };
                series.push(Series { name, points });
            }
            line_chart(
                &ctx.layout.figure(&stem(
                    &format!("{base}_{what}_{}", lm.replace('-', "_")),
                    &cond,
                )),
                &format!("{planner}: cumulative localization error, {cond} / {lm}"),
                label,
                "views (%)",
                &series,
            )
            .map_err(|e| HarnessError::Experiment(e.to_string()))?;
        }
    }
    Ok(())
}
