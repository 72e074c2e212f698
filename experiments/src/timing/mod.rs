//! Table `tb:sim_complexity`: build time and memory of each field, and the time per query of the
//! full FIM (nearest lattice point) and of det, smallest eigenvalue and trace (trilinear), for the
//! point cloud and every map, over random poses. A query time is one pass over the poses divided
//! by their number; we report the median and the 10th/90th percentiles over repetitions.
//!
//! One case per map (the point cloud first); cases run one after the other (they are timed).

pub mod claims;
mod config;
mod markdown;
mod run;

pub use config::Config;
pub use run::{Row, Setup};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The timing experiment.
pub struct Timing;

impl Experiment for Timing {
    const NAME: &'static str = "timing";
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<String>> {
        for m in &config.maps {
            m.parse::<crate::MapName>()?;
        }
        Ok(std::iter::once("PC".to_string())
            .chain(config.maps.iter().cloned())
            .collect())
    }

    fn case_id(map: &String) -> String {
        map.clone()
    }

    fn setup(config: &Config) -> Result<Setup> {
        Setup::new(config)
    }

    fn run(map: &String, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        let setup = ctx.setup()?;
        if map == "PC" {
            run::point_cloud(setup)
        } else {
            run::field(map, setup)
        }
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![TableOut::of("summary", rows)?])
    }

    fn documents(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        Ok(vec![(
            "table.md".into(),
            markdown::table(rows, ctx.config)?,
        )])
    }
}
