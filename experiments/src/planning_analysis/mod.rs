//! The statistics step of Section VI-B under the analysis plan (issue 24): the planning runs'
//! per-run rows (`planning/localization.csv`, `planning/rrt/summary.csv`) become the claims'
//! paired, stratified intervals, Holm's verdicts, the Monte-Carlo error of each bound, every
//! sensitivity of the plan beside them, and the RRT* table's cells under the plan's endpoint
//! (a run without a path fails) next to the paper's way (rates over the runs with a path, X with
//! the count). The plan is this experiment's config (`experiments/config/planning_analysis.toml`,
//! committed before the recomputation); one case per condition, each its own family.
//!
//! Rows (`results/planning/analysis/summary.csv`) are of two kinds: `claim` (one per comparison
//! and analysis) and `cell` (one per RRT* table cell and map); `analysis.md` is the page's
//! section, generated from them.

mod analysis;
pub mod bootstrap;
pub mod data;
mod report;

use serde::{Deserialize, Serialize};

use crate::analysis_plan::AnalysisPlan;
use crate::harness::{Ctx, Experiment, HarnessError, Result, TableOut, config};
use crate::layout::Layout;

pub use analysis::{Analysis, Comparison};

/// The file of the page's section, in the results folder.
pub const ANALYSIS_MD: &str = "analysis.md";

/// The Section VI-B statistics step.
pub struct PlanningAnalysis;

/// One record: a claim's comparison under one analysis, or one cell of the RRT* table.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Row {
    /// The condition (`paper-like`, `dense`).
    pub condition: String,
    /// `claim` or `cell`.
    pub kind: String,
    /// `plan` or a sensitivity's id (`plan` for cells).
    pub analysis: String,
    /// The claim's id (for a cell: the planner, `rrt`).
    pub claim: String,
    /// The side expected to fail more (for a cell: the map).
    pub a: String,
    /// The side expected to fail less (for a cell: `setting/landmark set`).
    pub b: String,
    /// The estimate: `a - b` in percentage points (for a cell: the mean run failure rate, %).
    pub estimate: f64,
    /// Lower bound of the 95 % interval.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// One-sided bootstrap p-value (share of resamples at or below 0; NaN for cells).
    pub p_one_sided: f64,
    /// Comparisons in this analysis's Holm family (0 for cells).
    pub holm_k: u64,
    /// `reproduced`, `not reproduced`, `inconclusive`, `inconclusive (Monte-Carlo)`, `not run`
    /// (empty for cells).
    pub verdict: String,
    /// The lowest lower bound over the plan's bootstrap seeds (the plan's analysis only).
    pub lo_mc_min: f64,
    /// The highest lower bound over the seeds.
    pub lo_mc_max: f64,
    /// The lowest upper bound.
    pub hi_mc_min: f64,
    /// The highest upper bound.
    pub hi_mc_max: f64,
    /// Units of resampling (problems; for the unpaired sensitivity: runs of both sides).
    pub units: u64,
    /// Strata with units.
    pub strata: u64,
    /// Problems that dropped out under this analysis.
    pub units_dropped: u64,
    /// Runs without a path among the compared runs.
    pub no_path_runs: u64,
    /// For a cell: the paper's way, views pooled over the runs with a path (%); NaN for claims.
    pub paper_way_pct: f64,
}

/// The plan_eval config's inlier floors (the order of `failures_at`); its view thresholds must
/// be the plan's (the rows were judged with them).
fn floors(plan: &AnalysisPlan, quick: bool) -> Result<Vec<u32>> {
    let path = config::default_path("plan_eval");
    let eval = config::load::<crate::plan_eval::Config>(&path, quick, &[])?.config;
    let ep = &plan.endpoint;
    if eval.max_position_m != ep.max_position_m || eval.max_rotation_deg != ep.max_rotation_deg {
        return Err(HarnessError::Experiment(format!(
            "{}: the views were judged at {} m / {} deg, the plan asks for {} m / {} deg",
            path.display(),
            eval.max_position_m,
            eval.max_rotation_deg,
            ep.max_position_m,
            ep.max_rotation_deg
        )));
    }
    Ok(eval.sensitivity_inliers.iter().map(|&f| f as u32).collect())
}

impl Experiment for PlanningAnalysis {
    const NAME: &'static str = "planning_analysis";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["design.conditions"];
    type Config = AnalysisPlan;
    type Case = String;
    type Row = Row;
    type Setup = ();

    fn cases(plan: &AnalysisPlan) -> Result<Vec<String>> {
        plan.check().map_err(HarnessError::Experiment)?;
        Ok(plan.design.conditions.clone())
    }

    fn case_inputs(_: &String, layout: &Layout) -> Vec<std::path::PathBuf> {
        vec![
            layout.results("plan_eval").join("localization.csv"),
            layout.results("rrt").join("summary.csv"),
            config::default_path("plan_eval"),
        ]
    }

    fn case_id(condition: &String) -> String {
        condition.clone()
    }

    fn setup(_: &AnalysisPlan) -> Result<()> {
        Ok(())
    }

    fn run(condition: &String, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        let plan = ctx.config;
        let floors = floors(plan, ctx.quick)?;
        let outcomes = data::load(ctx.layout.results_root(), condition, &floors)?;
        if outcomes.runs.is_empty() {
            return Ok(Vec::new());
        }
        let mut rows = report::claim_rows(plan, condition, &outcomes)?;
        rows.extend(report::cell_rows(plan, condition, &outcomes)?);
        Ok(rows)
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        if rows.is_empty() {
            return Ok(Vec::new());
        }
        Ok(vec![TableOut::of("summary", rows)?])
    }

    fn documents(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        Ok(vec![(
            ANALYSIS_MD.to_string(),
            report::markdown(ctx.config, rows),
        )])
    }
}
