//! Localization of the planned motions (Sec. VI-B, Table `tb:rrt_fail_rate`, Fig.
//! `traj_opt_acc`): every camera pose a planner wrote (`path_poses.csv` of RRT*: the vertices of
//! the final path and states between them at most `view_spacing_m` apart; `traj_poses.csv` of the trajectory optimisation: every 0.1 s) is rendered in
//! its warehouse and registered by COLMAP against that condition's model. A failure is a view
//! that is not accepted (pose, inlier and inlier-ratio floors) or whose error exceeds
//! 0.5 m / 10 deg.
//!
//! The cases are the runs listed in the planners' summaries ([`Experiment::cases_at`]); runs
//! without a path (the paper's X) have no views and are counted from the RRT* summary. Tables:
//! `views` (one row per view), `localization` (per run) and `failure_rates` (per planner,
//! condition, landmark set, configuration and map, pooled over seeds, with the 95 % cluster
//! bootstrap interval of [`crate::interval`]); figures: cumulative error curves per planner and
//! landmark set.

pub mod config;
mod figures;
pub mod run;
pub mod tables;

pub use config::Config;
pub use run::{Case, Row, Setup};

use fif_report::Table;

use crate::harness::{Ctx, Experiment, HarnessError, Result, TableOut};
use crate::layout::{Layout, RunKey};
use crate::planning::MapVariant;

/// The localization stage.
pub struct PlanEval;

/// One row per localized view (`results/planning/views.*`).
pub const VIEWS: crate::layout::Artifact<Row> = crate::layout::Artifact::new("plan_eval", "views");

fn err(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// The runs of `planner` listed in its summary under `layout` (none when it has not run).
fn planner_cases(config: &Config, layout: &Layout, planner: &str) -> Result<Vec<Case>> {
    let path = layout.results(planner).join("summary.csv");
    let Ok(t) = Table::read_csv(&path) else {
        return Ok(Vec::new());
    };
    let col = |n: &str| {
        t.str_column(n)
            .map_err(|e| err(format!("{}: {e}", path.display())))
    };
    let (cond, cfg, lm, map) = (
        col("condition")?,
        col("config")?,
        col("landmarks")?,
        col("map")?,
    );
    let seeds = (planner == "rrt")
        .then(|| {
            t.f64_column("seed")
                .map_err(|e| err(format!("{}: {e}", path.display())))
        })
        .transpose()?;
    let kinds = (planner == "trajopt").then(|| col("kind")).transpose()?;
    let mut cases = Vec::new();
    for i in 0..cond.len() {
        let key = RunKey {
            experiment: planner.into(),
            condition: cond[i].clone(),
            config: cfg[i].clone(),
            landmarks: lm[i].clone(),
            map: MapVariant::parse(&map[i]).map_err(err)?,
            seed: match &seeds {
                Some(s) if s[i].is_finite() && s[i] >= 0.0 && s[i].fract() == 0.0 => {
                    Some(s[i] as u64)
                }
                Some(s) => {
                    return Err(err(format!(
                        "{}: seed {} is not a seed",
                        path.display(),
                        s[i]
                    )));
                }
                None => None,
            },
        };
        let poses = layout.run_poses(&key);
        let bytes = std::fs::read(&poses).map_err(|e| err(format!("{}: {e}", poses.display())))?;
        // A planner that found no path writes a header only: no views to localize.
        if bytes.iter().filter(|&&b| b == b'\n').count() <= 1 {
            continue;
        }
        let stride = match (planner, kinds.as_ref().map(|k| k[i].as_str())) {
            ("rrt", _) => config.rrt_stride,
            (_, Some("random")) => config.random_stride,
            _ => config
                .trajopt_stride_of
                .get(&key.condition)
                .copied()
                .unwrap_or(config.trajopt_stride),
        };
        cases.push(Case {
            key,
            stride,
            poses,
            poses_hash: crate::planning::content_hash(&[&bytes]),
        });
    }
    Ok(cases)
}

impl Experiment for PlanEval {
    const NAME: &'static str = "plan_eval";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["planners"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = Case;
    type Row = Row;
    type Setup = Setup;

    fn cases_at(config: &Config, layout: &Layout) -> Result<Vec<Case>> {
        let mut all = Vec::new();
        for p in &config.planners {
            all.extend(planner_cases(config, layout, p)?);
        }
        if all.is_empty() {
            return Err(err(format!(
                "no planned motions under {} (run `just rrt` / `just trajopt` first)",
                layout.results_root().display()
            )));
        }
        Ok(all)
    }

    fn case_inputs(case: &Case, layout: &Layout) -> Vec<std::path::PathBuf> {
        vec![layout.model_pointer(&case.key.condition)]
    }

    fn case_id(case: &Case) -> String {
        format!("{}/{}", case.key.experiment, case.key.id())
    }

    fn setup_at(config: &Config, layout: &Layout) -> Result<Setup> {
        let mut conditions: Vec<String> = Self::cases_at(config, layout)?
            .into_iter()
            .map(|c| c.key.condition)
            .collect();
        conditions.sort();
        conditions.dedup();
        Setup::new(config, layout, &conditions)
    }

    fn run(case: &Case, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(case, ctx.config, ctx.setup()?)
    }

    fn tables(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::artifact(&VIEWS, rows)?,
            TableOut::of("localization", &tables::per_run(rows))?,
            TableOut::of("failure_rates", &tables::failure_rates(rows, ctx.config))?
                .with_markdown("failure_rates", 1),
        ])
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(rows, ctx)
    }
}
