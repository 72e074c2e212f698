//! The accuracy section of the results page: our medians beside the paper's, with the rule.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use fif_core::ModelSpec;

use crate::page::{Checks, run_line};

/// The results-page section of `accuracy`, from `dir/accuracy/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## FIM accuracy (Table `tb:sim_fim_acc`)\n\n");
    let layout = crate::layout::Layout::reading(dir);
    let rows = crate::harness::table::read_if_written(&layout, &super::tables::SUMMARY)
        .map_err(|e| e.to_string())?;
    match rows {
        Some(rows) => {
            s.push_str("Median relative Frobenius difference (eq. `fim_rel_diff`) to the exact point-cloud FIM, in percent (p25 to p75).\n\n| map | ours, nearest | paper | ours, trilinear vs the FIM at the pose |\n|---|---|---|---|\n");
            let (mut gp, mut quad) = (Checks::default(), Checks::default());
            for r in rows.iter().filter(|r| r.at == "nearest") {
                let tri = rows
                    .iter()
                    .find(|t| t.map == r.map && t.at == "trilinear")
                    .map_or(f64::NAN, |t| t.median_pct);
                let _ = writeln!(
                    s,
                    "| {} | {} ({} to {}) | {} | {} |",
                    r.map,
                    f(r.median_pct),
                    f(r.p25_pct),
                    f(r.p75_pct),
                    f(r.paper_median_pct),
                    f(tri)
                );
                if r.paper_median_pct.is_finite() {
                    let family = r.map.parse::<crate::MapName>()?.spec;
                    match family {
                        ModelSpec::Gp { .. } => {
                            gp.check((r.median_pct - r.paper_median_pct).abs() <= 1.5)
                        }
                        ModelSpec::Quadratic { .. } => quad.check(
                            (r.median_pct - r.paper_median_pct).abs() <= 0.25 * r.paper_median_pct,
                        ),
                        _ => {}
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
