//! The smoothness section of the results page: roughness per curve and the claim's rule.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::table::format_number;

use crate::page::{load, run_line, verdict};

/// The results-page section of `smoothness`, from `dir/smoothness/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## Smoothness (Fig. `cont_motion_info`)\n\n");
    match load(dir, "smoothness") {
        Some(t) => {
            s.push_str("Roughness = total variation of the first difference of the normalised metric along the trajectory (0 for a straight line; a unit step adds 2). Figures: `figures/cont_motion_info_*.png`.\n\n| map | trajectory | metric | roughness | largest jump |\n|---|---|---|---|---|\n");
            let (maps, traj, metrics) = (
                t.str_column("map").map_err(|e| e.to_string())?,
                t.str_column("trajectory").map_err(|e| e.to_string())?,
                t.str_column("metric").map_err(|e| e.to_string())?,
            );
            let (rough, jump) = (
                t.f64_column("roughness").map_err(|e| e.to_string())?,
                t.f64_column("max_jump").map_err(|e| e.to_string())?,
            );
            for i in 0..maps.len() {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} |",
                    maps[i],
                    traj[i],
                    metrics[i],
                    f(rough[i]),
                    f(jump[i])
                );
            }
            let mut smoother = true;
            for i in 0..maps.len() {
                if maps[i].starts_with("G-") && metrics[i] == "det" {
                    let pc = (0..maps.len())
                        .find(|&j| maps[j] == "PC" && traj[j] == traj[i] && metrics[j] == "det")
                        .map(|j| rough[j])
                        .unwrap_or(f64::NAN);
                    smoother &= rough[i] < pc;
                }
            }
            let _ = writeln!(
                s,
                "\nClaim: the GP fields' det is smoother than the point cloud's along both trajectories. Rule: lower roughness for every GP map. {}\n",
                verdict(smoother)
            );
            s.push_str(&run_line(dir, "smoothness"));
            s.push_str("\n\n");
        }
        None => s.push_str("Not run yet (`just smoothness`).\n\n"),
    }

    Ok(s)
}
