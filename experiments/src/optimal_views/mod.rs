//! Fig. `sim_orient_boxplot`: at random positions, the optical axis maximising det, smallest
//! eigenvalue and trace for each field, against the one the point cloud picks; and Fig. `sim_viz`:
//! top views of the optimal views over structured landmark layouts.
//!
//! Sampling: see [`search::best_axis`]. Positions are snapped to the nearest lattice point and
//! every map is evaluated there, so the comparison isolates the visibility models from the
//! discretisation. One case per map; a row per (map, metric, position).

pub mod claims;
mod config;
mod failure_case;
mod figures;
mod run;
pub mod search;
pub mod views;

pub use config::Config;
pub use run::{Row, Setup};

use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The optimal-views experiment.
pub struct OptimalViews;

/// One line of the summary: the angle statistics of one (map, metric).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The map.
    pub map: String,
    /// The metric.
    pub metric: String,
    /// Median angle to the PC optimum (deg).
    pub median_deg: f64,
    /// 25th percentile (deg).
    pub p25_deg: f64,
    /// 75th percentile (deg).
    pub p75_deg: f64,
    /// Positions.
    pub n: u64,
    /// Percentage of positions whose optimal view is more than 45 deg from horizontal (the paper's failure
    /// case (f): views vertical to the xy plane).
    pub steep_pct: f64,
    /// The same for the point cloud's optimal views.
    pub pc_steep_pct: f64,
}

impl Experiment for OptimalViews {
    const NAME: &'static str = "optimal_views";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["maps"];
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<String>> {
        for m in config.maps.iter().chain(&config.layout_maps) {
            m.parse::<crate::MapName>()?;
        }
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
        let elevation = run::grouped(rows, |r| r.elevation_deg);
        let pc_elevation = run::grouped(rows, |r| r.pc_elevation_deg);
        let summary: Vec<SummaryRow> = run::groups(rows)
            .into_iter()
            .zip(elevation.iter().zip(&pc_elevation))
            .map(|((map, metric, angles), (e, pe))| {
                let (med, p25, p75) = crate::median_iqr(&angles);
                SummaryRow {
                    map: map.into(),
                    metric: metric.into(),
                    median_deg: med,
                    p25_deg: p25,
                    p75_deg: p75,
                    n: angles.len() as u64,
                    steep_pct: run::steep_pct(&e.2),
                    pc_steep_pct: run::steep_pct(&pe.2),
                }
            })
            .collect();
        Ok(vec![
            TableOut::of("raw", rows)?,
            TableOut::of("summary", &summary)?,
            TableOut::of("views", &views::compute(ctx)?)?,
        ])
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::box_plots(rows, ctx)?;
        figures::top_views(ctx)
    }
}
