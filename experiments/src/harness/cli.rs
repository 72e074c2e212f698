//! The command line every experiment binary takes.

use std::path::PathBuf;

use super::shard::Shard;

/// Arguments of an experiment binary (the same for every experiment).
#[derive(clap::Parser, Debug, Clone)]
pub struct Args {
    /// TOML config (default: `experiments/config/<experiment>.toml`).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The CI-sized run: lays `<config stem>.quick.toml` over the config and writes under
    /// `out/quick/` unless `--out` is given.
    #[arg(long)]
    pub quick: bool,
    /// Output root: results go to `ROOT/results/<experiment>/`, figures to `ROOT/figures/`,
    /// resume markers to `ROOT/state/<experiment>/` (default: the repository's `results/`,
    /// `figures/` and `out/state/`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only these cases (comma separated case ids; an id ending in `*` picks every case
    /// it is a prefix of, `paper-like/*`); tables and figures are not written.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Override one config key (repeatable): `--set rrt.time_budget_s=5.0`,
    /// `--set 'maps=["No Info"]'`; a key the config lacks is refused.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Run only shard `i` of `n` of the cases (tables and figures come from a run without it,
    /// which picks up every shard's stored rows).
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Run the cases in this many processes (each takes a share of the cases, as with
    /// `--shard`), then make the tables from their stored rows. For a stage bound by one
    /// interpreter, such as the COLMAP registration; 1: in this process.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub workers: u16,
    /// Read the markers of cases computed at another revision of the experiment, or by another
    /// commit whose code (what the cases run: [`super::code`]) differs from this tree's or
    /// cannot be told apart (stale), as their results instead of rerunning them; `run.json`
    /// and the results page count them as stale. Without it a stale case is rerun.
    #[arg(long)]
    pub keep_stale: bool,
    /// Compute nothing: make the tables and figures from the markers of runs under these output
    /// roots (repeatable; e.g. one per `--shard`, each run with its own `--out`). Every case
    /// must be there exactly once, under its current key and revision, or nothing is written.
    #[arg(long, value_name = "ROOT", conflicts_with_all = ["shard", "only", "workers", "keep_stale"])]
    pub merge: Vec<PathBuf>,
    /// The id of the run this process belongs to (set by `--workers` for its workers).
    #[arg(long, hide = true)]
    pub run_id: Option<String>,
}

impl Args {
    /// The config file of `experiment`: `--config`, else `experiments/config/<experiment>.toml`
    /// under the current folder, else the one of the source tree this binary was built from.
    pub fn config_path(&self, experiment: &str) -> PathBuf {
        match &self.config {
            Some(c) => c.clone(),
            None => super::config::default_path(experiment),
        }
    }
}
