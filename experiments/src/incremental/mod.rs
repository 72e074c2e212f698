//! Sec. VI-C (`subsec:inc_update`): a field that grows while the camera explores. The paper
//! shows this only in a video; here an exploration of the warehouse is replayed in both scene
//! conditions (one case each): along a camera path through the lanes, the block field
//! ([`fif_core::field::BlockField`]) allocates the blocks around the camera, and the landmarks
//! first observed at a step ([`observe`]: in the image, in range, unoccluded) update the blocks
//! within their reach. Per step: blocks, memory, known landmarks, the update's cost, the metric
//! at the camera and along the next poses; at checkpoints a batch build over the same blocks and
//! landmarks, timed and compared. Tables `summary` (the steps), `cells` (the top-view grids),
//! `landmarks`; figures `incremental_top_<condition>.png`, `incremental_<condition>.gif`,
//! `incremental_cost.png`; the claims in [`claims`].

pub mod claims;
mod config;
mod figures;
pub mod known;
pub mod metric;
pub mod observe;
mod run;
pub mod selector;
pub mod world;

pub use config::{Config, Lanes};
pub use run::{Row, Setup};

use fif_scene::Condition;
use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The incremental-field experiment.
pub struct Incremental;

/// A top-view cell of the `cells` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellRow {
    /// Scene condition.
    pub condition: String,
    /// The frame's step.
    pub step: i64,
    /// Cell centre (m).
    pub x: f64,
    /// Cell centre (m).
    pub y: f64,
    /// Best-yaw log det at flight height.
    pub log_det: f64,
}

/// A candidate landmark of the `landmarks` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LandmarkRow {
    /// Scene condition.
    pub condition: String,
    /// Position (m).
    pub x: f64,
    /// Position (m).
    pub y: f64,
    /// Position (m).
    pub z: f64,
    /// The step at which it became known (-1: never observed).
    pub known_at: i64,
}

/// The rows of one record kind.
pub fn of_kind<'a>(rows: &'a [Row], record: &'a str) -> impl Iterator<Item = &'a Row> + 'a {
    rows.iter().filter(move |r| r.record == record)
}

impl Experiment for Incremental {
    const NAME: &'static str = "incremental";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["conditions"];
    // Cases are timed (update vs rebuild): one at a time.
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = Condition;
    type Row = Row;
    type Setup = Setup;

    fn cases(config: &Config) -> Result<Vec<Condition>> {
        config.check()?;
        config.conditions()
    }

    fn case_id(case: &Condition) -> String {
        case.name().into()
    }

    fn setup(config: &Config) -> Result<Setup> {
        Setup::new(config)
    }

    fn run(case: &Condition, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(*case, ctx.config, ctx.setup()?)
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        let steps: Vec<Row> = of_kind(rows, "step").cloned().collect();
        let cells: Vec<CellRow> = of_kind(rows, "cell")
            .map(|r| CellRow {
                condition: r.condition.clone(),
                step: r.step,
                x: r.x,
                y: r.y,
                log_det: r.value,
            })
            .collect();
        let landmarks: Vec<LandmarkRow> = of_kind(rows, "landmark")
            .map(|r| LandmarkRow {
                condition: r.condition.clone(),
                x: r.x,
                y: r.y,
                z: r.z,
                known_at: r.step,
            })
            .collect();
        Ok(vec![
            TableOut::of("summary", &steps)?,
            TableOut::of("cells", &cells)?,
            TableOut::of("landmarks", &landmarks)?,
        ])
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        figures::draw(rows, ctx)
    }
}
