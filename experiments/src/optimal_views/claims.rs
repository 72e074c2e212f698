//! The optimal-views section of the results page: angle medians and the claims' rules.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use crate::page::{load, run_line, verdict};

/// The results-page section of `optimal_views`, from `dir/optimal_views/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## Optimal views (Fig. `sim_orient_boxplot`)\n\n");
    match load(dir, "optimal_views") {
        Some(t) => {
            s.push_str("Angle between the optical axis maximising each metric on the field and on the point cloud (median, p25 to p75), axes sampled to about 0.15 deg (the paper's 10 deg grid floors its error at the grid step). Figures: `figures/sim_orient_boxplot_{det,mineig,trace}.png`, top views `figures/sim_viz_*.png`.\n\n");
            let (maps, metrics) = (
                t.str_column("map").map_err(|e| e.to_string())?,
                t.str_column("metric").map_err(|e| e.to_string())?,
            );
            let (med, p25, p75) = (
                t.f64_column("median_deg").map_err(|e| e.to_string())?,
                t.f64_column("p25_deg").map_err(|e| e.to_string())?,
                t.f64_column("p75_deg").map_err(|e| e.to_string())?,
            );
            s.push_str("| map | det (deg) | mineig (deg) | trace (deg) |\n|---|---|---|---|\n");
            let mut seen: Vec<&String> = Vec::new();
            for m in &maps {
                if seen.contains(&m) {
                    continue;
                }
                seen.push(m);
                let mut row = format!("| {m} |");
                for k in ["det", "mineig", "trace"] {
                    match (0..maps.len()).find(|&i| &maps[i] == m && metrics[i] == k) {
                        Some(i) => {
                            let _ =
                                write!(row, " {} ({} to {}) |", f(med[i]), f(p25[i]), f(p75[i]));
                        }
                        None => row.push_str(" - |"),
                    }
                }
                s.push_str(&row);
                s.push('\n');
            }
            let best = |prefix: &str, k: &str| {
                (0..maps.len())
                    .filter(|&i| maps[i].starts_with(prefix) && metrics[i] == k)
                    .map(|i| med[i])
                    .fold(f64::INFINITY, f64::min)
            };
            let gp_better = ["det", "mineig"]
                .iter()
                .all(|k| best("G-", k) < best("Q-", k));
            let _ = writeln!(
                s,
                "\nClaim: the GP fields pick optimal views closer to the point cloud's than the quadratic fields (det, smallest eigenvalue). Rule: the best GP median is below the best quadratic median for both. {}\n",
                verdict(gp_better)
            );
            let get = |m: &str, k: &str| {
                (0..maps.len())
                    .find(|&i| maps[i] == m && metrics[i] == k)
                    .map(|i| med[i])
            };
            quadratic_and_samples_claims(&get, &mut s);
            s.push_str(&run_line(dir, "optimal_views"));
            s.push_str("\n\n");
        }
        None => s.push_str("Not run yet (`just optimal-views`).\n\n"),
    }

    Ok(s)
}

/// The claims on v_alpha (0.8 against 0.5) and on the number of GP samples, from `get(map,
/// metric)`, the median angle.
fn quadratic_and_samples_claims(get: &dyn Fn(&str, &str) -> Option<f64>, s: &mut String) {
    let f = |v: f64| format_number(v, 2);
    if let (Some(a), Some(b), Some(c), Some(d), Some(e), Some(g)) = (
        get("Q-I-0.8", "det"),
        get("Q-I-0.5", "det"),
        get("Q-I-0.8", "mineig"),
        get("Q-I-0.5", "mineig"),
        get("Q-I-0.5", "trace"),
        get("Q-I-0.8", "trace"),
    ) {
        let _ = writeln!(
            s,
            "Claim: v_alpha = 0.8 beats 0.5 with det and the smallest eigenvalue, but 0.5 beats 0.8 with the trace. Rule: the three median comparisons hold. {}\n",
            verdict(a < b && c < d && e < g)
        );
    }
    let gp_series: Vec<(usize, f64)> = [30usize, 50, 70, 100, 120, 150]
        .iter()
        .filter_map(|n| get(&format!("G-I-{n}"), "det").map(|v| (*n, v)))
        .collect();
    if gp_series.len() >= 3 {
        let line: Vec<String> = gp_series
            .iter()
            .map(|(n, v)| format!("N_s {n}: {}", f(*v)))
            .collect();
        let _ = writeln!(
            s,
            "More GP samples, det medians: {}. The paper says the gain saturates around N_s = 70; here it keeps decreasing slowly (our axes are sampled finely, the paper's 10 deg grid floors the error).\n",
            line.join(", ")
        );
    }
}
