//! An f32 path measured, not assumed (issue 15, item 3). Each field of the paper's setting is
//! built three ways: `f64` (compute and storage), `f32-storage` (an f64 build rounded to f32
//! factors: half the memory and half the bytes a query reads) and `f32` (the build's GEMM in
//! f32 as well, [`fif_core::GemmPrecision::F32`]; the chunk sums, the GP's `K^{-1}` and every
//! query accumulate in f64). Per field and precision: the build time (one thread), the memory,
//! the trilinear query time (FIM and the field's metric) and the error against the f64 field at
//! the accuracy experiment's poses (eq. `fim_rel_diff` for the FIM, relative for the metric).
//! Then the planning decisions: the f32 maps in place of the f64 ones in a warehouse world, for
//! RRT*'s information validity (how many collision-free states change verdict) and for the
//! trajectory optimisation of the paper's settings (how far the optimised trajectories move).
//!
//! Cases run one after the other (they are timed). Table `summary` (one row per measurement)
//! and `table.md`.

pub mod claims;
pub mod config;
mod planning;
mod sim;

pub use config::Config;

use serde::{Deserialize, Serialize};

use crate::harness::{Ctx, Experiment, Result, TableOut};
use crate::layout::Layout;

/// The precision experiment.
pub struct Precision;

/// One unit of work: a field in one precision (`sim`), or one planning variant (`planning`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// `sim` or `planning`.
    pub part: String,
    /// The field (paper notation) or the planning variant.
    pub map: String,
    /// Of [`config::PRECISIONS`] (the planning part: each but `f64`).
    pub precision: String,
    /// Files the rows depend on besides this config (the planning part: the planners' configs
    /// and the landmark set), hashed into the resume key by their names in the output root and
    /// their contents (the runner adds them), not by their paths.
    #[serde(skip)]
    pub inputs: Vec<std::path::PathBuf>,
}

/// One measurement (columns that do not apply are NaN or 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// `sim` (the paper's setting), `rrt` (validity) or `trajopt`.
    pub part: String,
    /// The field or planning variant.
    pub map: String,
    /// `f64`, `f32-storage` or `f32`.
    pub precision: String,
    /// The trajectory setting, or `uniform states` (rrt), or `-`.
    pub setting: String,
    /// Build time (s; sim: median, one thread; rrt: the f32 planning field on all threads).
    pub build_s: f64,
    /// Factor bytes.
    pub bytes: f64,
    /// Factor bytes of the f64 map (rrt rows).
    pub reference_bytes: f64,
    /// Trilinear FIM query (us per pose; information fields).
    pub fim_us: f64,
    /// The field's metric (`det` for information fields, `trace` for trace fields).
    pub metric: String,
    /// Its trilinear query (us per pose).
    pub metric_us: f64,
    /// Eq. `fim_rel_diff` against the f64 field: median over the poses.
    pub fim_err_median: f64,
    /// ... largest.
    pub fim_err_max: f64,
    /// `|m - m_f64| / |m_f64|` of the metric: median.
    pub metric_err_median: f64,
    /// ... largest.
    pub metric_err_max: f64,
    /// Collision-free states compared (rrt).
    pub states: u64,
    /// Of them, admitted by the f64 map.
    pub admitted_f64: u64,
    /// States whose verdict differs between the maps.
    pub flips: u64,
    /// `|value / eps_FIM|` difference between the maps: median over the states.
    pub ratio_diff_median: f64,
    /// ... largest.
    pub ratio_diff_max: f64,
    /// Largest distance between the two optimised trajectories at the same time (m).
    pub max_position_diff_m: f64,
    /// Largest distance between the f64 trajectory and the one optimised with the f64 map's
    /// threshold moved by 1e-7 (relative): the optimiser's own sensitivity, for scale (m).
    pub nudged_shift_m: f64,
    /// Relative difference of their final costs.
    pub cost_rel_diff: f64,
    /// L-BFGS iterations with the f64 map.
    pub iterations_f64: u64,
    /// ... with the f32 map.
    pub iterations_f32: u64,
}

impl Row {
    /// A row of `part` with nothing measured.
    pub fn new(part: &str, map: &str, precision: &str) -> Self {
        Self {
            part: part.into(),
            map: map.into(),
            precision: precision.into(),
            setting: "-".into(),
            build_s: f64::NAN,
            bytes: f64::NAN,
            reference_bytes: f64::NAN,
            fim_us: f64::NAN,
            metric: "-".into(),
            metric_us: f64::NAN,
            fim_err_median: f64::NAN,
            fim_err_max: f64::NAN,
            metric_err_median: f64::NAN,
            metric_err_max: f64::NAN,
            states: 0,
            admitted_f64: 0,
            flips: 0,
            ratio_diff_median: f64::NAN,
            ratio_diff_max: f64::NAN,
            max_position_diff_m: f64::NAN,
            nudged_shift_m: f64::NAN,
            cost_rel_diff: f64::NAN,
            iterations_f64: 0,
            iterations_f32: 0,
        }
    }
}

/// What the cases share.
pub struct Setup {
    sim: sim::SimSetup,
    planning: planning::PlanSetup,
}

impl Experiment for Precision {
    const NAME: &'static str = "precision";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["maps", "precisions", "planning.variants"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = Case;
    type Row = Row;
    type Setup = Setup;

    fn cases_at(config: &Config, layout: &Layout) -> Result<Vec<Case>> {
        config.check()?;
        let mut cases = Vec::new();
        for m in &config.maps {
            for p in &config.precisions {
                cases.push(Case {
                    part: "sim".into(),
                    map: m.clone(),
                    precision: p.clone(),
                    inputs: Vec::new(),
                });
            }
        }
        for p in config.precisions.iter().filter(|p| *p != "f64") {
            for v in &config.planning.variants {
                cases.push(Case {
                    part: "planning".into(),
                    map: v.clone(),
                    precision: p.clone(),
                    inputs: planning::PlanSetup::inputs(config, layout),
                });
            }
        }
        Ok(cases)
    }

    fn case_inputs(case: &Case, _layout: &Layout) -> Vec<std::path::PathBuf> {
        case.inputs.clone()
    }

    fn case_id(case: &Case) -> String {
        format!("{}/{}/{}", case.part, case.map, case.precision)
    }

    fn setup_in(config: &Config, layout: &Layout, quick: bool) -> Result<Setup> {
        Ok(Setup {
            sim: sim::SimSetup::new(config)?,
            planning: planning::PlanSetup::new(config, layout, quick)?,
        })
    }

    fn run(case: &Case, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        let s = ctx.setup()?;
        match case.part.as_str() {
            "sim" => sim::run(&case.map, &case.precision, &s.sim),
            _ => planning::run(&case.map, &case.precision, &s.planning),
        }
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![TableOut::of("summary", rows)?])
    }
}
