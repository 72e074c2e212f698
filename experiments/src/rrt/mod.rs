//! Sec. VI-B "RRT*": perception-aware RRT* in the warehouse with each map variant of Table
//! `tb:rrt_fail_rate` (No Info, PC-det/trace, GP-det/trace, Quad-det/trace-0.5/0.8) as the
//! information-threshold part of the state validity, per scene condition, landmark set (r2-a20,
//! r1-a30), start/goal configuration (bottom, diagonal, top) and sampler seed.
//!
//! Validity of a state (position, yaw) = ESDF clearance > robot radius AND
//! `metric(T_WB T_BC) >= eps_FIM` (Sec. V-B; 10 landmarks at 1-3 m). One case per run; its
//! folder ([`crate::layout::Layout::run_dir`]) holds the files of [`files`]. Tables:
//! `summary` (one row per run, with how often the information term refused a state and whether
//! it never did: an inert run), `variants` (per condition and map: runs, paths found, inert
//! runs) and `memory` (the fields' bytes vs the ESDF's, Table `tb:plan_sim_spec`).

pub mod config;
mod figures;
pub mod files;
pub mod run;

pub use config::Config;
pub use figures::stem;
pub use run::{Row, Setup};

use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};
use crate::layout::{Layout, RunKey};
use crate::worlds::run_keys;

/// The RRT* experiment.
pub struct Rrt;

/// One row per run (`results/planning/rrt/summary.*`).
pub const SUMMARY: crate::layout::Artifact<Row> = crate::layout::Artifact::new("rrt", "summary");

/// Per condition and map: how many runs found a path and how many were inert.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantRow {
    /// Scene condition.
    pub condition: String,
    /// Map variant.
    pub map: String,
    /// Runs (configurations x landmark sets x seeds).
    pub runs: u64,
    /// Runs without a path to the goal (the paper's X).
    pub no_path: u64,
    /// Runs where the information term never refused a state.
    pub inert: u64,
    /// Mean share of refused information queries (NaN for No Info).
    pub mean_active_fraction: f64,
}

/// One line of Table `tb:plan_sim_spec`'s memory comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemoryRow {
    /// Scene condition.
    pub condition: String,
    /// Landmark set.
    pub landmarks: String,
    /// Map variant, or `ESDF (planning band)`.
    pub map: String,
    /// Bytes.
    pub bytes: u64,
}

impl Experiment for Rrt {
    const NAME: &'static str = "rrt";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] =
        &["maps", "seeds", "worlds.conditions", "worlds.landmark_sets"];
    type Config = Config;
    type Case = RunKey;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<RunKey>> {
        config.check()?;
        let configs = |cond: &str| -> Result<Vec<String>> {
            Ok(config
                .settings(cond)?
                .configurations
                .iter()
                .map(|c| c.name.clone())
                .collect())
        };
        let seeds = |cond: &str| -> Result<Vec<Option<u64>>> {
            Ok(config.seeds_of(cond)?.iter().copied().map(Some).collect())
        };
        run_keys(Self::NAME, &config.worlds, &config.maps, &configs, &seeds)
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

    fn tables(rows: &[Row], _ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::artifact(&SUMMARY, rows)?,
            TableOut::of("variants", &variants(rows))?.with_markdown("variants", 3),
            TableOut::of("memory", &memory(rows))?,
        ])
    }

    fn figures(_rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(ctx)
    }
}

/// The `variants` table: per (condition, map) in row order.
pub fn variants(rows: &[Row]) -> Vec<VariantRow> {
    let mut out: Vec<VariantRow> = Vec::new();
    for r in rows {
        let i = match out
            .iter()
            .position(|v| v.condition == r.condition && v.map == r.map)
        {
            Some(i) => i,
            None => {
                out.push(VariantRow {
                    condition: r.condition.clone(),
                    map: r.map.clone(),
                    runs: 0,
                    no_path: 0,
                    inert: 0,
                    mean_active_fraction: 0.0,
                });
                out.len() - 1
            }
        };
        let v = &mut out[i];
        v.runs += 1;
        v.no_path += u64::from(!r.found);
        v.inert += u64::from(r.inert);
        v.mean_active_fraction += r.info_active_fraction;
    }
    for v in &mut out {
        v.mean_active_fraction /= v.runs.max(1) as f64;
    }
    out
}

/// The `memory` table: each map's bytes once per (condition, landmarks), and each condition's
/// ESDF.
fn memory(rows: &[Row]) -> Vec<MemoryRow> {
    let mut out: Vec<MemoryRow> = Vec::new();
    for r in rows {
        let m = MemoryRow {
            condition: r.condition.clone(),
            landmarks: r.landmarks.clone(),
            map: r.map.clone(),
            bytes: r.map_bytes,
        };
        let e = MemoryRow {
            condition: r.condition.clone(),
            landmarks: "-".into(),
            map: "ESDF (planning band)".into(),
            bytes: r.esdf_bytes,
        };
        for x in [e, m] {
            if !out.contains(&x) {
                out.push(x);
            }
        }
    }
    out
}
