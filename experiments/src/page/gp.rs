//! The GP-hyperparameter section of the results page: the shipped fits beside the authors'.

use std::fmt::Write as _;
use std::path::Path;

use super::verdict;

/// The largest relative difference (%) of a shipped length scale to the authors' (`None` when
/// a shipped file is missing).
pub fn max_length_scale_diff_pct() -> Option<f64> {
    crate::paper::GP_HYPERPARAMETERS
        .iter()
        .map(|(n, l, _)| {
            fif_core::GpParams::shipped(*n)
                .ok()
                .map(|p| 100.0 * (p.length_scale - l).abs() / l)
        })
        .try_fold(0.0f64, |m, d| d.map(|d| m.max(d)))
}

/// The section (from the shipped GP files, not from the results folder).
pub fn section(_dir: &Path) -> Result<String, String> {
    let mut s = String::new();
    s.push_str("## GP hyperparameters (Sec. IV-B; fitted by `fif-gp`, `just fit-gp`)\n\n");
    let setting = fif_core::GpParams::shipped(70).map_or_else(
        |e| e.to_string(),
        |p| {
            format!(
                "{} (noise fixed at {:e}, sigmoid k_s = {}, alpha = {} deg)",
                p.source.as_deref().unwrap_or("shipped fit"),
                p.noise,
                p.k_s,
                p.hfov_deg
            )
        },
    );
    let _ = writeln!(
        s,
        "Per-landmark maximum-marginal-likelihood fits, {setting}, beside the authors' GPy fits.\n\n| N_s | length scale (ours) | length scale (authors) | variance (ours) | variance (authors) |\n|---|---|---|---|---|"
    );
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
    let diff = max_length_scale_diff_pct().map_or("-".into(), |d| format!("{d:.2} %"));
    let _ = writeln!(
        s,
        "\nLargest length-scale difference: {diff}. Rule: every fitted length scale within 5 % of the authors'. {}\n",
        verdict(gp_ok)
    );

    Ok(s)
}
