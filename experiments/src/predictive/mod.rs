//! Does the information predict localization? (issue 28; ours, beyond the paper.) The paper's
//! premise (Sec. V-B) is that a camera pose with more Fisher information is more likely to be
//! localized; Table `tb:rrt_fail_rate` tests it only through planners. Here every localized
//! view of both planners (plan_eval's `views`) and an even sample of free space per condition
//! (rendered and registered the same way) get, at the view's camera pose, each map's metric on
//! the planners' scale and two landmark counts; the ROC AUC of each for registration success,
//! the threshold's confusion with the outcome, and four claims decided by the rules in
//! `experiments/config/predictive.toml` (written before the run). The fourth tests the
//! matchability learned from the SfM tracks ([`fif_colmap::matchability`], issue 28 item 3):
//! GP-det built with it as the landmark selection (`GP-det-tracks`) against GP-det with the view
//! cone, and the landmark count it admits against the geometric selection's.
//!
//! Cases: per condition and landmark set, the planned views (one case) and the free sample in
//! slices of `free.per_case` poses. Rows: one per view ([`Row`], committed in
//! `case_rows.parquet`); tables `summary` (AUC per set and their mean), `claims`, `confusion`,
//! `matchability` (the width and factor learned per landmark set);
//! the page's text `section.md`; figures `predictive_{roc,inliers}_<condition>_<population>`.

mod analysis;
mod auc;
pub mod config;
mod figures;
pub mod predictor;
mod report;
pub mod run;

use std::collections::BTreeMap;

pub use config::Config;
pub use predictor::{Population, Predictor, Row};
pub use run::{Case, MatchabilityRow, Setup};

use crate::harness::{Ctx, Experiment, Result, TableOut};
use crate::layout::Layout;

pub use crate::page::predictive::SECTION_MD;

/// The predictive-validity experiment.
pub struct Predictive;

/// Each map's `eps_FIM` per condition, `(condition, map label)`.
fn thresholds(config: &Config, quick: bool) -> Result<BTreeMap<(String, String), f64>> {
    let inputs = run::Inputs::load(config, quick)?;
    let mut out = BTreeMap::new();
    for c in &config.conditions {
        let spec = inputs.rrt.build_for(c)?;
        for v in config.all_maps()? {
            let eps = crate::planning::threshold_for(&v, &spec)
                .map_err(crate::harness::HarnessError::Experiment)?;
            out.insert((c.clone(), v.label()), eps);
        }
    }
    Ok(out)
}

impl Experiment for Predictive {
    const NAME: &'static str = "predictive";
    /// 2: the tracks' matchability (GP-det-tracks, the tracks count, claim C4).
    const REVISION: u32 = 2;
    const CASE_LISTS: &'static [&'static str] = &["conditions", "landmark_sets", "free.poses"];
    const PARALLEL: bool = false;
    type Config = Config;
    type Case = Case;
    type Row = Row;
    type Setup = Setup;

    fn cases_at(config: &Config, layout: &Layout) -> Result<Vec<Case>> {
        config.check()?;
        let mut out = Vec::new();
        for c in &config.conditions {
            for l in &config.landmark_sets {
                let case = |population, first, count| Case {
                    population,
                    condition: c.clone(),
                    landmarks: l.clone(),
                    first,
                    count,
                    inputs: run::case_inputs(config, layout, population, c, l),
                };
                out.push(case(Population::Planned, 0, 0));
                let mut first = 0;
                while first < config.free.poses {
                    let n = config.free.per_case.min(config.free.poses - first);
                    out.push(case(Population::Free, first, n));
                    first += n;
                }
            }
        }
        Ok(out)
    }

    fn case_inputs(case: &Case, _layout: &Layout) -> Vec<std::path::PathBuf> {
        case.inputs.clone()
    }

    fn case_id(case: &Case) -> String {
        case.id()
    }

    fn setup_in(config: &Config, layout: &Layout, quick: bool) -> Result<Setup> {
        Setup::new(config, layout, quick)
    }

    fn run(case: &Case, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        run::run(case, ctx.config, ctx.setup()?)
    }

    fn tables(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        let eps = thresholds(ctx.config, ctx.quick)?;
        let setup = ctx.setup()?;
        let mut out = setup.with_analysed(ctx.config, rows, |analysed| {
            Ok::<_, crate::harness::HarnessError>(vec![
                TableOut::of("summary", &report::auc_rows(ctx.config, analysed))?,
                TableOut::of("claims", &report::claim_rows(ctx.config, analysed))?,
                TableOut::of("confusion", &report::confusion_rows(ctx.config, rows, &eps))?,
            ])
        })?;
        if ctx.config.tracks.is_some() {
            let fits = setup.matchability_rows(ctx.config)?;
            out.push(TableOut::of("matchability", &fits)?);
        }
        Ok(out)
    }

    fn figures(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        ctx.setup()?.with_analysed(ctx.config, rows, |analysed| {
            figures::draw(rows, analysed, ctx)
        })
    }

    fn documents(rows: &[Row], ctx: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        let eps = thresholds(ctx.config, ctx.quick)?;
        let setup = ctx.setup()?;
        let fits = match ctx.config.tracks {
            Some(_) => setup.matchability_rows(ctx.config)?,
            None => Vec::new(),
        };
        let text = setup.with_analysed(ctx.config, rows, |analysed| {
            report::markdown(
                ctx.config,
                &report::auc_rows(ctx.config, analysed),
                &report::claim_rows(ctx.config, analysed),
                &report::confusion_rows(ctx.config, rows, &eps),
                &fits,
            )
        });
        Ok(vec![(SECTION_MD.to_string(), text)])
    }
}
