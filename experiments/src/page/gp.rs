//! The GP-hyperparameter section of the results page: the shipped fits beside the authors'.

use std::fmt::Write as _;
use std::path::Path;

use super::verdict;

/// The section (from the shipped GP files, not from the results folder).
pub fn section(_dir: &Path) -> Result<String, String> {
    let mut s = String::new();
    s.push_str("## GP hyperparameters (Sec. IV-B; fitted by `fif-gp`, `just fit-gp`)\n\n");
    s.push_str("Median over 1000 random landmarks of the per-landmark maximum-marginal-likelihood fit (noise fixed at 1e-10, sigmoid k_s = 15, alpha = 45 deg), beside the authors' GPy fits.\n\n| N_s | length scale (ours) | length scale (authors) | variance (ours) | variance (authors) |\n|---|---|---|---|---|\n");
    let mut gp_ok = true;
    for (n, l, v) in crate::paper::GP_HYPERPARAMETERS {
        match fif_core::GpParams::shipped(n) {
            Ok(p) => {
                gp_ok &= (p.length_scale - l).abs() <= 0.05 * l;
                let _ = writeln!(
                    s,
                    "| {n} | {:.4} | {l:.4} | {:.4} | {v:.4} |",
                    p.length_scale, p.variance
                );
            }
            Err(e) => {
                gp_ok = false;
                let _ = writeln!(s, "| {n} | {e} | {l} | - | {v} |");
            }
        }
    }
    let _ = writeln!(
        s,
        "\nRule: every fitted length scale within 5 % of the authors'. {}\n",
        verdict(gp_ok)
    );

    Ok(s)
}
