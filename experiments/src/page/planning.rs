//! The planning section of the results page (Section VI-B): landmarks, memory, localization
//! failure rates beside the paper's Table `tb:rrt_fail_rate`, planning time.

use std::fmt::Write as _;
use std::path::Path;

use fif_report::Table;
use fif_report::table::format_number;

use super::{load, run_line, verdict};
use crate::paper::RRT_FAIL_RATE as PAPER_RRT_FAIL;
use crate::planning::MapVariant;

/// The map slugs in the paper's column order.
fn planning_maps() -> Vec<String> {
    MapVariant::PAPER.iter().map(|l| slug(l)).collect()
}

/// Column `name` of `t` as strings, or empty.
fn strs(t: &Table, name: &str) -> Vec<String> {
    t.str_column(name).unwrap_or_default()
}

/// Column `name` of `t` as numbers, or empty.
fn nums(t: &Table, name: &str) -> Vec<f64> {
    t.f64_column(name).unwrap_or_default()
}

/// The folder name of a map label (the label itself when it is not a map variant's).
fn slug(label: &str) -> String {
    MapVariant::parse(label).map_or_else(|_| label.to_string(), |v| v.slug())
}

/// Pooled failure rate (%) of the localization rows of `planner` whose map satisfies `pick`.
fn pooled_failure(loc: &Table, planner: &str, pick: &dyn Fn(&str) -> bool) -> Option<f64> {
    let (p, m) = (strs(loc, "planner"), strs(loc, "map"));
    let (v, f) = (nums(loc, "views"), nums(loc, "failures"));
    let (mut views, mut fails) = (0.0, 0.0);
    for i in 0..p.len().min(m.len()).min(v.len()).min(f.len()) {
        if p[i] == planner && pick(&m[i]) {
            views += v[i];
            fails += f[i];
        }
    }
    (views > 0.0).then(|| 100.0 * fails / views)
}

/// Section VI-B: planning, localization failures, planning time and memory.
pub fn section(dir: &Path) -> Result<String, String> {
    let mut s = String::from("## Planning in the warehouse (Section VI-B)\n\n");
    s.push_str(
        "Our procedural warehouse replaces the paper's Unreal scene, our ray caster its renderer, and\n\
         COLMAP (pycolmap 4.2.1) maps it from known poses and localizes the planned views. Pipeline:\n\
         `just map-warehouse`, `just rrt`, `just trajopt`, `just plan-eval` (or `just reproduce`).\n\n",
    );
    landmarks_and_memory(dir, &mut s);
    let loc = Table::read_csv(&dir.join("planning").join("localization.csv")).ok();
    failure_rates(dir, loc.as_ref(), &mut s);
    trajopt_times(dir, &mut s);
    query_time_claim(dir, &mut s);
    failure_claims(loc.as_ref(), &mut s);
    s.push('\n');
    Ok(s)
}

/// The landmark sets' table and the maps' memory.
fn landmarks_and_memory(dir: &Path, s: &mut String) {
    // Landmarks and memory.
    match load(dir, "warehouse") {
        Some(t) => {
            s.push_str("### Landmarks (Table `tb:plan_sim_spec`, right part)\n\n");
            s.push_str(&t.to_markdown(1));
            s.push('\n');
            s.push_str(&run_line(dir, "warehouse"));
            s.push_str("\n\n");
        }
        None => s.push_str("Warehouse not mapped yet (`just map-warehouse`).\n\n"),
    }
    if let Ok(t) = Table::read_csv(&dir.join("planning").join("rrt").join("memory.csv")) {
        s.push_str("### Memory (Table `tb:plan_sim_spec`, left part; paper at 1 m voxels: Q-I 108 MB, Q-T 3 MB, GP-I 578 MB, GP-T 17 MB; ESDF 0.1 m 485 MB)\n\n");
        s.push_str(&t.to_markdown(2));
        s.push_str("\n\n");
    }
}

/// Table `tb:rrt_fail_rate`: ours beside the paper's, then every localized run.
fn failure_rates(dir: &Path, loc: Option<&Table>, s: &mut String) {
    // Localization failure rates.
    match loc {
        Some(loc) => {
            s.push_str(
                "### Localization failure rate of the RRT* paths (Table `tb:rrt_fail_rate`)\n\n",
            );
            s.push_str("Failure: not registered, or error above 0.5 m / 10 deg. Ours, then the paper's in parentheses (X: RRT* found no path; -: not run here).\n\n");
            s.push_str("| set | cfg. |");
            let planning_maps = planning_maps();
            for m in &planning_maps {
                let _ = write!(s, " {m} |");
            }
            s.push_str("\n|---|---|");
            s.push_str(&"---:|".repeat(planning_maps.len()));
            s.push('\n');
            let (p, c, l, m, r) = (
                strs(loc, "planner"),
                strs(loc, "config"),
                strs(loc, "landmarks"),
                strs(loc, "map"),
                nums(loc, "failure_rate_pct"),
            );
            let views = nums(loc, "views");
            for (set, cfg, paper) in PAPER_RRT_FAIL {
                let _ = write!(s, "| {set} | {cfg} |");
                for (k, map) in planning_maps.iter().enumerate() {
                    let ours = (0..p.len().min(r.len()))
                        .find(|&i| {
                            p[i] == "rrt" && c[i] == cfg && l[i] == set && slug(&m[i]) == *map
                        })
                        .map(|i| {
                            if views.get(i).is_some_and(|v| *v > 0.0) {
                                format!("{:.0}%", r[i])
                            } else {
                                "X".to_string()
                            }
                        })
                        .unwrap_or_else(|| "-".into());
                    let theirs = paper[k].map_or("X".to_string(), |v| format!("{v:.0}%"));
                    let _ = write!(s, " {ours} ({theirs}) |");
                }
                s.push('\n');
            }
            s.push('\n');
            s.push_str("All localized runs (both planners):\n\n");
            s.push_str(&loc.to_markdown(3));
            s.push('\n');
            s.push_str(&run_line(dir, "planning"));
            s.push_str("\n\nFigures: `figures/rrt_loc_acc_{pos,rot}.png`, `figures/traj_opt_acc_{pos,rot}.png` (cumulative error), `figures/rrt_vert_edges.png`, `figures/rrt_vert_top.png`, `figures/rrt_r2_a20_top.png`, `figures/traj_opt_viz.png`.\n\n");
        }
        None => s.push_str("Planned motions not localized yet (`just plan-eval`).\n\n"),
    }
}

/// Table `tb:traj_aver_iter_times`.
fn trajopt_times(dir: &Path, s: &mut String) {
    // Trajectory optimisation iterations and time.
    if let Ok(t) = Table::read_csv(
        &dir.join("planning")
            .join("trajopt")
            .join("traj_aver_iter_times.csv"),
    ) {
        s.push_str("### Trajectory optimisation: iterations and time (Table `tb:traj_aver_iter_times`)\n\n");
        s.push_str("Paper (r2-a20 / r1-a30, mean iterations and seconds): No Info 59.0 / 0.057 and 59.0 / 0.054; PC-det 12.8 / 44.49 and 9.0 / 12.68; PC-trace 17.5 / 65.74 and 16.3 / 31.10; GP-det 100.0 / 1.35 and 62.5 / 0.99; GP-trace 99.0 / 0.39 and 93.8 / 0.40; Quad-det 85.8 / 0.35 and 61.8 / 0.26; Quad-trace 90.8 / 0.13 and 79.0 / 0.12.\n\n");
        s.push_str(&t.to_markdown(3));
        s.push_str("\n\n");
    }
}

/// The planning-time claim: the fields' information queries against the point cloud's.
fn query_time_claim(dir: &Path, s: &mut String) {
    let f = |v: f64| format_number(v, 2);
    // Verdicts.
    s.push_str("### Claims\n\n");
    let rrt = Table::read_csv(&dir.join("planning").join("rrt").join("summary.csv")).ok();
    let mean_us = |pick: &dyn Fn(&str) -> bool| -> Option<f64> {
        let t = rrt.as_ref()?;
        let (m, us) = (strs(t, "map"), nums(t, "info_query_us"));
        let v: Vec<f64> = (0..m.len().min(us.len()))
            .filter(|&i| pick(&slug(&m[i])) && us[i].is_finite() && us[i] > 0.0)
            .map(|i| us[i])
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    match (
        mean_us(&|m| m.starts_with("pc-")),
        mean_us(&|m| m.starts_with("gp-")),
        mean_us(&|m| m.starts_with("quad-")),
    ) {
        (Some(pc), Some(gp), Some(q)) => {
            let _ = writeln!(
                s,
                "- **FIF at least an order of magnitude faster than the point cloud at planning time** (rule: mean information query time in RRT*, PC / FIF >= 10 for both GP and quadratic): PC {} us, GP {} us ({}x), quadratic {} us ({}x): {}.",
                f(pc),
                f(gp),
                f(pc / gp),
                f(q),
                f(pc / q),
                verdict(pc / gp >= 10.0 && pc / q >= 10.0)
            );
        }
        _ => s.push_str("- FIF vs point cloud query time: RRT* not run yet.\n"),
    }
}

/// The failure-rate claims of both planners.
fn failure_claims(loc: Option<&Table>, s: &mut String) {
    let f = |v: f64| format_number(v, 2);
    if let Some(loc) = loc {
        for planner in ["rrt", "trajopt"] {
            let none = pooled_failure(loc, planner, &|m| slug(m) == "no-info");
            let info = pooled_failure(loc, planner, &|m| slug(m) != "no-info");
            if let (Some(a), Some(b)) = (none, info) {
                let _ = writeln!(
                    s,
                    "- **Considering information lowers the failure rate** ({planner}; rule: pooled failure rate over all runs with information < No Info): {} % vs {} %: {}.",
                    f(b),
                    f(a),
                    verdict(b < a)
                );
            }
        }
        let gp = pooled_failure(loc, "trajopt", &|m| slug(m).starts_with("gp-"));
        let pc = pooled_failure(loc, "trajopt", &|m| slug(m).starts_with("pc-"));
        if let (Some(g), Some(p)) = (gp, pc) {
            let _ = writeln!(
                s,
                "- **The differentiable map beats the point cloud in trajectory optimisation** (rule: pooled failure rate of GP-* <= PC-*): {} % vs {} %: {}.",
                f(g),
                f(p),
                verdict(g <= p)
            );
        }
    }
}
