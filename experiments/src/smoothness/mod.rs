//! Fig. `cont_motion_info`: the metric along a pure rotation (steps about the camera y axis from
//! a horizontal camera) and along a straight diagonal translation for the point cloud and several
//! fields (trilinear), each normalised to [0, 1] (the authors' log normalisation and our linear
//! one); and the numbers that quantify the smoothness claim ([`measure`]) under both.
//!
//! One case per map (its field is built once); a row per (map, trajectory, metric, pose).

pub mod claims;
mod config;
mod figures;
pub mod measure;
mod run;

pub use config::Config;
pub use run::{Row, Setup, TRAJECTORIES};

use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The smoothness experiment.
pub struct Smoothness;

/// One line of the summary: the smoothness numbers of one curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The map.
    pub map: String,
    /// `rotation` or `translation`.
    pub trajectory: String,
    /// The metric.
    pub metric: String,
    /// Total variation of the normalised curve.
    pub total_variation: f64,
    /// Total variation of its first difference.
    pub roughness: f64,
    /// Its largest single step.
    pub max_jump: f64,
    /// Total variation under the authors' normalisation (log of the metric to [0, 1]).
    pub log_total_variation: f64,
    /// Roughness under the log normalisation.
    pub log_roughness: f64,
    /// Largest step under the log normalisation.
    pub log_max_jump: f64,
    /// Values <= 0 (no log: left out of the log normalisation).
    pub nonpositive: u64,
}

impl Experiment for Smoothness {
    const NAME: &'static str = "smoothness";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["maps"];
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<String>> {
        config.check()?;
        Ok(config.maps.clone())
    }

    fn case_id(map: &String) -> String {
        map.clone()
    }

    fn setup(config: &Config) -> Result<Setup> {
        Setup::new(config)
    }

    fn run(map: &String, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(map, ctx.config, ctx.setup()?)
    }

    fn tables(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        let rows = run::in_table_order(rows, ctx.config)?;
        let summary: Vec<SummaryRow> = run::curves(&rows)
            .into_iter()
            .map(|c| {
                let (tv, rough, jump) = measure::smoothness(&c.values);
                let (ltv, lrough, ljump) = measure::measures(&measure::log_normalised(&c.values));
                SummaryRow {
                    map: c.map.into(),
                    trajectory: c.trajectory.into(),
                    metric: c.metric.into(),
                    total_variation: tv,
                    roughness: rough,
                    max_jump: jump,
                    log_total_variation: ltv,
                    log_roughness: lrough,
                    log_max_jump: ljump,
                    nonpositive: measure::nonpositive(&c.values) as u64,
                }
            })
            .collect();
        Ok(vec![
            TableOut::of("raw", &rows)?,
            TableOut::of("summary", &summary)?,
        ])
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(&run::in_table_order(rows, ctx.config)?, ctx)
    }
}
