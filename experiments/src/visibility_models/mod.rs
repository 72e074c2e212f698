//! The visibility-model figures: `sigmoid_vis` (eq. `sigmoid_vis_func` for several k_s),
//! `quad_approx_eg` (eq. `quad_vis_approx` for several v_alpha and alpha), `sim_quad_vis` (the two
//! quadratics of the simulation), `1st_order_poly` (p = 1 of eq. `poly_vis_approx`), and the GP
//! (eq. `gp_vis_approx`) and monotone-polynomial fits against the sigmoid, whose errors are the
//! rows (`results/visibility_models/summary.csv`).
//!
//! One case per fitted model (a shipped GP or a monotone polynomial of some order).

pub mod claims;
mod config;
mod curves;
mod fits;

pub use config::Config;
pub use fits::{Fit, Row};

use crate::harness::{Ctx, Experiment, Result, TableOut};

/// The visibility-models experiment.
pub struct VisibilityModels;

impl Experiment for VisibilityModels {
    const NAME: &'static str = "visibility_models";
    const REVISION: u32 = 1;
    const CASE_LISTS: &'static [&'static str] = &["gp_samples", "poly_orders"];
    type Config = Config;
    type Case = Fit;
    type Row = Row;
    type Setup = ();

    fn cases(config: &Config) -> Result<Vec<Fit>> {
        let gp = config.gp_samples.iter().map(|&n| Fit::Gp(n));
        Ok(gp
            .chain(config.poly_orders.iter().map(|&p| Fit::Poly(p)))
            .collect())
    }

    fn case_id(fit: &Fit) -> String {
        match fit {
            Fit::Gp(n) => format!("gp-{n}"),
            Fit::Poly(p) => format!("poly-{p}"),
        }
    }

    fn setup(_: &Config) -> Result<()> {
        Ok(())
    }

    fn run(fit: &Fit, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        Ok(vec![fits::evaluate(*fit, &curves::thetas(ctx.config))?.0])
    }

    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![TableOut::of("summary", rows)?])
    }

    fn figures(_: &[Row], ctx: &Ctx<'_, Self>) -> Result<()> {
        curves::draw(ctx.config, ctx.layout)?;
        fits::draw(ctx)
    }
}
