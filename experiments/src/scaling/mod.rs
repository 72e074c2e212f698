//! How the cost grows (issue 15): time per query of the point cloud and of each field as the
//! landmark count grows (FIM, det and trace; nearest and trilinear; random poses and poses along
//! a trajectory; one call per pose and batched), where each field overtakes the point cloud, and
//! the build time and memory of each field as the landmark count and the lattice grow (within a
//! memory budget). The paper's argument (Sec. V-A): a field query costs the same whatever the
//! number of landmarks, a point-cloud query grows linearly with it; the build and the memory are
//! the price.
//!
//! Cases: one per (sweep, map, size); they run one after the other (they are timed).

pub mod claims;
mod config;
mod figures;
mod markdown;
pub mod queries;
mod run;
pub mod tables;

pub use config::Config;
pub use run::{Case, Row, SWEEPS, Setup};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The scaling experiment.
pub struct Scaling;

impl Experiment for Scaling {
    const NAME: &'static str = "scaling";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] =
        &["maps", "landmark_counts", "lattice_subdivisions"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = Case;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<Case>> {
        config.check()?;
        let mut cases = Vec::new();
        for &n in &config.landmark_counts {
            for map in std::iter::once("PC").chain(config.maps.iter().map(String::as_str)) {
                cases.push(Case {
                    sweep: SWEEPS[0].into(),
                    map: map.into(),
                    size: n,
                });
            }
        }
        for &k in &config.lattice_subdivisions {
            for map in &config.maps {
                cases.push(Case {
                    sweep: SWEEPS[1].into(),
                    map: map.clone(),
                    size: k,
                });
            }
        }
        Ok(cases)
    }

    fn case_id(case: &Case) -> String {
        format!("{}-{}-{}", case.sweep, case.map, case.size)
    }

    fn setup(config: &Config) -> Result<Setup> {
        Setup::new(config)
    }

    fn run(case: &Case, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(case, ctx.setup()?)
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![
            TableOut::of("raw", rows)?,
            TableOut::of("summary", &tables::summary(rows))?,
            TableOut::of("build", &tables::build_summary(rows))?,
        ])
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(rows, ctx)
    }

    fn documents(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        Ok(vec![(
            "table.md".into(),
            markdown::table(rows, &tables::summary(rows)),
        )])
    }
}
