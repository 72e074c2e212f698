//! The OMPL cross-check of the results page (issue 16, item 6): our RRT* against OMPL's on the
//! No Info problem of the paper-like warehouse, same state space, validity, range and wall-time
//! budget (`tools/ompl_compare.py`, `just ompl-compare`). Reads
//! `ompl_comparison/comparison.csv` (one row per setting, budget and planner, with the ratio of
//! mean costs ours / OMPL, its bootstrap 95 % interval over seeds and the rule's verdict); the
//! per-run rows are in `summary.csv` beside it, the machine and load in `summary.md`.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;

const DIR: &str = "ompl_comparison";

fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "-".into()
    }
}

/// The section ("not run" without `comparison.csv`).
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from(
        "## Cross-check: our RRT* against OMPL's (No Info, paper-like warehouse; issue 16)\n\n",
    );
    let Ok(t) = Table::read_csv(&dir.join(DIR).join("comparison.csv")) else {
        s.push_str("Not run (`just ompl-compare`).\n\n");
        return Ok(s);
    };
    let col = |name: &str| t.str_column(name).map_err(|e| e.to_string());
    let f = |name: &str| t.f64_column(name).map_err(|e| e.to_string());
    let (setting, planner, verdict) = (col("setting")?, col("planner")?, col("verdict")?);
    let (budget, found, runs) = (f("budget_s")?, f("found")?, f("runs")?);
    let (median, mean, samples) = (f("median_cost")?, f("mean_cost")?, f("median_samples")?);
    let (ratio, lo, hi) = (f("ratio")?, f("ratio_lo")?, f("ratio_hi")?);
    s.push_str(
        "The geometry-only problem planned by both with the same state space (R^3 x SO(2), cost \
         |dp| + 0.5 |dyaw|), validity (the 0.2 m ESDF above the 2 m radius), edge resolution, \
         range and wall-time budget; OMPL's checker is a Python callback, so it draws fewer \
         samples in the same time. Rule (fixed before the run): our mean cost at most 10 % above \
         OMPL's, by the 95 % bootstrap interval of the ratio over seeds; `ours[k_rrt=0.0]` \
         (no k-nearest cap on the rewiring set) is a diagnostic, not the configured planner. \
         Machine, load, findings and the planners' remaining differences: \
         `results/ompl_comparison/summary.md`.\n\n\
         | setting | budget (s) | planner | found | median cost | mean cost | median samples | ours / OMPL (95 % CI) | verdict |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for i in 0..setting.len() {
        // OMPL's rows carry no ratio; ours and its diagnostic variants do.
        let ours = planner[i] != "ompl";
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}/{} | {} | {} | {} | {} | {} |",
            setting[i],
            budget[i],
            planner[i],
            found[i],
            runs[i],
            num(median[i], 2),
            num(mean[i], 2),
            num(samples[i], 0),
            if ours {
                format!(
                    "{} [{}, {}]",
                    num(ratio[i], 3),
                    num(lo[i], 3),
                    num(hi[i], 3)
                )
            } else {
                String::new()
            },
            match planner[i].as_str() {
                "ours" => verdict[i].clone(),
                "ompl" => String::new(),
                _ => format!("diagnostic ({})", verdict[i]),
            },
        );
    }
    s.push('\n');
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testdir::TestDir;

    #[test]
    fn the_section_says_not_run_without_data_and_prints_the_rows_with_it() {
        let dir = TestDir::new("page-ompl");
        assert!(section(dir.path()).unwrap().contains("Not run"));
        std::fs::create_dir_all(dir.path().join(DIR)).unwrap();
        std::fs::write(
            dir.path().join(DIR).join("comparison.csv"),
            "setting,budget_s,planner,runs,found,median_cost,mean_cost,median_samples,median_vertices,ratio,ratio_lo,ratio_hi,verdict\n\
             top,5,ours,5,5,48.7,49.1,206565,94421,1.069,1.059,1.080,within 10 %\n\
             top,5,ours[k_rrt=0.0],5,5,46.1,46.1,133656,60915,1.004,1.001,1.006,within 10 %\n\
             top,5,ompl,5,4,45.9,45.9,26957,12894,,,,\n",
        )
        .unwrap();
        let s = section(dir.path()).unwrap();
        assert!(s.contains("| top | 5 | ours | 5/5 | 48.70 | 49.10 | 206565 | 1.069 [1.059, 1.080] | within 10 % |"), "{s}");
        assert!(s.contains("| diagnostic (within 10 %) |"), "{s}");
        assert!(
            s.contains("| top | 5 | ompl | 4/5 | 45.90 | 45.90 | 26957 |  |  |"),
            "{s}"
        );
    }
}
