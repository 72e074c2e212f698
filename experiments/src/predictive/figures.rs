//! The figures: ROC curves of every predictor, and the inlier count against each predictor's
//! deciles, per condition and population, one panel per landmark set.

use fif_report::figure::{Series, line_charts};
use fif_report::line::LineChart;

use super::predictor::{Population, Row};
use super::report::{Analysed, predictors};
use crate::harness::{Ctx, HarnessError, Result};

/// The figure stem of `kind` (`roc`, `inliers`) for a condition and population.
pub fn stem(kind: &str, condition: &str, population: Population) -> String {
    format!("predictive_{kind}_{condition}_{}", population.name())
}

/// At most `n` points of `curve`, evenly spaced, its ends kept.
fn thin(curve: Vec<(f64, f64)>, n: usize) -> Vec<(f64, f64)> {
    if curve.len() <= n {
        return curve;
    }
    let step = (curve.len() - 1) as f64 / (n - 1) as f64;
    (0..n)
        .map(|k| curve[((k as f64 * step).round() as usize).min(curve.len() - 1)])
        .collect()
}

/// The median of the second coordinate per decile of the first, `(decile 1-10, median)`; views
/// with equal values share their mid-rank's decile (a decile without views is NaN, a gap).
fn deciles(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut bins: Vec<Vec<f64>> = vec![Vec::new(); 10];
    let mut start = 0;
    while start < v.len() {
        let end = (start..v.len())
            .find(|&k| v[k].0.to_bits() != v[start].0.to_bits())
            .unwrap_or(v.len());
        let mid = (start + end - 1) as f64 / 2.0;
        let bin = ((10.0 * (mid + 0.5) / v.len() as f64) as usize).min(9);
        bins[bin].extend(v[start..end].iter().map(|p| p.1));
        start = end;
    }
    bins.into_iter()
        .enumerate()
        .map(|(d, mut b)| {
            b.sort_by(f64::total_cmp);
            let med = if b.is_empty() {
                f64::NAN
            } else {
                crate::quantile(&b, 0.5)
            };
            ((d + 1) as f64, med)
        })
        .collect()
}

/// Draws both figures of every analysed condition and population.
pub fn draw(rows: &[Row], analysed: &[Analysed], ctx: &Ctx<'_, super::Predictive>) -> Result<()> {
    let fig = |e: fif_report::ReportError| HarnessError::Experiment(e.to_string());
    for a in analysed {
        let s = &a.sample;
        let title = |set: &str, what: &str| {
            format!(
                "{what}, {} / {set}, {} views",
                a.condition,
                a.population.name()
            )
        };
        let roc: Vec<LineChart> = s
            .sets
            .iter()
            .enumerate()
            .map(|(k, set)| {
                let series: Vec<Series> = s
                    .predictors
                    .iter()
                    .enumerate()
                    .map(|(p, pred)| Series {
                        name: pred.label(),
                        points: thin(s.roc(k, p), 300),
                    })
                    .collect();
                LineChart::new(
                    &title(set, "ROC of registration success"),
                    "false-positive rate (failed views predicted to register)",
                    "true-positive rate (registered views predicted to register)",
                    &series,
                )
            })
            .collect();
        line_charts(
            &ctx.layout.figure(&stem("roc", &a.condition, a.population)),
            &roc,
        )
        .map_err(fig)?;
        let inl: Vec<LineChart> = s
            .sets
            .iter()
            .map(|set| {
                let series: Vec<Series> = predictors(ctx.config)
                    .iter()
                    .filter_map(|pred| {
                        let col = pred.column()?;
                        let v: Vec<(f64, f64)> = rows
                            .iter()
                            .filter(|r| {
                                r.condition == a.condition
                                    && r.population == a.population
                                    && &r.landmarks == set
                                    && r.inside
                                    && r.get(col).is_finite()
                            })
                            .map(|r| (r.get(col), r.inliers as f64))
                            .collect();
                        let points = deciles(v);
                        Some(Series {
                            name: pred.label(),
                            points,
                        })
                    })
                    .collect();
                LineChart::new(
                    &title(set, "Inliers against the predictor"),
                    "decile of the predictor's value (1 = lowest tenth of the views)",
                    "median RANSAC inliers",
                    &series,
                )
            })
            .collect();
        line_charts(
            &ctx.layout
                .figure(&stem("inliers", &a.condition, a.population)),
            &inl,
        )
        .map_err(fig)?;
    }
    Ok(())
}
