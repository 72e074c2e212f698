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

/// The runs a planner's summary lists: key and, for a trajectory run, its kind.
fn planner_runs(layout: &Layout, planner: &str) -> Result<Vec<(RunKey, Option<String>)>> {
    let key = |condition: &str, config: &str, landmarks: &str, map: &str, seed| -> Result<RunKey> {
        Ok(RunKey {
            experiment: planner.into(),
            condition: condition.into(),
            config: config.into(),
            landmarks: landmarks.into(),
            map: MapVariant::parse(map).map_err(err)?,
            seed,
        })
    };
    use crate::harness::table::read_if_written;
    match planner {
        "rrt" => read_if_written(layout, &crate::rrt::SUMMARY)?
            .unwrap_or_default()
            .iter()
            .map(|r| {
                let k = key(&r.condition, &r.config, &r.landmarks, &r.map, Some(r.seed))?;
                Ok((k, None))
            })
            .collect(),
        "trajopt" => read_if_written(layout, &crate::trajopt::SUMMARY)?
            .unwrap_or_default()
            .iter()
            .map(|r| {
                let k = key(&r.condition, &r.config, &r.landmarks, &r.map, None)?;
                Ok((k, Some(r.kind.clone())))
            })
            .collect(),
        other => Err(err(format!("planner '{other}': expected rrt or trajopt"))),
    }
}

/// The runs of `planner` listed in its summary under `layout` (none when it has not run).
fn planner_cases(config: &Config, layout: &Layout, planner: &str) -> Result<Vec<Case>> {
    let mut cases = Vec::new();
    for (key, kind) in planner_runs(layout, planner)? {
        let poses = layout.run_poses(&key);
        let bytes = std::fs::read(&poses).map_err(|e| err(format!("{}: {e}", poses.display())))?;
        // A planner that found no path writes a header only: no views to localize.
        if bytes.iter().filter(|&&b| b == b'\n').count() <= 1 {
            continue;
        }
        let stride = match kind.as_deref() {
            None => config.rrt_stride,
            Some("random") => config.random_stride,
            Some(_) => config
                .trajopt_stride_of
                .get(&key.condition)
                .copied()
                .unwrap_or(config.trajopt_stride),
        };
        cases.push(Case { key, stride, poses });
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
        vec![
            layout.model_pointer(&case.key.condition),
            case.poses.clone(),
        ]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed planners' summaries read as their row types (a renamed or retyped field
    /// would fail here, naming the file), and every run with a path is a case.
    #[test]
    fn the_committed_runs_are_read_through_their_row_types() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let layout = Layout::reading(&root.join("results"));
        let rrt = planner_runs(&layout, "rrt").unwrap();
        let traj = planner_runs(&layout, "trajopt").unwrap();
        assert_eq!((rrt.len(), traj.len()), (540, 432));
        assert!(
            rrt.iter()
                .all(|(k, kind)| k.seed.is_some() && kind.is_none())
        );
        assert!(
            traj.iter()
                .all(|(k, kind)| k.seed.is_none() && kind.is_some())
        );
        let config: Config = crate::harness::config::load(
            &crate::harness::config::default_path("plan_eval"),
            false,
            &[],
        )
        .unwrap()
        .config;
        let cases = planner_cases(&config, &layout, "rrt").unwrap();
        let views = crate::harness::table::read(&layout, &VIEWS).unwrap();
        let localized: std::collections::BTreeSet<String> = views
            .iter()
            .filter(|v| v.planner == "rrt")
            .map(|v| {
                format!(
                    "{}/{}/{}/{}/{}",
                    v.condition, v.config, v.landmarks, v.map, v.seed
                )
            })
            .collect();
        assert_eq!(
            cases.len(),
            localized.len(),
            "one case per localized RRT* run"
        );
    }
}
