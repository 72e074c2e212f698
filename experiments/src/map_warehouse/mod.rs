//! The warehouse map of Sec. VI-B, per scene condition: a survey of rendered views with known
//! poses, mapped by COLMAP, and the landmark sets `r2-a20` and `r1-a30` (paper: 3,470 and 1,445
//! landmarks in its Unreal warehouse) exported for the planners; a summary of the counts and
//! mapping times and the top view of the landmarks (Fig. `exp_mapping`) per condition.
//!
//! Models are cached under the output root's `cache/warehouse-map/<condition>` (`Layout::cache`)
//! by a key of their inputs: a rerun under the same root reuses them.

mod config;
mod figures;
pub mod run;

pub use config::Config;
pub use run::Row;

use crate::harness::{Ctx, Experiment, HarnessError, Result, TableOut};

/// The mapping stage.
pub struct MapWarehouse;

impl Experiment for MapWarehouse {
    const NAME: &'static str = "map_warehouse";
    /// 2: the landmark sets' tracks and the survey's poses are exported too.
    const REVISION: u32 = 2;
    const CASE_LISTS: &'static [&'static str] = &["conditions"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = ();

    fn cases(config: &Config) -> Result<Vec<String>> {
        config.check()?;
        Ok(config.conditions.clone())
    }

    fn case_id(condition: &String) -> String {
        condition.clone()
    }

    fn setup(_: &Config) -> Result<()> {
        Ok(())
    }

    fn run(condition: &String, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(condition, ctx.config, ctx.layout)
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::of("summary", rows)?.with_markdown("table", 2),
        ])
    }

    fn figures(_: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        for cond in &ctx.config.conditions {
            figures::landmarks(ctx, cond)
                .map_err(|e| HarnessError::Experiment(format!("{cond}: {e}")))?;
        }
        Ok(())
    }
}
