//! The timing section of the results page: our table, the speed-up over the point cloud, the rule.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use crate::page::{load, run_line, verdict};

/// The results-page section of `timing`, from `dir/timing/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## Time and memory (Table `tb:sim_complexity`)\n\n");
    match std::fs::read_to_string(dir.join("timing").join("table.md")) {
        Ok(md) => {
            s.push_str("Ours (median over repetitions, per query; builds use both cores):\n\n");
            s.push_str(&md);
            if let Some(t) = load(dir, "timing") {
                let (maps, metrics, med) = (
                    t.str_column("map").map_err(|e| e.to_string())?,
                    t.str_column("metric").map_err(|e| e.to_string())?,
                    t.f64_column("median_us").map_err(|e| e.to_string())?,
                );
                let find = |m: &str, k: &str| {
                    (0..maps.len())
                        .find(|&i| maps[i] == m && metrics[i] == k)
                        .map(|i| med[i])
                };
                let pc = |k: &str| find("PC", k).unwrap_or(f64::NAN);
                let mut all_faster = true;
                s.push_str("\nSpeed-up of each field query over the point cloud (same run):\n\n| map | fim | det | mineig | trace |\n|---|---|---|---|---|\n");
                let mut seen = Vec::new();
                for m in maps.iter().filter(|m| *m != "PC") {
                    if seen.contains(m) {
                        continue;
                    }
                    seen.push(m.clone());
                    let mut row = format!("| {m} |");
                    for k in ["fim", "det", "mineig", "trace"] {
                        match find(m, k) {
                            Some(v) if v.is_finite() => {
                                let r = pc(k) / v;
                                all_faster &= r > 1.0;
                                let _ = write!(row, " {}x |", f(r));
                            }
                            _ => row.push_str(" - |"),
                        }
                    }
                    s.push_str(&row);
                    s.push('\n');
                }
                let _ = writeln!(
                    s,
                    "\nClaim: every field answers faster than the point cloud. Rule: every ratio above 1. {}\n\
                     Note: our point cloud is an efficient loop (no `std::set`), so these ratios are smaller than the paper's (97 us per PC query there).\n",
                    verdict(all_faster)
                );
            }
            s.push_str(&run_line(dir, "timing"));
            s.push_str("\n\n");
        }
        Err(_) => s.push_str("Not run yet (`just timing`).\n\n"),
    }

    Ok(s)
}
