//! The optimal-views section of the results page: angle medians, the claims' rules, the
//! N_s trend and the steep-view counts of the paper's failure case (f), all from the summaries.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use crate::page::{Checks, load, run_line, verdict};

/// The summary columns the section reads.
pub struct Summary {
    maps: Vec<String>,
    metrics: Vec<String>,
    med: Vec<f64>,
    p25: Vec<f64>,
    p75: Vec<f64>,
    steep: Vec<f64>,
    pc_steep: Vec<f64>,
}

impl Summary {
    /// The summary of `dir/optimal_views/`, if it was run.
    pub fn load(dir: &Path) -> Option<Result<Self, String>> {
        load(dir, "optimal_views").map(|t| Self::of(&t))
    }

    fn of(t: &Table) -> Result<Self, String> {
        let s = |c: &str| t.str_column(c).map_err(|e| e.to_string());
        let f = |c: &str| t.f64_column(c).map_err(|e| e.to_string());
        Ok(Self {
            maps: s("map")?,
            metrics: s("metric")?,
            med: f("median_deg")?,
            p25: f("p25_deg")?,
            p75: f("p75_deg")?,
            steep: f("steep_pct")?,
            pc_steep: f("pc_steep_pct")?,
        })
    }

    fn row(&self, map: &str, metric: &str) -> Option<usize> {
        (0..self.maps.len()).find(|&i| self.maps[i] == map && self.metrics[i] == metric)
    }

    /// The median angle of `map` with `metric`.
    pub fn median(&self, map: &str, metric: &str) -> Option<f64> {
        self.row(map, metric).map(|i| self.med[i])
    }

    /// The range of the medians of the maps starting with `prefix`, over `metrics`.
    pub fn median_range(&self, prefix: &str, metrics: &[&str]) -> Option<[f64; 2]> {
        fif_report::axis::data_range(
            (0..self.maps.len())
                .filter(|&i| {
                    self.maps[i].starts_with(prefix) && metrics.contains(&self.metrics[i].as_str())
                })
                .map(|i| self.med[i]),
        )
    }

    /// The steep shares (%) of `map` and of the point cloud with `metric` at the random positions.
    pub fn row_steep(&self, map: &str, metric: &str) -> Option<(f64, f64)> {
        self.row(map, metric)
            .map(|i| (self.steep[i], self.pc_steep[i]))
    }

    /// Whether the paper's v_alpha pattern holds: 0.8 beats 0.5 with det and mineig, 0.5 beats
    /// 0.8 with the trace (`None` without both quadratic maps).
    pub fn v_alpha_pattern(&self) -> Option<bool> {
        let m = |map: &str, k: &str| self.median(map, k);
        let (a, b) = ("Q-I-0.8", "Q-I-0.5");
        Some(
            m(a, "det")? < m(b, "det")?
                && m(a, "mineig")? < m(b, "mineig")?
                && m(b, "trace")? < m(a, "trace")?,
        )
    }
}

/// The results-page section of `optimal_views`, from `dir/optimal_views/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::from("## Optimal views (Figs. `sim_orient_boxplot`, `sim_viz`)\n\n");
    let Some(d) = Summary::load(dir) else {
        s.push_str("Not run yet (`just optimal-views`).\n\n");
        return Ok(s);
    };
    let d = d?;
    let _ = writeln!(
        s,
        "Angle between the optical axis maximising each metric on the field and on the point cloud (median, p25 to p75), axes sampled to about 0.15 deg (the paper's 10 deg grid floors its error at the grid step); \"steep\": the share of positions whose optimal view is more than {:.0} deg from horizontal (closer to vertical than to horizontal). Figures: {} (Tukey boxes: whiskers at the most extreme angle within 1.5 IQR of the box, outliers as circles).\n",
        fif_report::quiver::STEEP_DEG,
        crate::figure_names::listing("optimal_views")
    );
    s.push_str("| map | det (deg) | mineig (deg) | trace (deg) | steep det / mineig / trace (%) |\n|---|---|---|---|---|\n");
    let mut seen: Vec<&String> = Vec::new();
    for m in &d.maps {
        if seen.contains(&m) {
            continue;
        }
        seen.push(m);
        let mut row = format!("| {m} |");
        let mut steep = Vec::new();
        for k in ["det", "mineig", "trace"] {
            match d.row(m, k) {
                Some(i) => {
                    let _ = write!(
                        row,
                        " {} ({} to {}) |",
                        f(d.med[i]),
                        f(d.p25[i]),
                        f(d.p75[i])
                    );
                    steep.push(format!("{:.0}", d.steep[i]));
                }
                None => {
                    row.push_str(" - |");
                    steep.push("-".into());
                }
            }
        }
        let _ = writeln!(s, "{row} {} |", steep.join(" / "));
    }
    let pc_steep: Vec<String> = ["det", "mineig", "trace"]
        .iter()
        .map(|k| {
            d.row(&d.maps[0], k)
                .map_or("-".into(), |i| format!("{:.0}", d.pc_steep[i]))
        })
        .collect();
    let _ = writeln!(
        s,
        "| PC (reference) | 0 | 0 | 0 | {} |",
        pc_steep.join(" / ")
    );
    let best = |prefix: &str, k: &str| d.median_range(prefix, &[k]).map(|r| r[0]);
    // The rule needs both metrics with a GP and a quadratic map each; without them it is not run.
    let compared: Option<Vec<bool>> = ["det", "mineig"]
        .iter()
        .map(|k| best("G-", k).zip(best("Q-", k)).map(|(g, q)| g < q))
        .collect();
    let gp_better = Checks::all(compared.unwrap_or_default());
    let _ = writeln!(
        s,
        "\nClaim: the GP fields pick optimal views closer to the point cloud's than the quadratic fields (det, smallest eigenvalue). Rule: the best GP median is below the best quadratic median for both. {}\n",
        gp_better.verdict()
    );
    if let Some(ok) = d.v_alpha_pattern() {
        let _ = writeln!(
            s,
            "Claim: v_alpha = 0.8 beats 0.5 with det and the smallest eigenvalue, but 0.5 beats 0.8 with the trace. Rule: the three median comparisons hold. {}\n",
            verdict(ok)
        );
    }
    samples_claim(&d, &mut s);
    super::failure_case::section(dir, &d, &mut s)?;
    s.push_str(&run_line(dir, "optimal_views"));
    s.push_str("\n\n");
    Ok(s)
}

/// The claim on the number of GP samples (the gain saturates around N_s = 70), from the det
/// medians.
fn samples_claim(d: &Summary, s: &mut String) {
    let f = |v: f64| format_number(v, 2);
    let series: Vec<(usize, f64)> = [30usize, 50, 70, 100, 120, 150]
        .iter()
        .filter_map(|n| d.median(&format!("G-I-{n}"), "det").map(|v| (*n, v)))
        .collect();
    let line: Vec<String> = series
        .iter()
        .map(|(n, v)| format!("N_s {n}: {}", f(*v)))
        .collect();
    let at = |n: usize| series.iter().find(|p| p.0 == n).map(|p| p.1);
    let (Some(a), Some(b), Some(c)) = (at(30), at(70), at(150)) else {
        return;
    };
    let _ = writeln!(
        s,
        "Claim: more GP samples give better optimal views, saturating around N_s = 70. det medians: {}. From N_s 30 to 70 the median falls by {} deg, from 70 to 150 by {} deg. Rule: it falls from 30 to 70, and from 70 to 150 by less than half as much. {}\n",
        line.join(", "),
        f(a - b),
        f(b - c),
        verdict(a > b && (b - c) < 0.5 * (a - b))
    );
}
