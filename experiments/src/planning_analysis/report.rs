//! The rows and the page section: each analysis's family with Holm's verdicts (and, for the
//! plan's analysis, the Monte-Carlo error over its further seeds), the RRT* cells under the
//! plan's endpoint and the paper's way, and the Markdown made from the rows alone.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::Row;
use super::analysis::{self, Analysis, Comparison};
use super::bootstrap::{self, Estimate};
use super::data::Outcomes;
use crate::analysis_plan::{AnalysisPlan, NoPath, holm};
use crate::harness::Result;

/// The estimates of every comparison under `an` with bootstrap `seed`.
fn family(
    plan: &AnalysisPlan,
    o: &Outcomes,
    cs: &[Comparison],
    an: &Analysis,
    seed: u64,
) -> Vec<(Option<Estimate>, analysis::Units)> {
    let b = &plan.bootstrap;
    cs.iter()
        .map(|c| {
            let u = analysis::units(o, c, an);
            let e = if an.paired {
                bootstrap::paired(&u.units, an.statistic, b.resamples, seed, b.level)
            } else {
                let [a, bb] = analysis::side_runs(o, c, an);
                bootstrap::unpaired(&a, &bb, b.resamples, seed, b.level)
            };
            (e, u)
        })
        .collect()
}

/// Holm's verdicts of a family: `reproduced` where rejected, `not reproduced` where the interval
/// lies below 0, else `inconclusive`; `not run` without an estimate. Returns the family size.
fn verdicts(est: &[Option<Estimate>], alpha: f64) -> (Vec<&'static str>, usize) {
    let present: Vec<usize> = (0..est.len()).filter(|&i| est[i].is_some()).collect();
    let p: Vec<f64> = present
        .iter()
        .filter_map(|&i| est[i].map(|e| e.p))
        .collect();
    let rejected = holm(&p, alpha);
    let mut out = vec!["not run"; est.len()];
    for (k, &i) in present.iter().enumerate() {
        let e = est[i].expect("present");
        out[i] = if rejected[k] {
            "reproduced"
        } else if e.hi < 0.0 {
            "not reproduced"
        } else {
            "inconclusive"
        };
    }
    (out, present.len())
}

fn claim_row(condition: &str, an: &Analysis, c: &Comparison, e: Option<Estimate>) -> Row {
    let e = e.unwrap_or(Estimate {
        value: f64::NAN,
        lo: f64::NAN,
        hi: f64::NAN,
        p: f64::NAN,
    });
    Row {
        condition: condition.into(),
        kind: "claim".into(),
        analysis: an.id.clone(),
        claim: c.claim.clone(),
        a: c.a.clone(),
        b: c.b.clone(),
        estimate: e.value,
        lo: e.lo,
        hi: e.hi,
        p_one_sided: e.p,
        holm_k: 0,
        verdict: String::new(),
        lo_mc_min: f64::NAN,
        lo_mc_max: f64::NAN,
        hi_mc_min: f64::NAN,
        hi_mc_max: f64::NAN,
        units: 0,
        strata: 0,
        units_dropped: 0,
        no_path_runs: 0,
        paper_way_pct: f64::NAN,
    }
}

/// The claim rows of `condition`: every analysis's family, the plan's first.
pub fn claim_rows(plan: &AnalysisPlan, condition: &str, o: &Outcomes) -> Result<Vec<Row>> {
    let cs = analysis::comparisons(plan)?;
    let alpha = plan.claims.familywise_alpha;
    let mut rows = Vec::new();
    for an in analysis::analyses(plan, &o.floors)? {
        let fam = family(plan, o, &cs, &an, plan.bootstrap.seed);
        let est: Vec<Option<Estimate>> = fam.iter().map(|f| f.0).collect();
        let (mut verdict, k) = verdicts(&est, alpha);
        // The plan's analysis again under each further seed: a verdict that changes with the
        // seed is inconclusive (Monte-Carlo); each bound's range is recorded.
        let mut mc: Vec<Vec<Option<Estimate>>> = Vec::new();
        if an.id == "plan" {
            for &s in &plan.bootstrap.mc_seeds {
                let e: Vec<Option<Estimate>> = family(plan, o, &cs, &an, s)
                    .into_iter()
                    .map(|f| f.0)
                    .collect();
                let (v, _) = verdicts(&e, alpha);
                for (i, vi) in v.iter().enumerate() {
                    if *vi != verdict[i] && verdict[i] != "not run" {
                        verdict[i] = "inconclusive (Monte-Carlo)";
                    }
                }
                mc.push(e);
            }
        }
        for (i, (c, (e, u))) in cs.iter().zip(&fam).enumerate() {
            let mut r = claim_row(condition, &an, c, *e);
            r.holm_k = k as u64;
            r.verdict = verdict[i].into();
            r.units = if an.paired {
                u.units.len() as u64
            } else {
                let [a, b] = analysis::side_runs(o, c, &an);
                (a.len() + b.len()) as u64
            };
            r.strata = u.strata.len() as u64;
            r.units_dropped = u.dropped as u64;
            r.no_path_runs = u.no_path as u64;
            if an.id == "plan" {
                let seeds: Vec<Estimate> = std::iter::once(*e)
                    .chain(mc.iter().map(|m| m[i]))
                    .flatten()
                    .collect();
                let range = |f: fn(&Estimate) -> f64| {
                    let v = seeds.iter().map(f);
                    (
                        v.clone().fold(f64::INFINITY, f64::min),
                        v.fold(f64::NEG_INFINITY, f64::max),
                    )
                };
                (r.lo_mc_min, r.lo_mc_max) = range(|e| e.lo);
                (r.hi_mc_min, r.hi_mc_max) = range(|e| e.hi);
            }
            rows.push(r);
        }
    }
    Ok(rows)
}

/// The RRT* table's cells of `condition`: per setting, landmark set and map, the mean run
/// failure rate under the plan's endpoint with its interval over the cell's seeds, and the
/// paper's way (views pooled over the runs with a path; the count of those without).
pub fn cell_rows(plan: &AnalysisPlan, condition: &str, o: &Outcomes) -> Result<Vec<Row>> {
    let an = analysis::analyses(plan, &o.floors)?.remove(0);
    let b = &plan.bootstrap;
    let mut cells: BTreeMap<(String, String, String), Vec<&super::data::RunOutcome>> =
        BTreeMap::new();
    for r in o.runs.iter().filter(|r| r.planner == "rrt") {
        cells
            .entry((r.setting.clone(), r.landmark_set.clone(), r.map.clone()))
            .or_default()
            .push(r);
    }
    let mut rows = Vec::new();
    for ((setting, set, map), runs) in cells {
        let rates: Vec<f64> = runs
            .iter()
            .filter_map(|r| match (r.path, an.no_path) {
                (false, NoPath::Fails) => Some(1.0),
                (false, NoPath::Excluded) => None,
                (true, _) => r.rate(an.floor),
            })
            .collect();
        let (f, v) = runs.iter().filter(|r| r.path).fold((0u64, 0u64), |s, r| {
            (s.0 + r.failures[an.floor], s.1 + r.views)
        });
        let m = bootstrap::mean(&rates, b.resamples, b.seed, b.level);
        let (value, lo, hi) = m.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        let c = Comparison {
            claim: "rrt".into(),
            text: String::new(),
            planner: "rrt".into(),
            a: map.clone(),
            b: format!("{setting}/{set}"),
            over_sets: false,
        };
        let mut r = claim_row(condition, &an, &c, None);
        r.kind = "cell".into();
        (r.estimate, r.lo, r.hi) = (value, lo, hi);
        r.units = runs.len() as u64;
        r.strata = 1;
        r.no_path_runs = runs.iter().filter(|r| !r.path).count() as u64;
        r.paper_way_pct = if v > 0 {
            100.0 * f as f64 / v as f64
        } else {
            f64::NAN
        };
        rows.push(r);
    }
    Ok(rows)
}

fn show(r: &Row) -> String {
    if r.estimate.is_finite() {
        format!("{:.1} [{:.1}, {:.1}]", r.estimate, r.lo, r.hi)
    } else {
        "not run".into()
    }
}

/// The page section, from the rows alone.
pub fn markdown(plan: &AnalysisPlan, rows: &[Row]) -> String {
    let mut s = String::new();
    let mut conditions: Vec<&str> = rows.iter().map(|r| r.condition.as_str()).collect();
    conditions.dedup();
    if conditions.is_empty() {
        s.push_str("_No planning runs to analyse under the plan._\n\n");
    }
    for cond in &conditions {
        let here: Vec<&Row> = rows.iter().filter(|r| r.condition == *cond).collect();
        claims_table(plan, cond, &here, &mut s);
        cells_table(cond, &here, &mut s);
    }
    if !conditions.is_empty() {
        let _ = writeln!(
            s,
            "{README_HEADING}

{}",
            readme_table(plan, &conditions, rows)
        );
    }
    s
}

/// The heading of the table that the repository README quotes.
pub const README_HEADING: &str =
    "#### Both conditions under the plan (the repository README quotes this table)";

/// The plan's verdicts of both conditions side by side, one line per comparison: the table the
/// repository README quotes (a test checks the copy against the committed section).
pub fn readme_table(plan: &AnalysisPlan, conditions: &[&str], rows: &[Row]) -> String {
    let mut s = String::from("| claim | a - b |");
    for c in conditions {
        let _ = write!(s, " {c} |");
    }
    s.push_str("\n|---|---|");
    s.push_str(&"---|".repeat(conditions.len()));
    s.push('\n');
    let plan_rows = |cond: &str| -> Vec<&Row> {
        rows.iter()
            .filter(|r| r.kind == "claim" && r.analysis == "plan" && r.condition == cond)
            .collect()
    };
    let Some(first) = conditions.first() else {
        return s;
    };
    for r in plan_rows(first) {
        let text = plan
            .claims
            .family
            .iter()
            .find(|c| c.id == r.claim)
            .map_or(r.claim.as_str(), |c| c.text.as_str());
        let _ = write!(s, "| {text} | {} - {} |", r.a, r.b);
        for c in conditions {
            let cell = plan_rows(c)
                .into_iter()
                .find(|x| x.claim == r.claim && x.a == r.a && x.b == r.b)
                .map_or("-".into(), |x| format!("{} {}", show(x), x.verdict));
            let _ = write!(s, " {cell} |");
        }
        s.push('\n');
    }
    s
}

fn claims_table(plan: &AnalysisPlan, cond: &str, rows: &[&Row], s: &mut String) {
    let plan_rows: Vec<&&Row> = rows
        .iter()
        .filter(|r| r.kind == "claim" && r.analysis == "plan")
        .collect();
    let sens: Vec<&str> = plan.sensitivity.iter().map(|x| x.id.as_str()).collect();
    let k = plan_rows.first().map_or(0, |r| r.holm_k);
    let _ = writeln!(
        s,
        "#### `{cond}`: the claims under the analysis plan\n\n\
         Differences `a - b` in percentage points (> 0 is the paper's side), paired over \
         problems, strata weighing the same, {} resamples (seed {}); verdicts by Holm over the {k} \
         comparisons at a familywise {}; `MC` is the range of each bound over the seeds {:?}. \
         Each sensitivity's verdict is by the same rule within its own family; `≠` marks one \
         that differs from the plan's.\n",
        plan.bootstrap.resamples,
        plan.bootstrap.seed,
        plan.claims.familywise_alpha,
        plan.bootstrap.mc_seeds
    );
    let mut head = String::from("| claim | a - b | plan [95 %] | p | verdict | MC lower / upper |");
    let mut rule = String::from("|---|---|---|---|---|---|");
    for id in &sens {
        let _ = write!(head, " {id} |");
        rule.push_str("---|");
    }
    let _ = writeln!(s, "{head}\n{rule}");
    let mut disagree = Vec::new();
    for r in &plan_rows {
        let mc = if r.lo_mc_min.is_finite() && r.hi_mc_max.is_finite() {
            format!(
                "[{:.1}, {:.1}] / [{:.1}, {:.1}]",
                r.lo_mc_min, r.lo_mc_max, r.hi_mc_min, r.hi_mc_max
            )
        } else {
            "-".into()
        };
        let _ = write!(
            s,
            "| {} | {} - {} | {} | {:.4} | **{}** | {mc} |",
            r.claim,
            r.a,
            r.b,
            show(r),
            r.p_one_sided,
            r.verdict
        );
        for id in &sens {
            let other = rows.iter().find(|x| {
                x.kind == "claim"
                    && x.analysis == *id
                    && x.claim == r.claim
                    && x.a == r.a
                    && x.b == r.b
            });
            match other {
                Some(o) => {
                    let mark = if o.verdict != r.verdict { " ≠" } else { "" };
                    if !mark.is_empty() {
                        disagree.push(format!(
                            "{} ({} - {}) under {id}: {}",
                            r.claim, r.a, r.b, o.verdict
                        ));
                    }
                    let _ = write!(s, " {}{mark} |", show(o));
                }
                None => s.push_str(" |"),
            }
        }
        s.push('\n');
    }
    footer(&plan_rows, &disagree, s);
}

/// The units of the plan's analysis and the sensitivities that disagree with it.
fn footer(plan_rows: &[&&Row], disagree: &[String], s: &mut String) {
    let units: Vec<String> = plan_rows
        .iter()
        .map(|r| {
            format!(
                "{} - {}: {} problems in {} strata, {} dropped, {} without a path",
                r.a, r.b, r.units, r.strata, r.units_dropped, r.no_path_runs
            )
        })
        .collect();
    let _ = writeln!(s, "\nUnits of the plan's analysis: {}.\n", units.join("; "));
    if disagree.is_empty() {
        s.push_str("Every sensitivity agrees with the plan's verdicts.\n\n");
    } else {
        let _ = writeln!(
            s,
            "Sensitivities that disagree with the plan's verdict: {}.\n",
            disagree.join("; ")
        );
    }
}

fn cells_table(cond: &str, rows: &[&Row], s: &mut String) {
    let cells: Vec<&&Row> = rows.iter().filter(|r| r.kind == "cell").collect();
    if cells.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "#### `{cond}`: RRT* failure rates under the plan's endpoint\n\n\
         Mean failure rate of the runs (%), a run without a path counting as 100 %, with its 95 % \
         interval over the cell's seeds; beside it the paper's way (views pooled over the runs \
         with a path; `X n` = n runs without one).\n\n\
         | setting / set | map | plan (no path fails) | paper's way |\n|---|---|---|---|"
    );
    for r in cells {
        let x = if r.no_path_runs > 0 {
            format!(" X {}/{}", r.no_path_runs, r.units)
        } else {
            String::new()
        };
        let paper = if r.paper_way_pct.is_finite() {
            format!("{:.1}", r.paper_way_pct)
        } else {
            "-".into()
        };
        let _ = writeln!(s, "| {} | {} | {} | {paper}{x} |", r.b, r.a, show(r));
    }
    s.push('\n');
}

#[cfg(test)]
mod tests {
    use super::README_HEADING;

    #[test]
    fn the_readme_quotes_the_committed_claims_under_the_plan() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let md = root
            .join("results/planning/analysis")
            .join(super::super::ANALYSIS_MD);
        let section = std::fs::read_to_string(&md).expect("the committed analysis section");
        let table = section
            .split(README_HEADING)
            .nth(1)
            .expect("the README table in the committed section");
        let lines: Vec<&str> = table.lines().filter(|l| l.starts_with("| ")).collect();
        assert!(lines.len() >= 12, "header and 11 comparisons: {lines:?}");
        crate::readme_quote::assert_readme_quotes(&lines);
    }
}
