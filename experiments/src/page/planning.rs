//! The planning section of the results page (Section VI-B), per scene condition: the maps'
//! landmark counts, the calibration rule, the RRT* failure rates with 95 % intervals beside the
//! paper's Table `tb:rrt_fail_rate`, inert runs, and one rule per planning claim of the paper.
//! Every rule was written before the run (issue 16): a difference "reproduced" only where its
//! 95 % cluster-bootstrap interval lies entirely on the paper's side of zero, "not reproduced"
//! where it lies entirely on the other side, "inconclusive" where it holds zero.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;

use super::run_line;
use crate::interval::{Interval, RunCount};
use crate::paper::{RRT_FAIL_RATE, warehouse_landmarks};
use crate::planning::MapVariant;

fn strs(t: &Table, name: &str) -> Vec<String> {
    t.str_column(name).unwrap_or_default()
}

fn nums(t: &Table, name: &str) -> Vec<f64> {
    t.f64_column(name).unwrap_or_default()
}

/// One localized run of `localization.csv`.
struct Run {
    planner: String,
    condition: String,
    config: String,
    landmarks: String,
    map: String,
    count: RunCount,
}

fn load_runs(dir: &Path) -> Option<Vec<Run>> {
    let t = Table::read_csv(&dir.join("planning").join("localization.csv")).ok()?;
    let cond = t.str_column("condition").ok()?;
    let (p, c, l, m) = (
        strs(&t, "planner"),
        strs(&t, "config"),
        strs(&t, "landmarks"),
        strs(&t, "map"),
    );
    let (v, f) = (nums(&t, "views"), nums(&t, "failures"));
    let n = [p.len(), c.len(), l.len(), m.len(), v.len(), f.len()]
        .into_iter()
        .fold(cond.len(), usize::min);
    Some(
        (0..n)
            .map(|i| Run {
                planner: p[i].clone(),
                condition: cond[i].clone(),
                config: c[i].clone(),
                landmarks: l[i].clone(),
                map: m[i].clone(),
                count: RunCount {
                    failures: f[i] as u64,
                    views: v[i] as u64,
                },
            })
            .collect(),
    )
}

fn is_info(map: &str) -> bool {
    map != "No Info"
}

/// Section VI-B.
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## Planning in the warehouse (Section VI-B)\n\n");
    s.push_str(
        "Our procedural warehouse replaces the paper's Unreal scene in two conditions: `paper-like`\n\
         (plain walls, ceiling and concrete floor, texture on the cargo, 5 m aisles for the paper's\n\
         2 m robot radius, a survey of forward-looking passes; frozen before any information-aware\n\
         planner ran) and `dense` (noise texture on every surface, 3 m aisles, 0.8 m radius).\n\
         COLMAP (pycolmap 4.2.1, one thread) maps each from known poses and localizes the planned\n\
         views against the SfM model of the run's landmark set (r2-a20 or r1-a30, as the paper's two\n\
         models); a view fails when it is not accepted (30 inliers, ratio 0.25) or is off by more than\n\
         0.5 m / 10 deg. RRT* views: the path's vertices and states at most 4 m apart between them.\n\
         Pipeline: `just map-warehouse`, `just rrt`, `just trajopt`, `just plan-eval`.\n\n",
    );
    analysis_plan(&mut s)?;
    warehouse(dir, &mut s);
    calibration(dir, &mut s);
    let Some(runs) = load_runs(dir) else {
        s.push_str(
            "_The localization of the planned runs has not been run on this protocol (no \
             `results/planning/localization.csv` with a `condition` column)._\n\n",
        );
        return Ok(s);
    };
    // The paper-like condition first (the paper's protocol), then the others by name.
    let mut conds: Vec<String> = runs.iter().map(|r| r.condition.clone()).collect();
    conds.sort_by_key(|c| (c != "paper-like", c.clone()));
    conds.dedup();
    for cond in &conds {
        let _ = writeln!(s, "### Condition `{cond}`\n");
        let here: Vec<&Run> = runs.iter().filter(|r| &r.condition == cond).collect();
        let owned: Vec<Run> = here
            .iter()
            .map(|r| Run {
                planner: r.planner.clone(),
                condition: r.condition.clone(),
                config: r.config.clone(),
                landmarks: r.landmarks.clone(),
                map: r.map.clone(),
                count: r.count,
            })
            .collect();
        rrt_table(dir, cond, &owned, &mut s);
        claims(dir, cond, &mut s);
    }
    for cond in ["paper-like", "dense"] {
        if !conds.iter().any(|c| c == cond) {
            let _ = writeln!(
                s,
                "_Condition `{cond}` has not been run on this protocol: no localized runs of it in \
                 `results/planning/localization.csv`._\n"
            );
        }
    }
    planned_claims(dir, &mut s);
    s.push_str(&run_line(&dir.join("planning"), "rrt"));
    s.push('\n');
    s.push_str(&run_line(&dir.join("planning"), "trajopt"));
    s.push('\n');
    s.push_str(&run_line(dir, "planning"));
    s.push_str("\n\n");
    Ok(s)
}

/// The analysis plan's paragraph: where it is, its version and commit, what it fixes, and that
/// the tables below predate it (issue 24: the recomputation under the plan comes after it).
fn analysis_plan(s: &mut String) -> Result<(), String> {
    let plan = crate::analysis_plan::AnalysisPlan::shipped()?;
    let commit = std::process::Command::new("git")
        .args(["log", "-1", "--format=%h %cs", "--"])
        .arg(crate::analysis_plan::PLAN_FILE)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "not committed".into());
    let _ = writeln!(
        s,
        "**Analysis plan** (`{}`, version {}, commit {commit}): fixed before the recomputation it \
         governs. The unit is the problem (setting x landmark set x seed), resampled within its \
         stratum jointly for every map (a paired, stratified bootstrap, {} resamples, seed {}); an \
         RRT* run without a path counts as a failed task, the paper's way (excluded, X) is shown \
         beside it; {} comparisons per condition under Holm at a familywise {}; sensitivities \
         ({}) are shown, never deciding. The claims and the task-level RRT* table below are \
         recomputed under it by `just planning-analysis` (`planning_analysis`, its run line \
         below) from the committed per-run rows; **those rows predate the plan** (computed by \
         the commits their run lines name, before the plan was written), so the plan fixes the \
         analysis, not the data. The pooled tables beside the paper's are the paper's way.\n",
        crate::analysis_plan::PLAN_FILE,
        plan.version,
        plan.bootstrap.resamples,
        plan.bootstrap.seed,
        plan.family_size(),
        plan.claims.familywise_alpha,
        plan.sensitivity
            .iter()
            .map(|x| x.id.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

fn warehouse(dir: &Path, s: &mut String) {
    let Ok(t) = Table::read_csv(&dir.join("warehouse").join("summary.csv")) else {
        s.push_str("_The warehouse has not been mapped (`just map-warehouse`)._\n\n");
        return;
    };
    let (c, set, n, share) = (
        strs(&t, "condition"),
        strs(&t, "set"),
        nums(&t, "landmarks"),
        nums(&t, "share_of_first"),
    );
    let (views, colmap) = (nums(&t, "views"), nums(&t, "colmap_s"));
    s.push_str("| condition | set | landmarks | paper | share of r2-a20 | views | COLMAP s |\n");
    s.push_str("|---|---|---|---|---|---|---|\n");
    for i in 0..c.len().min(set.len()).min(n.len()) {
        let paper = warehouse_landmarks(&set[i]).map_or("-".into(), |p| format!("{p:.0}"));
        // The share is of the first exported set; the model's `all` row is not a set.
        let share = match set[i].as_str() {
            "all" => "-".to_string(),
            _ => format!("{:.0} %", 100.0 * share.get(i).copied().unwrap_or(f64::NAN)),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.0} | {paper} | {share} | {:.0} | {:.0} |",
            c[i],
            set[i],
            n[i],
            views.get(i).copied().unwrap_or(f64::NAN),
            colmap.get(i).copied().unwrap_or(f64::NAN),
        );
    }
    // The target of issue 16 for the paper-like map, fixed before the calibration.
    let find = |cond: &str, name: &str| {
        (0..c.len())
            .find(|&i| c[i] == cond && set[i] == name)
            .map(|i| n[i])
    };
    if let (Some(a), Some(b)) = (find("paper-like", "r2-a20"), find("paper-like", "r1-a30")) {
        let met = (2500.0..=5000.0).contains(&a) && (0.3..=0.6).contains(&(b / a));
        let _ = writeln!(
            s,
            "\nTarget for the paper-like map (r2-a20 within 2,500-5,000 points, r1-a30 within 30-60 % \
             of it): {a:.0} points and {:.0} %: **{}**. Top views: `figures/exp_mapping_paper_like.png`, \
             `figures/exp_mapping.png`.\n",
            100.0 * b / a,
            if met { "met" } else { "not met" }
        );
    }
}

fn paper_rrt(landmarks: &str, config: &str, map: &str) -> String {
    let col = MapVariant::PAPER.iter().position(|m| *m == map);
    RRT_FAIL_RATE
        .iter()
        .find(|r| r.0 == landmarks && r.1 == config)
        .and_then(|r| col.map(|c| r.2[c]))
        .map_or("-".into(), |v| {
            format!("{:.0}{}", v.rate, if v.no_path { "X" } else { "" })
        })
}

fn no_path(dir: &Path, cond: &str, lm: &str, config: &str, map: &str) -> (usize, usize) {
    let Ok(t) = Table::read_csv(&dir.join("planning").join("rrt").join("summary.csv")) else {
        return (0, 0);
    };
    let (c, l, g, m, f) = (
        strs(&t, "condition"),
        strs(&t, "landmarks"),
        strs(&t, "config"),
        strs(&t, "map"),
        strs(&t, "found"),
    );
    let n = c.len().min(l.len()).min(g.len()).min(m.len()).min(f.len());
    let sel: Vec<usize> = (0..n)
        .filter(|&i| {
            c[i] == cond
                && (lm.is_empty() || l[i] == lm)
                && (config.is_empty() || g[i] == config)
                && m[i] == map
        })
        .collect();
    let none = sel.iter().filter(|&&i| f[i] != "true").count();
    (none, sel.len())
}

/// The cells' failure rates with their intervals as plan_eval computed them once
/// (`planning/failure_rates.csv`), keyed by planner, condition, landmark set, setting and map:
/// the page shows these, never an interval of its own.
fn cell_intervals(dir: &Path) -> std::collections::BTreeMap<[String; 5], Interval> {
    let Ok(t) = Table::read_csv(&dir.join("planning").join("failure_rates.csv")) else {
        return Default::default();
    };
    let cols = ["planner", "condition", "landmarks", "config", "map"].map(|c| strs(&t, c));
    let (v, lo, hi) = (
        nums(&t, "failure_rate_pct"),
        nums(&t, "ci_lo"),
        nums(&t, "ci_hi"),
    );
    let n = cols
        .iter()
        .map(Vec::len)
        .chain([v.len(), lo.len(), hi.len()])
        .min()
        .unwrap_or(0);
    (0..n)
        .map(|i| {
            let key = [0, 1, 2, 3, 4].map(|c| cols[c][i].clone());
            let iv = Interval {
                value: v[i],
                lo: lo[i],
                hi: hi[i],
            };
            (key, iv)
        })
        .collect()
}

fn rrt_table(dir: &Path, cond: &str, runs: &[Run], s: &mut String) {
    let rrt: Vec<&Run> = runs.iter().filter(|r| r.planner == "rrt").collect();
    if rrt.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "RRT* failure rate (%, pooled over seeds, [95 % cluster-bootstrap interval over runs]; \
         `X n/m`: n of m seeds found no path, the paper's X, which in the authors' script means no \
         exact solution; paper's value after `/`):\n"
    );
    let maps: Vec<&str> = MapVariant::PAPER
        .iter()
        .copied()
        .filter(|m| rrt.iter().any(|r| r.map == *m) || no_path(dir, cond, "", "", m).1 > 0)
        .collect();
    let _ = writeln!(s, "| landmarks | config | {} |", maps.join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(maps.len()));
    let mut cells: Vec<(String, String)> = Vec::new();
    for r in &rrt {
        let k = (r.landmarks.clone(), r.config.clone());
        if !cells.contains(&k) {
            cells.push(k);
        }
    }
    let intervals = cell_intervals(dir);
    for (lm, cfg) in &cells {
        let _ = write!(s, "| {lm} | {cfg} |");
        for m in &maps {
            let ran = rrt
                .iter()
                .any(|r| &r.landmarks == lm && &r.config == cfg && r.map == *m);
            let key = ["rrt", cond, lm.as_str(), cfg.as_str(), m].map(String::from);
            let shown = match (ran, intervals.get(&key)) {
                (false, _) => "-".to_string(),
                (true, Some(iv)) => iv.show(0),
                (true, None) => "(not in failure_rates.csv)".to_string(),
            };
            let (x, n) = no_path(dir, cond, lm, cfg, m);
            let xs = if x > 0 {
                format!(" X {x}/{n}")
            } else {
                String::new()
            };
            let _ = write!(s, " {shown}{xs} / {} |", paper_rrt(lm, cfg, m));
        }
        s.push('\n');
    }
    s.push('\n');
}

/// The calibration of the paper-like condition (`just calibrate`, run before any
/// information-aware planner): No Info's failure rate per RRT* setting, pooled over the landmark
/// sets, against the rule fixed in issue 16.
fn calibration(dir: &Path, s: &mut String) {
    let Ok(t) = Table::read_csv(&dir.join("calibration").join("failure_rates.csv")) else {
        s.push_str("_The paper-like calibration (`just calibrate`) has not been run._\n\n");
        return;
    };
    let (cond, map, cfg) = (strs(&t, "condition"), strs(&t, "map"), strs(&t, "config"));
    let (views, rate) = (nums(&t, "views"), nums(&t, "failure_rate_pct"));
    let mut settings: Vec<(String, f64, f64)> = Vec::new();
    let n = [map.len(), cfg.len(), views.len(), rate.len()]
        .into_iter()
        .fold(cond.len(), usize::min);
    for i in 0..n {
        if cond[i] != "paper-like" || map[i] != "No Info" {
            continue;
        }
        let fails = rate[i] * views[i] / 100.0;
        match settings.iter_mut().find(|x| x.0 == cfg[i]) {
            Some(x) => {
                x.1 += fails;
                x.2 += views[i];
            }
            None => settings.push((cfg[i].clone(), fails, views[i])),
        }
    }
    let high = settings.iter().filter(|x| x.1 >= 0.4 * x.2).count();
    let list: Vec<String> = settings
        .iter()
        .map(|x| format!("{} {:.0} %", x.0, 100.0 * x.1 / x.2.max(1.0)))
        .collect();
    let _ = writeln!(
        s,
        "Calibration (`just calibrate`, run before any information-aware planner; rule fixed in \
         advance: No Info fails at least 40 % of its views in at least two of the three RRT* \
         settings, pooled over both landmark sets): {}: {high} of {}: **{}**.\n",
        list.join(", "),
        settings.len(),
        if high >= 2 { "met" } else { "not met" }
    );
}

fn claims(dir: &Path, cond: &str, s: &mut String) {
    no_path_claim(dir, cond, s);
    speed_claims(dir, cond, s);
    inert_runs(dir, cond, s);
    identical_runs(dir, cond, s);
}

/// The analysis plan's claims and task-level table (`planning_analysis`'s section, made from
/// its rows), with its run line.
fn planned_claims(dir: &Path, s: &mut String) {
    let folder = dir.join("planning").join("analysis");
    s.push_str("### The claims under the analysis plan\n\n");
    match std::fs::read_to_string(folder.join(crate::planning_analysis::ANALYSIS_MD)) {
        Ok(text) => s.push_str(&text),
        Err(_) => s.push_str(
            "_The statistics step has not been run on these rows (`just planning-analysis`)._\n\n",
        ),
    }
    s.push_str(&run_line(&dir.join("planning"), "analysis"));
    s.push_str("\n\n");
}

fn no_path_claim(dir: &Path, cond: &str, s: &mut String) {
    let counts: Vec<(&str, usize, usize)> = MapVariant::PAPER
        .iter()
        .map(|m| {
            let (x, n) = no_path(dir, cond, "", "", m);
            (*m, x, n)
        })
        .filter(|c| c.2 > 0)
        .collect();
    if counts.is_empty() {
        return;
    }
    let best_pc = counts
        .iter()
        .filter(|c| c.0.starts_with("PC-"))
        .map(|c| c.1)
        .max()
        .unwrap_or(0);
    let best_other = counts
        .iter()
        .filter(|c| !c.0.starts_with("PC-"))
        .map(|c| c.1)
        .max()
        .unwrap_or(0);
    let verdict = match best_pc.cmp(&best_other) {
        std::cmp::Ordering::Greater => "reproduced",
        std::cmp::Ordering::Less => "not reproduced",
        std::cmp::Ordering::Equal => "inconclusive (tie)",
    };
    let list: Vec<String> = counts
        .iter()
        .map(|c| format!("{} {}/{}", c.0, c.1, c.2))
        .collect();
    let _ = writeln!(
        s,
        "RRT* runs without a path (rule: a point-cloud variant has more than every other map): {}: \
         **{verdict}**.\n",
        list.join(", ")
    );
}

fn mean_of(t: &Table, cond: &str, map: &str, col: &str) -> Option<f64> {
    let (c, m, v) = (strs(t, "condition"), strs(t, "map"), nums(t, col));
    let sel: Vec<f64> = (0..c.len().min(m.len()).min(v.len()))
        .filter(|&i| c[i] == cond && m[i] == map && v[i].is_finite())
        .map(|i| v[i])
        .collect();
    (!sel.is_empty()).then(|| sel.iter().sum::<f64>() / sel.len() as f64)
}

fn speed_claims(dir: &Path, cond: &str, s: &mut String) {
    let p = dir.join("planning");
    if let Ok(t) = Table::read_csv(&p.join("rrt").join("summary.csv"))
        && let (Some(pc), Some(gp)) = (
            mean_of(&t, cond, "PC-det", "info_query_us"),
            mean_of(&t, cond, "GP-det", "info_query_us"),
        )
    {
        let r = pc / gp;
        let _ = writeln!(
            s,
            "RRT* information query: PC-det {pc:.1} us, GP-det {gp:.2} us, {r:.0}x (rule: at least \
             10x): **{}**.\n",
            if r >= 10.0 {
                "reproduced"
            } else {
                "not reproduced"
            }
        );
    }
    if let Ok(t) = Table::read_csv(&p.join("trajopt").join("summary.csv")) {
        if let (Some(pc), Some(gp)) = (
            mean_of(&t, cond, "PC-det", "time_per_evaluation_ms"),
            mean_of(&t, cond, "GP-det", "time_per_evaluation_ms"),
        ) {
            let r = pc / gp;
            let _ = writeln!(
                s,
                "Trajectory optimisation per cost evaluation: PC-det {pc:.1} ms, GP-det {gp:.2} ms, \
                 {r:.0}x (rule: at least 10x): **{}**.\n",
                if r >= 10.0 {
                    "reproduced"
                } else {
                    "not reproduced"
                }
            );
        }
        quad_trace_time(&t, cond, s);
        if let (Some(pc), Some(gp)) = (
            mean_of(&t, cond, "PC-det", "iterations"),
            mean_of(&t, cond, "GP-det", "iterations"),
        ) {
            let _ = writeln!(
                s,
                "Point-cloud runs terminate early (rule: PC-det's mean iterations below GP-det's): \
                 {pc:.1} vs {gp:.1}: **{}**.\n",
                if pc < gp {
                    "reproduced"
                } else {
                    "not reproduced"
                }
            );
        }
    }
}

/// The paper's "about 2x" for Quad-trace-0.5 against No Info is total optimisation time: the
/// plan's rule (`claims.descriptive.quad_trace_time`) compares that, with the time per
/// evaluation as a second, descriptive row.
fn quad_trace_time(t: &Table, cond: &str, s: &mut String) {
    let Ok(plan) = crate::analysis_plan::AnalysisPlan::shipped() else {
        return;
    };
    let [lo, hi] = plan.claims.descriptive.quad_trace_time.range;
    let ratio = |col: &str| {
        Some(mean_of(t, cond, "Quad-trace-0.5", col)? / mean_of(t, cond, "No Info", col)?)
    };
    if let Some(r) = ratio("time_s") {
        let _ = writeln!(
            s,
            "Quad-trace-0.5 vs No Info, total optimisation time: {r:.2}x (the paper: about 2x; \
             rule: {lo}-{hi}x): **{}**.{}\n",
            if (lo..=hi).contains(&r) {
                "reproduced"
            } else {
                "not reproduced"
            },
            ratio("time_per_evaluation_ms")
                .map(|e| format!(" Per cost evaluation (descriptive): {e:.2}x."))
                .unwrap_or_default()
        );
    }
}

fn inert_runs(dir: &Path, cond: &str, s: &mut String) {
    let p = dir.join("planning");
    for (planner, what) in [
        ("rrt", "the threshold never refused a state"),
        (
            "trajopt",
            "the information cost was zero before and after; the plan asks for zero at every evaluation, which these runs did not record",
        ),
    ] {
        let Ok(t) = Table::read_csv(&p.join(planner).join("summary.csv")) else {
            continue;
        };
        let (c, m, inert) = (strs(&t, "condition"), strs(&t, "map"), strs(&t, "inert"));
        let mut parts = Vec::new();
        for map in MapVariant::PAPER.iter().filter(|m| is_info(m)) {
            let sel: Vec<usize> = (0..c.len().min(m.len()).min(inert.len()))
                .filter(|&i| c[i] == cond && m[i] == *map)
                .collect();
            if sel.is_empty() {
                continue;
            }
            let n = sel.iter().filter(|&&i| inert[i] == "true").count();
            parts.push(format!("{map} {n}/{}", sel.len()));
        }
        if !parts.is_empty() {
            let _ = writeln!(s, "Inert {planner} runs ({what}): {}.\n", parts.join(", "));
        }
    }
}

/// The runs whose states are No Info's plan of the same problem (the analysis plan's
/// definition: [`crate::analysis_plan::RunKinds::identical`]), per planner and map, from the run
/// folders' paths. Unlike inert runs these are the geometry-only plan whatever the threshold did.
fn identical_runs(dir: &Path, cond: &str, s: &mut String) {
    let Ok(plan) = crate::analysis_plan::AnalysisPlan::shipped() else {
        return;
    };
    let layout = crate::layout::Layout::reading(dir);
    for (planner, stem) in [("rrt", "body_path"), ("trajopt", "body")] {
        let Ok(t) = Table::read_csv(&layout.planning(planner).join("summary.csv")) else {
            continue;
        };
        let (c, conf, lm, m) = (
            strs(&t, "condition"),
            strs(&t, "config"),
            strs(&t, "landmarks"),
            strs(&t, "map"),
        );
        let seeds = strs(&t, "seed");
        let states = |i: usize, map: MapVariant| {
            let key = crate::layout::RunKey {
                experiment: planner.into(),
                condition: cond.into(),
                config: conf[i].clone(),
                landmarks: lm[i].clone(),
                map,
                seed: seeds.get(i).and_then(|v| v.parse().ok()),
            };
            crate::run_files::read_states(&layout.run_dir(&key), stem)
        };
        let mut parts = Vec::new();
        for label in MapVariant::PAPER.iter().filter(|m| is_info(m)) {
            let Ok(map) = MapVariant::parse(label) else {
                continue;
            };
            let rows: Vec<usize> = (0..c.len().min(m.len()).min(conf.len()).min(lm.len()))
                .filter(|&i| c[i] == cond && m[i] == *label)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let n = rows
                .iter()
                .filter(|&&i| {
                    plan.runs
                        .identical(&states(i, map), &states(i, MapVariant::NoInfo))
                })
                .count();
            parts.push(format!("{label} {n}/{}", rows.len()));
        }
        if !parts.is_empty() {
            let _ = writeln!(
                s,
                "Identical {planner} runs (every state's position and yaw within {:e} of No \
                 Info's plan of the same problem: the geometry-only plan, whatever the threshold \
                 did): {}.\n",
                plan.runs.identical_tolerance,
                parts.join(", ")
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_section_reads_boolean_and_numeric_columns_and_never_panics_on_short_tables() {
        let dir = std::env::temp_dir().join(format!("fif-page-planning-{}", std::process::id()));
        let rrt = dir.join("planning").join("rrt");
        std::fs::create_dir_all(&rrt).unwrap();
        std::fs::write(
            rrt.join("summary.csv"),
            "condition,config,landmarks,map,seed,found,inert,info_query_us\n\
             paper-like,top,r2-a20,PC-det,0,false,false,900.0\n\
             paper-like,top,r2-a20,GP-det,0,true,true,3.0\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("planning").join("localization.csv"),
            "planner,condition,config,landmarks,map,seed,views,failures\n\
             rrt,paper-like,top,r2-a20,GP-det,0,10,2\n",
        )
        .unwrap();
        let s = section(&dir).unwrap();
        assert!(s.contains("X 1/1"), "{s}");
        assert!(s.contains("PC-det 1/1"), "{s}");
        assert!(s.contains("GP-det 1/1"), "inert count: {s}");
        assert!(s.contains("300x"), "query speed ratio: {s}");
        // A summary without the columns gives a section, not a panic.
        std::fs::write(rrt.join("summary.csv"), "condition\npaper-like\n").unwrap();
        assert!(section(&dir).is_ok());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn identical_runs_compare_position_and_yaw_with_no_infos_plan_of_the_same_problem() {
        let dir = crate::testdir::TestDir::new("page-identical");
        let results = dir.path().join("results");
        let layout = crate::layout::Layout::reading(&results);
        std::fs::create_dir_all(layout.planning("rrt")).unwrap();
        std::fs::write(
            layout.planning("rrt").join("summary.csv"),
            "condition,config,landmarks,map,seed\n\
             paper-like,top,r2-a20,No Info,0\n\
             paper-like,top,r2-a20,GP-det,0\n\
             paper-like,top,r2-a20,GP-trace,0\n",
        )
        .unwrap();
        let path = |map: MapVariant, yaw: f64| {
            let key = crate::layout::RunKey {
                experiment: "rrt".into(),
                condition: "paper-like".into(),
                config: "top".into(),
                landmarks: "r2-a20".into(),
                map,
                seed: Some(0),
            };
            let d = layout.run_dir(&key);
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(
                d.join("body_path.csv"),
                format!("i,x,y,z,yaw\n0,1.0,2.0,2.0,0.5\n1,5.0,2.0,2.0,{yaw}\n"),
            )
            .unwrap();
        };
        path(MapVariant::NoInfo, 0.25);
        path(MapVariant::parse("GP-det").unwrap(), 0.25);
        // The same x-y path with another heading: not identical.
        path(MapVariant::parse("GP-trace").unwrap(), 1.25);
        let mut s = String::new();
        identical_runs(&results, "paper-like", &mut s);
        assert!(
            s.contains("GP-det 1/1") && s.contains("GP-trace 0/1"),
            "{s}"
        );
    }
}
