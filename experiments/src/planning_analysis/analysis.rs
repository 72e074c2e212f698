//! The analyses of the plan: the plan's own (the verdicts) and each sensitivity (shown beside
//! it), as units of resampling built from the runs, so that every analysis is the same bootstrap
//! over a different choice of units, endpoint or statistic.

use std::collections::{BTreeMap, BTreeSet};

use super::bootstrap::{Statistic, Unit};
use super::data::{Outcomes, RunOutcome};
use crate::analysis_plan::{AnalysisPlan, NoPath};
use crate::harness::{HarnessError, Result};

/// The map that plans without information.
pub const NO_INFO: &str = "No Info";
/// The side name for the mean over every information map of a problem.
pub const INFORMATION_MAPS: &str = "information maps";

/// One way of computing the claims.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// `plan` or the sensitivity's id.
    pub id: String,
    /// What it changes, in words.
    pub text: String,
    /// Index of its inlier floor in [`Outcomes::floors`].
    pub floor: usize,
    /// Its inlier floor.
    pub min_inliers: u32,
    /// How a run without a path counts.
    pub no_path: NoPath,
    /// Only the strata in which every run has a path.
    pub common_cells: bool,
    /// The statistic.
    pub statistic: Statistic,
    /// Problems resampled jointly for all maps (else each side's runs independently).
    pub paired: bool,
}

fn floor_index(floors: &[u32], min_inliers: u32) -> Result<usize> {
    floors.iter().position(|&f| f == min_inliers).ok_or_else(|| {
        HarnessError::Experiment(format!(
            "the localization rows give failures at inlier floors {floors:?}, not at {min_inliers}"
        ))
    })
}

/// The plan's analysis first, then its sensitivities in the plan's order.
pub fn analyses(plan: &AnalysisPlan, floors: &[u32]) -> Result<Vec<Analysis>> {
    let e = &plan.endpoint;
    let base = Analysis {
        id: "plan".into(),
        text: "the plan: per-run rates, a run without a path fails, paired over problems".into(),
        floor: floor_index(floors, e.min_inliers)?,
        min_inliers: e.min_inliers,
        no_path: e.no_path,
        common_cells: false,
        statistic: Statistic::MeanOfStrata,
        paired: true,
    };
    let mut out = vec![base.clone()];
    for s in &plan.sensitivity {
        let mut a = Analysis {
            id: s.id.clone(),
            text: s.text.clone().unwrap_or_default(),
            ..base.clone()
        };
        match s.id.as_str() {
            "common_cells" => a.common_cells = true,
            "paper_no_path" => a.no_path = e.no_path_paper,
            "pooled_views" | "unpaired" => {
                // No-path runs have no views to pool: excluded, as the committed tables did.
                a.statistic = Statistic::Pooled;
                a.no_path = NoPath::Excluded;
                a.paired = s.id == "pooled_views";
            }
            id if s.min_inliers.is_some() => {
                let m = s.min_inliers.unwrap_or(e.min_inliers);
                a.floor = floor_index(floors, m)?;
                a.min_inliers = m;
                if a.text.is_empty() {
                    a.text = format!("a view needs {m} inliers ({id})");
                }
            }
            other => {
                return Err(HarnessError::Experiment(format!(
                    "sensitivity `{other}` of the plan has no implementation"
                )));
            }
        }
        out.push(a);
    }
    Ok(out)
}

/// One comparison of the family: which planner, and the two sides.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The claim's id.
    pub claim: String,
    /// The claim in words.
    pub text: String,
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// The side expected to fail more (a map, `information maps` or a landmark set).
    pub a: String,
    /// The side expected to fail less.
    pub b: String,
    /// Whether the sides are landmark sets (paired over setting, seed and map).
    pub over_sets: bool,
}

/// Every comparison of the plan's family, in the plan's order.
pub fn comparisons(plan: &AnalysisPlan) -> Result<Vec<Comparison>> {
    let mut out = Vec::new();
    for c in &plan.claims.family {
        for (a, b) in c.comparisons().map_err(HarnessError::Experiment)? {
            out.push(Comparison {
                claim: c.id.clone(),
                text: c.text.clone(),
                planner: c.planner.clone(),
                a: a.into(),
                b: b.into(),
                over_sets: c.over.as_deref() == Some("landmark_set"),
            });
        }
    }
    Ok(out)
}

/// The stratum of a run: its setting and landmark set (the random trajectory pairs of one set
/// form one stratum); without the set when the sets are what is compared.
pub fn stratum(run: &RunOutcome, over_sets: bool) -> String {
    let setting = if run.setting.starts_with("random") {
        "random"
    } else {
        run.setting.as_str()
    };
    if over_sets {
        setting.to_string()
    } else {
        format!("{setting}/{}", run.landmark_set)
    }
}

/// What one run contributes to a side under `an`: `(numerator, denominator)`, or `None` when it
/// drops out.
fn contribution(run: &RunOutcome, an: &Analysis) -> Option<(f64, f64)> {
    match (run.path, an.statistic) {
        (false, _) if an.no_path == NoPath::Excluded => None,
        (false, Statistic::MeanOfStrata) => Some((1.0, 1.0)),
        (false, Statistic::Pooled) => None,
        (true, Statistic::MeanOfStrata) => run.rate(an.floor).map(|r| (r, 1.0)),
        (true, Statistic::Pooled) => {
            (run.views > 0).then(|| (run.failures[an.floor] as f64, run.views as f64))
        }
    }
}

fn add(s: &mut (f64, f64), c: (f64, f64)) {
    s.0 += c.0;
    s.1 += c.1;
}

/// The strata (of `planner`'s runs) in which every run has a path.
fn common_strata(runs: &[&RunOutcome], over_sets: bool) -> BTreeSet<String> {
    let all: BTreeSet<String> = runs.iter().map(|r| stratum(r, over_sets)).collect();
    let lost: BTreeSet<String> = runs
        .iter()
        .filter(|r| !r.path)
        .map(|r| stratum(r, over_sets))
        .collect();
    all.difference(&lost).cloned().collect()
}

/// The units of a comparison under an analysis, with the names of their strata and the number
/// of problems that dropped out (a side without any run left).
pub struct Units {
    /// The units.
    pub units: Vec<Unit>,
    /// Stratum names, by index.
    pub strata: Vec<String>,
    /// Problems left out (no run on one side under this analysis, or not a common cell).
    pub dropped: usize,
    /// Runs without a path among the compared maps' runs.
    pub no_path: usize,
}

fn on_side(run: &RunOutcome, side: &str, c: &Comparison) -> bool {
    if c.over_sets {
        run.landmark_set == side
    } else if side == INFORMATION_MAPS {
        run.map != NO_INFO
    } else {
        run.map == side
    }
}

/// The paired units of `c` under `an`: one per problem (setting, landmark set, seed; for two
/// landmark sets, setting and seed, each map paired with itself).
pub fn units(o: &Outcomes, c: &Comparison, an: &Analysis) -> Units {
    let runs: Vec<&RunOutcome> = o.runs.iter().filter(|r| r.planner == c.planner).collect();
    let common = common_strata(&runs, c.over_sets);
    let problem = |r: &RunOutcome| {
        let set = if c.over_sets {
            ""
        } else {
            r.landmark_set.as_str()
        };
        (r.setting.clone(), set.to_string(), r.seed)
    };
    let mut by_problem: BTreeMap<(String, String, u64), Vec<&RunOutcome>> = BTreeMap::new();
    for r in &runs {
        by_problem.entry(problem(r)).or_default().push(r);
    }
    let mut names: Vec<String> = Vec::new();
    let (mut units, mut dropped) = (Vec::new(), 0);
    for members in by_problem.values() {
        let name = stratum(members[0], c.over_sets);
        let (mut a, mut b) = ((0.0, 0.0), (0.0, 0.0));
        if c.over_sets {
            // Each map paired with itself across the two sets.
            let of = |set: &str, map: &str| {
                members
                    .iter()
                    .find(|r| r.landmark_set == set && r.map == map)
                    .and_then(|r| contribution(r, an))
            };
            let maps: BTreeSet<&str> = members.iter().map(|r| r.map.as_str()).collect();
            for m in maps {
                if let (Some(x), Some(y)) = (of(&c.a, m), of(&c.b, m)) {
                    add(&mut a, x);
                    add(&mut b, y);
                }
            }
        } else {
            for r in members {
                if let Some(x) = contribution(r, an) {
                    if on_side(r, &c.a, c) {
                        add(&mut a, x);
                    } else if on_side(r, &c.b, c) {
                        add(&mut b, x);
                    }
                }
            }
        }
        let in_common = !an.common_cells || common.contains(&name);
        if a.1 > 0.0 && b.1 > 0.0 && in_common {
            let s = names.iter().position(|n| *n == name).unwrap_or_else(|| {
                names.push(name.clone());
                names.len() - 1
            });
            units.push(Unit { stratum: s, a, b });
        } else if members
            .iter()
            .any(|r| on_side(r, &c.a, c) || on_side(r, &c.b, c))
        {
            dropped += 1;
        }
    }
    let no_path = runs
        .iter()
        .filter(|r| !r.path && (on_side(r, &c.a, c) || on_side(r, &c.b, c)))
        .count();
    Units {
        units,
        strata: names,
        dropped,
        no_path,
    }
}

/// Each side's runs `(failed, localized views)` for the unpaired sensitivity (runs with a path).
pub fn side_runs(o: &Outcomes, c: &Comparison, an: &Analysis) -> [Vec<(f64, f64)>; 2] {
    [&c.a, &c.b].map(|side| {
        o.runs
            .iter()
            .filter(|r| r.planner == c.planner && on_side(r, side, c))
            .filter(|r| r.path && r.views > 0)
            .map(|r| (r.failures[an.floor] as f64, r.views as f64))
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis_plan::AnalysisPlan;

    fn run(setting: &str, seed: u64, map: &str, failures: Option<u64>) -> RunOutcome {
        RunOutcome {
            planner: "rrt".into(),
            setting: setting.into(),
            landmark_set: "r2-a20".into(),
            seed,
            map: map.into(),
            path: failures.is_some(),
            views: if failures.is_some() { 10 } else { 0 },
            failures: failures.map_or_else(Vec::new, |f| vec![f, f, f]),
        }
    }

    fn comparison(a: &str, b: &str) -> Comparison {
        Comparison {
            claim: "c".into(),
            text: String::new(),
            planner: "rrt".into(),
            a: a.into(),
            b: b.into(),
            over_sets: false,
        }
    }

    #[test]
    fn a_run_without_a_path_fails_under_the_plan_drops_out_of_the_papers_way_and_its_cell_out_of_common_cells()
     {
        let plan = AnalysisPlan::shipped().unwrap();
        let o = Outcomes {
            floors: vec![25, 30, 35],
            runs: vec![
                run("top", 0, NO_INFO, Some(8)),
                run("top", 0, "PC-det", None),
                run("top", 0, "GP-det", Some(2)),
                run("bottom", 0, NO_INFO, Some(6)),
                run("bottom", 0, "PC-det", Some(4)),
                run("bottom", 0, "GP-det", Some(4)),
            ],
        };
        let an = analyses(&plan, &o.floors).unwrap();
        let by = |id: &str| an.iter().find(|a| a.id == id).unwrap().clone();
        // The plan: in top, information maps = mean(1.0, 0.2) = 0.6 against 0.8.
        let u = units(&o, &comparison(NO_INFO, INFORMATION_MAPS), &by("plan"));
        assert_eq!((u.units.len(), u.dropped, u.no_path), (2, 0, 1));
        let top = u
            .units
            .iter()
            .find(|x| u.strata[x.stratum] == "top/r2-a20")
            .unwrap();
        assert!((top.a.0 / top.a.1 - 0.8).abs() < 1e-12);
        assert!((top.b.0 / top.b.1 - 0.6).abs() < 1e-12);
        // The paper's way: PC-det's run is gone, GP-det alone is the information maps there.
        let u = units(
            &o,
            &comparison(NO_INFO, INFORMATION_MAPS),
            &by("paper_no_path"),
        );
        let top = u
            .units
            .iter()
            .find(|x| u.strata[x.stratum] == "top/r2-a20")
            .unwrap();
        assert!((top.b.0 / top.b.1 - 0.2).abs() < 1e-12);
        // A comparison of PC-det alone loses that problem, and says so.
        let u = units(&o, &comparison("PC-det", "GP-det"), &by("paper_no_path"));
        assert_eq!((u.units.len(), u.dropped), (1, 1));
        // Common cells: top has a run without a path, so only bottom is left.
        let u = units(
            &o,
            &comparison(NO_INFO, INFORMATION_MAPS),
            &by("common_cells"),
        );
        assert_eq!(u.strata, ["bottom/r2-a20"]);
        assert_eq!(u.dropped, 1);
    }

    #[test]
    fn every_sensitivity_of_the_plan_is_implemented_at_a_floor_the_rows_have() {
        let plan = AnalysisPlan::shipped().unwrap();
        let an = analyses(&plan, &[25, 30, 35]).unwrap();
        assert_eq!(an.len(), 1 + plan.sensitivity.len());
        assert_eq!(an[0].floor, 1);
        assert!(
            analyses(&plan, &[30]).is_err(),
            "the 25 and 35 floors are missing"
        );
    }
}
