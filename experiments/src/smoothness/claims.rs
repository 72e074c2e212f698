//! The smoothness section of the results page: roughness per curve under both normalisations,
//! the measure's definition beside the paper's claim, and the claim's rule.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use crate::page::{Checks, load, run_line};

/// The summary columns the section reads.
struct Summary {
    maps: Vec<String>,
    traj: Vec<String>,
    metrics: Vec<String>,
    rough: Vec<f64>,
    jump: Vec<f64>,
    log_rough: Vec<f64>,
    nonpositive: Vec<f64>,
}

impl Summary {
    fn of(t: &Table) -> Result<Self, String> {
        let s = |c: &str| t.str_column(c).map_err(|e| e.to_string());
        let f = |c: &str| t.f64_column(c).map_err(|e| e.to_string());
        Ok(Self {
            maps: s("map")?,
            traj: s("trajectory")?,
            metrics: s("metric")?,
            rough: f("roughness")?,
            jump: f("max_jump")?,
            log_rough: f("log_roughness")?,
            nonpositive: f("nonpositive")?,
        })
    }

    /// The point cloud's row for the curve of row `i`.
    fn pc_of(&self, i: usize) -> Option<usize> {
        (0..self.maps.len()).find(|&j| {
            self.maps[j] == "PC"
                && self.traj[j] == self.traj[i]
                && self.metrics[j] == self.metrics[i]
        })
    }

    /// The range over the maps picked by `pick` of the point cloud's roughness divided by the
    /// map's (`log`: under the log normalisation, leaving out curves with values <= 0), over
    /// every trajectory and metric.
    fn ratio_range(&self, log: bool, pick: &dyn Fn(&str) -> bool) -> Option<[f64; 2]> {
        let r = if log { &self.log_rough } else { &self.rough };
        let whole = |i: usize| !log || self.nonpositive[i] == 0.0;
        let ratios = (0..self.maps.len())
            .filter(|&i| self.maps[i] != "PC" && pick(&self.maps[i]) && whole(i))
            .filter_map(|i| self.pc_of(i).filter(|&j| whole(j)).map(|j| r[j] / r[i]));
        fif_report::axis::data_range(ratios)
    }
}

/// The ratio ranges `(all fields linear, GP fields linear, all fields log, GP fields log)` of
/// the summary in `dir` (for the page and the README's highlights).
pub fn smoother_ranges(dir: &Path) -> Option<[[f64; 2]; 4]> {
    let s = Summary::of(&load(dir, "smoothness")?).ok()?;
    let all = |_: &str| true;
    let gp = |m: &str| m.starts_with("G-");
    Some([
        s.ratio_range(false, &all)?,
        s.ratio_range(false, &gp)?,
        s.ratio_range(true, &all)?,
        s.ratio_range(true, &gp)?,
    ])
}

/// "2.1x to 75.2x".
pub fn ratio_text(r: [f64; 2]) -> String {
    format!("{:.1}x to {:.1}x", r[0], r[1])
}

/// The results-page section of `smoothness`, from `dir/smoothness/` (a "not run yet" line without data).
pub fn section(dir: &Path) -> Result<String, String> {
    let f = |v: f64| format_number(v, 2);
    let mut s = String::new();
    s.push_str("## Smoothness (Fig. `cont_motion_info`)\n\n");
    let Some(t) = load(dir, "smoothness") else {
        s.push_str("Not run yet (`just smoothness`).\n\n");
        return Ok(s);
    };
    let d = Summary::of(&t)?;
    s.push_str("The paper's claim (Sec. VI-A, Smoothness): \"while the overall trend from the FIFs are similar to the point cloud, the results from the FIFs are obviously smoother\"; it plots the determinant normalised to 0-1 and says no more. Our measure of it: **roughness** = sum over the samples of |y(i+1) - 2 y(i) + y(i-1)| of the curve y normalised to [0, 1], the total variation of its first difference (0 for a straight line; a unit step adds 2), summed over the windows whose three values exist. Two normalisations: the paper's (the authors normalise the log of the metric: ln y to [0, 1]; values <= 0 have no log and are left out, column \"<= 0\") and ours (y itself to [0, 1]). ");
    let _ = writeln!(
        s,
        "Figures: {}, the paper's normalisation in the upper panel, ours in the lower.\n",
        crate::figure_names::listing("smoothness")
    );
    s.push_str("| map | trajectory | metric | roughness, log normalisation (paper's) | roughness, linear (ours) | largest jump, linear | <= 0 |\n|---|---|---|---|---|---|---|\n");
    for i in 0..d.maps.len() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            d.maps[i],
            d.traj[i],
            d.metrics[i],
            f(d.log_rough[i]),
            f(d.rough[i]),
            f(d.jump[i]),
            d.nonpositive[i]
        );
    }
    let gp_smoother = |r: &[f64]| {
        Checks::all(
            (0..d.maps.len())
                .filter(|&i| d.maps[i].starts_with("G-") && d.metrics[i] == "det")
                .map(|i| d.pc_of(i).is_some_and(|j| r[i] < r[j])),
        )
        .verdict()
    };
    let _ = writeln!(
        s,
        "\nClaim: the GP fields' det is smoother than the point cloud's along both trajectories. Rule: lower roughness for every GP map. Linear normalisation: {}; log normalisation: {}.\n",
        gp_smoother(&d.rough),
        gp_smoother(&d.log_rough)
    );
    if let Some([all, gp, log_all, log_gp]) = smoother_ranges(dir) {
        let _ = writeln!(
            s,
            "Point-cloud roughness over field roughness, every trajectory and metric: linear {} (GP fields {}); log {} (GP fields {}; curves with values <= 0 left out).\n",
            ratio_text(all),
            ratio_text(gp),
            ratio_text(log_all),
            ratio_text(log_gp)
        );
    }
    s.push_str(&run_line(dir, "smoothness"));
    s.push_str("\n\n");
    Ok(s)
}
