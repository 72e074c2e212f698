//! Table `tb:sim_fim_acc`: the relative Frobenius difference (eq. `fim_rel_diff`) of the FIM
//! from each field against the exact point-cloud FIM, at random poses.
//! - `nearest`: the field's FIM at the nearest lattice point vs the PC FIM at that lattice point
//!   (the paper's protocol: isolates the visibility model from the discretisation);
//! - `trilinear`: the interpolated FIM vs the PC FIM at the pose itself (the practical use).
//!
//! One case per map; a row per (map, query mode, pose); the summary per (map, query mode).

pub mod claims;
mod config;
mod run;
mod tables;

pub use config::Config;
pub use run::{Row, Setup};
pub use tables::SummaryRow;

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The accuracy experiment.
pub struct Accuracy;

impl Experiment for Accuracy {
    const NAME: &'static str = "accuracy";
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
        run::run(map, ctx.setup()?)
    }

    fn tables(rows: &[Row], _ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::of("raw", rows)?,
            TableOut::artifact(&tables::SUMMARY, &tables::summary(rows))?.with_markdown("table", 2),
        ])
    }
}
