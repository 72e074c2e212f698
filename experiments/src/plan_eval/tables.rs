//! The per-run and per-cell tables of the localization.

use serde::{Deserialize, Serialize};

use super::config::Config;
use super::run::Row;
use crate::interval::{Interval, RunCount, rate};

/// One run (a row of `localization.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// Scene condition.
    pub condition: String,
    /// Configuration.
    pub config: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// Seed (0 for trajopt).
    pub seed: u64,
    /// Views localized.
    pub views: u64,
    /// Failed views.
    pub failures: u64,
    /// Failed views at each sensitivity floor (`;`-separated, in the config's order).
    pub failures_at: String,
    /// Failure rate (%).
    pub failure_rate_pct: f64,
    /// Median position error of the accepted views (m).
    pub median_position_error_m: f64,
    /// Median rotation error of the accepted views (deg).
    pub median_rotation_error_deg: f64,
    /// Mean registration time per view (s).
    pub seconds_per_view: f64,
}

/// One cell of Table `tb:rrt_fail_rate` (or its trajectory analogue), pooled over seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellRow {
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// Scene condition.
    pub condition: String,
    /// Landmark set.
    pub landmarks: String,
    /// Configuration.
    pub config: String,
    /// Map variant.
    pub map: String,
    /// Runs with views.
    pub runs: u64,
    /// Views.
    pub views: u64,
    /// Pooled failure rate (%).
    pub failure_rate_pct: f64,
    /// 95 % interval, lower end (cluster bootstrap over runs).
    pub ci_lo: f64,
    /// 95 % interval, upper end.
    pub ci_hi: f64,
    /// Pooled failure rate at each sensitivity floor (`floor:rate`, `;`-separated).
    pub sensitivity: String,
}

fn same_run(a: &Row, b: &Row) -> bool {
    a.planner == b.planner
        && a.condition == b.condition
        && a.config == b.config
        && a.landmarks == b.landmarks
        && a.map == b.map
        && a.seed == b.seed
}

/// Consecutive rows of one run (the harness keeps a case's rows together).
fn runs(rows: &[Row]) -> Vec<&[Row]> {
    rows.chunk_by(same_run).collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    crate::median_iqr(&v).0
}

fn floors(r: &Row) -> Vec<bool> {
    r.failure_at
        .split(';')
        .filter(|s| !s.is_empty())
        .map(|s| s == "1")
        .collect()
}

/// `localization.csv`.
pub fn per_run(rows: &[Row]) -> Vec<RunRow> {
    runs(rows)
        .into_iter()
        .map(|run| {
            let r0 = &run[0];
            let n = run.len() as u64;
            let fails = run.iter().filter(|r| r.failure).count() as u64;
            let k = floors(r0).len();
            let at: Vec<String> = (0..k)
                .map(|j| {
                    run.iter()
                        .filter(|r| floors(r).get(j) == Some(&true))
                        .count()
                        .to_string()
                })
                .collect();
            let ok: Vec<&Row> = run.iter().filter(|r| r.rejected_by == "none").collect();
            RunRow {
                planner: r0.planner.clone(),
                condition: r0.condition.clone(),
                config: r0.config.clone(),
                landmarks: r0.landmarks.clone(),
                map: r0.map.clone(),
                seed: r0.seed,
                views: n,
                failures: fails,
                failures_at: at.join(";"),
                failure_rate_pct: 100.0 * fails as f64 / n.max(1) as f64,
                median_position_error_m: median(ok.iter().map(|r| r.position_error_m).collect()),
                median_rotation_error_deg: median(
                    ok.iter().map(|r| r.rotation_error_deg).collect(),
                ),
                seconds_per_view: run.iter().map(|r| r.seconds).sum::<f64>() / n.max(1) as f64,
            }
        })
        .collect()
}

/// The runs' counts at the main floor (`None`) or sensitivity floor `j`.
pub fn counts(runs: &[&RunRow], floor: Option<usize>) -> Vec<RunCount> {
    runs.iter()
        .map(|r| RunCount {
            failures: match floor {
                None => r.failures,
                Some(j) => r
                    .failures_at
                    .split(';')
                    .nth(j)
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(0),
            },
            views: r.views,
        })
        .collect()
}

/// `failure_rates.csv`: per (planner, condition, landmarks, config, map), in row order.
pub fn failure_rates(rows: &[Row], config: &Config) -> Vec<CellRow> {
    let per = per_run(rows);
    let mut keys: Vec<[String; 5]> = Vec::new();
    for r in &per {
        let k = [
            r.planner.clone(),
            r.condition.clone(),
            r.landmarks.clone(),
            r.config.clone(),
            r.map.clone(),
        ];
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .enumerate()
        .map(|(i, k)| {
            let sel: Vec<&RunRow> = per
                .iter()
                .filter(|r| {
                    [&r.planner, &r.condition, &r.landmarks, &r.config, &r.map]
                        == [&k[0], &k[1], &k[2], &k[3], &k[4]]
                })
                .collect();
            let seed = config.bootstrap_seed.wrapping_add(i as u64);
            let main: Interval = rate(&counts(&sel, None), config.bootstrap_resamples, seed);
            let sens: Vec<String> = config
                .sensitivity_inliers
                .iter()
                .enumerate()
                .map(|(j, n)| format!("{n}:{:.1}", crate::interval::pooled(&counts(&sel, Some(j)))))
                .collect();
            let [planner, condition, landmarks, cfg, map] = k;
            CellRow {
                planner,
                condition,
                landmarks,
                config: cfg,
                map,
                runs: sel.len() as u64,
                views: sel.iter().map(|r| r.views).sum(),
                failure_rate_pct: main.value,
                ci_lo: main.lo,
                ci_hi: main.hi,
                sensitivity: sens.join(";"),
            }
        })
        .collect()
}
