//! The RRT* budget study (issue 24, the analysis plan's `[budget]`): the paper-like *bottom*
//! setting, where the runs without a path are, planned again with No Info, PC-det and GP-det at
//! several time budgets (`results/planning/budget/<seconds>s/`, each the `rrt` experiment's own
//! tables under its own output root). The section says, per budget, how many runs found a path and
//! what they found, and whether the count rule of the main tables ("a point-cloud variant has the
//! most runs without a path") holds at every budget.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fif_report::Table;

use super::run_line;

/// One budget's runs: `(landmarks, map, found, cost, first solution s, vertices)`.
struct Run {
    landmarks: String,
    map: String,
    found: bool,
    cost: f64,
    first_s: f64,
    vertices: f64,
}

/// The budget folders under `dir/planning/budget/`, by budget (seconds).
fn budgets(dir: &Path) -> Vec<(f64, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(dir.join("planning").join("budget")) else {
        return Vec::new();
    };
    let mut out: Vec<(f64, PathBuf)> = entries
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            let s: f64 = name.strip_suffix('s')?.parse().ok()?;
            Some((s, e.path()))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

fn runs(folder: &Path) -> Vec<Run> {
    let Ok(t) = Table::read_csv(&folder.join("summary.csv")) else {
        return Vec::new();
    };
    let strs = |c: &str| t.str_column(c).unwrap_or_default();
    let nums = |c: &str| t.f64_column(c).unwrap_or_default();
    let (lm, map, found) = (strs("landmarks"), strs("map"), strs("found"));
    let (cost, first, vertices) = (nums("cost"), nums("first_solution_s"), nums("vertices"));
    let n = [
        lm.len(),
        map.len(),
        found.len(),
        cost.len(),
        first.len(),
        vertices.len(),
    ]
    .into_iter()
    .min()
    .unwrap_or(0);
    (0..n)
        .map(|i| Run {
            landmarks: lm[i].clone(),
            map: map[i].clone(),
            found: found[i] == "true",
            cost: cost[i],
            first_s: first[i],
            vertices: vertices[i],
        })
        .collect()
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn show(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// Whether a point-cloud map has more runs without a path than every other map (the main
/// tables' rule), with the counts.
fn most_no_path_is_point_cloud(runs: &[Run], maps: &[String]) -> (bool, String) {
    let lost = |m: &str| runs.iter().filter(|r| r.map == m && !r.found).count();
    let pc_max = maps
        .iter()
        .filter(|m| m.starts_with("PC-"))
        .map(|m| lost(m))
        .max()
        .unwrap_or(0);
    let other_max = maps
        .iter()
        .filter(|m| !m.starts_with("PC-"))
        .map(|m| lost(m))
        .max()
        .unwrap_or(0);
    let counts: Vec<String> = maps
        .iter()
        .map(|m| {
            let n = runs.iter().filter(|r| r.map == *m).count();
            format!("{m} {}/{n}", lost(m))
        })
        .collect();
    (pc_max > other_max, counts.join(", "))
}

/// The page's section (empty when the study has not been run).
pub fn section(dir: &Path) -> Result<String, String> {
    let studied = budgets(dir);
    if studied.is_empty() {
        return Ok(String::new());
    }
    let mut s = String::from(
        "### RRT* budget study (paper-like *bottom*, No Info / PC-det / GP-det, 5 seeds)\n\n\
         The main runs plan for 15 s where the paper plans for 500 s. The *bottom* setting, where \
         every run without a path is, planned again at each budget below (the same landmark sets, \
         seeds and planner; each budget's runs on this machine one after the other, two at a \
         time). Per landmark set and map: runs that found a path, their mean path cost (RRT*'s cost: length plus the weighted yaw change), the mean \
         time to the first solution and the mean tree size. The localization of these paths is \
         not run, so the failure-rate claims are not recomputed per budget.\n\n\
         | budget | landmarks | map | found | path cost | first solution (s) | vertices |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let mut verdicts = Vec::new();
    for (budget, folder) in &studied {
        let rs = runs(folder);
        let mut maps: Vec<String> = Vec::new();
        let mut sets: Vec<String> = Vec::new();
        for r in &rs {
            if !maps.contains(&r.map) {
                maps.push(r.map.clone());
            }
            if !sets.contains(&r.landmarks) {
                sets.push(r.landmarks.clone());
            }
        }
        for set in &sets {
            for m in &maps {
                let here: Vec<&Run> = rs
                    .iter()
                    .filter(|r| r.landmarks == *set && r.map == *m)
                    .collect();
                let found: Vec<&&Run> = here.iter().filter(|r| r.found).collect();
                let col = |f: fn(&Run) -> f64| found.iter().map(|r| f(r)).collect::<Vec<f64>>();
                let _ = writeln!(
                    s,
                    "| {budget:.0} s | {set} | {m} | {}/{} | {} | {} | {} |",
                    found.len(),
                    here.len(),
                    show(mean(&col(|r| r.cost)), 2),
                    show(mean(&col(|r| r.first_s)), 2),
                    show(mean(&col(|r| r.vertices)), 0)
                );
            }
        }
        let (holds, counts) = most_no_path_is_point_cloud(&rs, &maps);
        verdicts.push((*budget, holds, counts));
    }
    s.push('\n');
    for (budget, holds, counts) in &verdicts {
        let _ = writeln!(
            s,
            "At {budget:.0} s, runs without a path: {counts}; a point-cloud map has the most: {}.\n",
            if *holds { "yes" } else { "no" }
        );
    }
    let all_same = verdicts.windows(2).all(|w| w[0].1 == w[1].1);
    let _ = writeln!(
        s,
        "The count rule's verdict {} with the budget over {}.\n",
        if all_same {
            "does not change"
        } else {
            "changes"
        },
        verdicts
            .iter()
            .map(|v| format!("{:.0} s", v.0))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (budget, folder) in &studied {
        let name = folder
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let line = run_line(&dir.join("planning").join("budget"), &name);
        if !line.is_empty() {
            let _ = writeln!(s, "{budget:.0} s: {line}\n");
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_section_counts_no_path_runs_per_budget_and_says_whether_the_rule_moves() {
        let dir = crate::testdir::TestDir::new("page-budget");
        let results = dir.path().join("results");
        let write = |budget: &str, pc_found: &str| {
            let f = results.join("planning").join("budget").join(budget);
            std::fs::create_dir_all(&f).unwrap();
            std::fs::write(
                f.join("summary.csv"),
                format!(
                    "landmarks,map,found,cost,first_solution_s,vertices\n\
                     r2-a20,No Info,true,45.5,0.1,1000\n\
                     r2-a20,PC-det,{pc_found},50.0,3.0,100\n\
                     r2-a20,GP-det,true,47.0,1.0,500\n"
                ),
            )
            .unwrap();
        };
        write("15s", "false");
        write("60s", "true");
        let s = section(&results).unwrap();
        assert!(s.contains("| 15 s | r2-a20 | PC-det | 0/1 | - |"), "{s}");
        assert!(
            s.contains("| 60 s | r2-a20 | PC-det | 1/1 | 50.00 |"),
            "{s}"
        );
        assert!(s.contains("At 15 s, runs without a path: No Info 0/1, PC-det 1/1, GP-det 0/1; a point-cloud map has the most: yes."), "{s}");
        assert!(
            s.contains("At 60 s") && s.contains("has the most: no."),
            "{s}"
        );
        assert!(s.contains("verdict changes with the budget"), "{s}");
        // Not run: no section.
        assert_eq!(section(&dir.path().join("nothing")).unwrap(), "");
    }
}
