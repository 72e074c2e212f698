//! Table `tb:sim_complexity`: build time and memory of each field, and the time per query of the
//! full FIM (nearest lattice point) and of det, smallest eigenvalue and trace (trilinear), for the
//! point cloud and every map, over random poses. A query time is one pass over the poses divided
//! by their number; we report the median and the 10th/90th percentiles over repetitions.
//!
//! Beside each number, its place against the machine's limits measured in the same run (case
//! `limits`, [`limits`]): a build's achieved GFLOP/s and exp/s against the single-core FMA peak
//! and exp rate times its threads, a query's bytes read and GB/s against the triad bandwidth
//! (the work counted from the sizes, [`work`]).
//!
//! One case per map (the limits first, then the point cloud); cases run one after the other
//! (they are timed).

pub mod claims;
mod config;
pub mod limits;
mod markdown;
mod run;
pub mod work;

pub use config::Config;
pub use run::{Row, Setup};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The timing experiment.
pub struct Timing;

impl Experiment for Timing {
    const NAME: &'static str = "timing";
    /// 2: each field's build phases on one thread (stage `phase`); 3: the trace query at the
    /// nearest lattice point, and the read bandwidth of each cache level beside each query; 4: that
    /// bandwidth read with 32 partial sums; 5: per cache level (half its size read), each query
    /// set against the level that holds the bytes its timed poses touch; 6: the levels named by
    /// their cache (`read_l1` ... `read_mem`), classified by capacity.
    const REVISION: u32 = 6;
    const CASE_LISTS: &'static [&'static str] = &["maps"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = String;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<String>> {
        for m in &config.maps {
            m.parse::<crate::MapName>()?;
        }
        Ok([run::LIMITS, "PC"]
            .into_iter()
            .map(String::from)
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
        if map == run::LIMITS {
            run::limits(setup)
        } else if map == "PC" {
            run::point_cloud(setup)
        } else {
            run::field(map, setup)
        }
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        let (limits, measured): (Vec<Row>, Vec<Row>) = run::with_ratios(rows)
            .into_iter()
            .partition(|r| r.map == run::LIMITS);
        Ok(vec![
            TableOut::of("summary", &measured)?,
            TableOut::of("limits", &limits)?,
        ])
    }

    fn documents(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        let rows = run::with_ratios(rows);
        Ok(vec![(
            "table.md".into(),
            markdown::table(&rows, ctx.config)?,
        )])
    }
}
