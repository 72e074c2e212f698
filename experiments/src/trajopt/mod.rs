//! Sec. VI-B "Trajectory Optimization": perception-aware trajectory optimisation in the
//! warehouse with each map variant (No Info, PC-det/trace, GP-det/trace, Quad-det/trace-0.5/0.8)
//! as the information potential (eq. `info_pot_cost`, threshold from 200 landmarks at 0.3-1.0 m),
//! per scene condition, landmark set and start/goal configuration (the paper's four settings
//! and seeded random pairs): 5 segments, 10 s, minimum snap / yaw acceleration, collision
//! potential, L-BFGS for at most 100 iterations (`fif_plan::trajopt`). Deterministic for a
//! problem, so repetitions come from more start/goal pairs, not seeds.
//!
//! One case per run; its folder holds the files of [`run`]. Tables: `summary` (one row per run;
//! `inert` marks runs whose information term was zero before and after), and
//! `traj_aver_iter_times` (Table `tb:traj_aver_iter_times`: mean iterations and time per map,
//! with and without the inert runs).

pub mod config;
mod figures;
pub mod pairs;
pub mod run;

pub use config::Config;
pub use run::{Row, Setup};

use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};
use crate::layout::{Layout, RunKey};
use crate::worlds::run_keys;

/// The trajectory-optimisation experiment.
pub struct TrajOpt;

/// One row per run (`results/planning/trajopt/summary.*`).
pub const SUMMARY: crate::layout::Artifact<Row> =
    crate::layout::Artifact::new("trajopt", "summary");

/// One line of Table `tb:traj_aver_iter_times`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterRow {
    /// Scene condition.
    pub condition: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant.
    pub map: String,
    /// Runs.
    pub runs: u64,
    /// Inert runs (information term zero before and after).
    pub inert: u64,
    /// Mean iterations over all runs.
    pub mean_iterations: f64,
    /// Mean iterations over the runs that are not inert (NaN when all are).
    pub mean_iterations_active: f64,
    /// Mean optimisation time (s).
    pub mean_time_s: f64,
    /// Mean time per iteration (ms).
    pub mean_time_per_iteration_ms: f64,
    /// Mean time per cost evaluation (ms).
    pub mean_time_per_evaluation_ms: f64,
}

impl Experiment for TrajOpt {
    const NAME: &'static str = "trajopt";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] =
        &["maps", "worlds.conditions", "worlds.landmark_sets"];
    type Config = Config;
    type Case = RunKey;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<RunKey>> {
        config.check()?;
        let configs = |cond: &str| -> Result<Vec<String>> {
            Ok(run::configurations(config, cond)?
                .into_iter()
                .map(|c| c.name)
                .collect())
        };
        run_keys(Self::NAME, &config.worlds, &config.maps, &configs, &|_| {
            Ok(vec![None])
        })
    }

    fn case_inputs(key: &RunKey, layout: &Layout) -> Vec<std::path::PathBuf> {
        layout.run_inputs(key)
    }

    fn case_id(key: &RunKey) -> String {
        key.id()
    }

    fn setup_at(config: &Config, layout: &Layout) -> Result<Setup> {
        Setup::new(config, layout)
    }

    fn run(key: &RunKey, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(key, ctx.config, ctx.setup()?, ctx.layout)
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::artifact(&SUMMARY, rows)?,
            TableOut::of("traj_aver_iter_times", &iteration_table(rows))?
                .with_markdown("traj_aver_iter_times", 3),
        ])
    }

    fn figures(_: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(ctx)
    }
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { f64::NAN } else { s / n as f64 }
}

/// Table `tb:traj_aver_iter_times` per (condition, landmarks, map), in row order.
pub fn iteration_table(rows: &[Row]) -> Vec<IterRow> {
    let mut keys: Vec<(String, String, String)> = Vec::new();
    for r in rows {
        let k = (r.condition.clone(), r.landmarks.clone(), r.map.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(c, l, m)| {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| r.condition == c && r.landmarks == l && r.map == m)
                .collect();
            IterRow {
                runs: sel.len() as u64,
                inert: sel.iter().filter(|r| r.inert).count() as u64,
                mean_iterations: mean(sel.iter().map(|r| r.iterations as f64)),
                mean_iterations_active: mean(
                    sel.iter().filter(|r| !r.inert).map(|r| r.iterations as f64),
                ),
                mean_time_s: mean(sel.iter().map(|r| r.time_s)),
                mean_time_per_iteration_ms: mean(sel.iter().map(|r| r.time_per_iteration_ms)),
                mean_time_per_evaluation_ms: mean(sel.iter().map(|r| r.time_per_evaluation_ms)),
                condition: c,
                landmarks: l,
                map: m,
            }
        })
        .collect()
}
