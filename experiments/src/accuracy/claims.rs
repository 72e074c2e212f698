//! The accuracy section of the results page: our medians beside the paper's, with the rule.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use crate::page::{Checks, load, run_line};

/// The results-page section of `accuracy`, from `dir/accuracy/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## FIM accuracy (Table `tb:sim_fim_acc`)\n\n");
    match load(dir, "accuracy") {
        Some(t) => {
            let (maps, ats) = (
                t.str_column("map").map_err(|e| e.to_string())?,
                t.str_column("at").map_err(|e| e.to_string())?,
            );
            let (med, p25, p75) = (
                t.f64_column("median_pct").map_err(|e| e.to_string())?,
                t.f64_column("p25_pct").map_err(|e| e.to_string())?,
                t.f64_column("p75_pct").map_err(|e| e.to_string())?,
            );
            let paper = t
                .f64_column("paper_median_pct")
                .map_err(|e| e.to_string())?;
            s.push_str("Median relative Frobenius difference (eq. `fim_rel_diff`) to the exact point-cloud FIM, in percent (p25 to p75).\n\n| map | ours, nearest | paper | ours, trilinear vs the FIM at the pose |\n|---|---|---|---|\n");
            let (mut gp, mut quad) = (Checks::default(), Checks::default());
            for i in 0..maps.len() {
                if ats[i] != "nearest" {
                    continue;
                }
                let tri = (0..maps.len())
                    .find(|&j| maps[j] == maps[i] && ats[j] == "trilinear")
                    .map(|j| med[j])
                    .unwrap_or(f64::NAN);
                let _ = writeln!(
                    s,
                    "| {} | {} ({} to {}) | {} | {} |",
                    maps[i],
                    f(med[i]),
                    f(p25[i]),
                    f(p75[i]),
                    f(paper[i]),
                    f(tri)
                );
                if paper[i].is_finite() {
                    if maps[i].starts_with("G-") {
                        gp.check((med[i] - paper[i]).abs() <= 1.5);
                    } else if maps[i].starts_with("Q-") {
                        quad.check((med[i] - paper[i]).abs() <= 0.25 * paper[i]);
                    }
                }
            }
            let _ = writeln!(
                s,
                "\nRule: a GP entry reproduces when its median is within 1.5 percentage points of the paper's, a quadratic entry within 25 % of it.\n\
                 GP: {}; quadratic: {}.\n",
                gp.verdict(),
                quad.verdict()
            );
            s.push_str(&run_line(dir, "accuracy"));
            s.push_str("\n\n");
        }
        None => s.push_str("Not run yet (`just accuracy`).\n\n"),
    }

    Ok(s)
}
