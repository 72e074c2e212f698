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
            // A curve equal to an earlier map's (an inert run repeats No Info's views), or
            // within a line's width of it, is drawn over the earlier one: its name says so.
            let mut series: Vec<Series> = Vec::with_capacity(maps.len());
            for m in &maps {
                let v: Vec<f64> = sel.iter().filter(|r| &r.map == m).map(|r| err(r)).collect();
                let points = cumulative(&v, max, 60);
                // Named after the earlier map itself, not its legend text (no nested names).
                let same = series
                    .iter()
                    .zip(&maps)
                    .find_map(|(s, earlier)| coincides(&s.points, &points).map(|c| (c, earlier)));
                let name = match same {
                    Some((c, earlier)) => format!("{m} ({c} {earlier})"),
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

/// Largest gap (in the curve's y units, percent of views) at which a later curve is drawn as
/// covering an earlier one: about a line's width at the figures' scale.
const COVERS_PCT: f64 = 1.0;

/// `Some("=")` where the cumulative curves `a` and `b` (same bins) are equal, `Some("≈")`
/// where they differ by at most [`COVERS_PCT`] at every bin, else `None`.
fn coincides(a: &[(f64, f64)], b: &[(f64, f64)]) -> Option<&'static str> {
    if a == b {
        return Some("=");
    }
    let same_bins = a.len() == b.len() && a.iter().zip(b).all(|(p, q)| p.0 == q.0);
    let gap = a
        .iter()
        .zip(b)
        .map(|(p, q)| (p.1 - q.1).abs())
        .fold(0.0, f64::max);
    (same_bins && gap <= COVERS_PCT).then_some("≈")
}

#[cfg(test)]
mod tests {
    use super::coincides;

    #[test]
    fn curves_are_named_equal_close_or_distinct() {
        let a = [(0.0, 0.0), (1.0, 50.0), (2.0, 90.0)];
        assert_eq!(coincides(&a, &a), Some("="));
        let close = [(0.0, 0.0), (1.0, 50.9), (2.0, 89.2)];
        assert_eq!(coincides(&a, &close), Some("≈"));
        let apart = [(0.0, 0.0), (1.0, 52.0), (2.0, 90.0)];
        assert_eq!(coincides(&a, &apart), None);
        let other_bins = [(0.0, 0.0), (1.5, 50.0), (2.0, 90.0)];
        assert_eq!(coincides(&a, &other_bins), None);
    }
}
