//! The one experiment harness, modelled on OMPL's benchmark tools (one record per run, one
//! statistics step over the records) and ann-benchmarks (one config per experiment, one runner,
//! one module that owns the result paths).
//!
//! An experiment is a type implementing [`Experiment`]: its config (serde, read from a TOML
//! file that is the single source of its parameters), its cases (the independent units of work:
//! one map, one pose set, one planning run), the rows a case produces (serde records), and the
//! tables and figures made from all rows. [`main`] owns everything else:
//! - the command line ([`cli::Args`]): `--config`, `--quick` (lays `<stem>.quick.toml` over the
//!   config), `--out ROOT`, `--only CASE`, `--shard i/n`;
//! - the output root ([`crate::layout::Layout`]): `results/` + `figures/` of the repository by
//!   default, `out/quick/` for `--quick`, so a quick run never touches committed files;
//! - the resume marker per case ([`resume`]: the rows stored under a hash of what the case reads,
//!   checksummed, with the experiment's revision and the commit that computed them);
//! - parallelism across cases (rayon) where [`Experiment::PARALLEL`] allows it;
//! - progress, and provenance (`run.json`: merged config, commit, revision, the cases computed,
//!   resumed and stale, every commit that computed a row, the compute time of the data), and
//!   the per-case record (`cases.csv`: key, revision, commit, seconds) with every row tagged
//!   with its case (`case_rows.parquet`), so that any number traces back to its case;
//! - tables from rows by serde ([`table::table`]), written as CSV + Parquet.

pub mod cells;
pub mod cli;
pub mod code;
pub mod config;
mod error;
pub mod lock;
pub mod provenance;
pub mod resume;
mod runner;
pub mod shard;
pub mod table;
pub mod workers;

use std::sync::OnceLock;

use fif_report::Table;
use serde::Serialize;
use serde::de::DeserializeOwned;

pub use error::{HarnessError, Result};
pub use runner::{main, run};

use crate::layout::Layout;

/// One experiment of the paper: config -> cases -> rows -> tables and figures.
pub trait Experiment: Sized {
    /// The name: the config file's stem, the results folder and the binary.
    const NAME: &'static str;
    /// The revision of what the cases compute: bump it with every change to the code that can
    /// change a case's rows (a fix, a new column, another algorithm). A marker of another
    /// revision is stale: it is rerun, or with `--keep-stale` read and counted as stale in
    /// `run.json` and on the results page, never read silently ([`resume`]).
    const REVISION: u32;
    /// The config keys (dotted paths, `planning.variants`) that only enumerate the cases, each
    /// case carrying its own entry (a map, a seed, a condition): they are left out of the case
    /// keys, so that adding a map runs only that map's cases. Every other key is in every case's
    /// key. A listed key the config lacks is an error.
    const CASE_LISTS: &'static [&'static str];
    /// Whether cases may run in parallel (false for timing measurements).
    const PARALLEL: bool = true;
    /// The parameters, read from `experiments/config/<NAME>.toml` (no Rust defaults).
    type Config: Serialize + DeserializeOwned + Sync;
    /// One independent unit of work.
    type Case: Serialize + Sync;
    /// One record of the results (a flat struct: it becomes a table row).
    type Row: Serialize + DeserializeOwned + Clone + Send;
    /// What every case shares (landmarks, lattice, poses), made once from the config, and only
    /// when some case must run or the report needs it.
    type Setup: Send + Sync;

    /// The cases of `config`, in a fixed order (shards and tables follow it). An experiment
    /// implements this or [`Experiment::cases_at`].
    fn cases(_config: &Self::Config) -> Result<Vec<Self::Case>> {
        Err(HarnessError::Experiment(format!(
            "{}: implements neither cases nor cases_at",
            Self::NAME
        )))
    }
    /// The cases of `config` under the output `layout`: for an experiment whose cases are the
    /// results of another (the localization of planned runs). Defaults to [`Experiment::cases`].
    fn cases_at(config: &Self::Config, _layout: &Layout) -> Result<Vec<Self::Case>> {
        Self::cases(config)
    }
    /// Files the result of `case` depends on besides the config (another stage's outputs, such
    /// as a landmark set): their contents are part of the case's resume key, so a case reruns
    /// when they change. Defaults to none.
    fn case_inputs(_case: &Self::Case, _layout: &Layout) -> Vec<std::path::PathBuf> {
        Vec::new()
    }
    /// A short unique name of `case` (`--only` takes it; its marker file is named after it).
    fn case_id(case: &Self::Case) -> String;
    /// The shared set-up. An experiment implements this or [`Experiment::setup_at`].
    fn setup(_config: &Self::Config) -> Result<Self::Setup> {
        Err(HarnessError::Experiment(format!(
            "{}: implements neither setup nor setup_at",
            Self::NAME
        )))
    }
    /// The shared set-up of a run under the output `layout` (for set-ups that read another
    /// experiment's results). Defaults to [`Experiment::setup`].
    fn setup_at(config: &Self::Config, _layout: &Layout) -> Result<Self::Setup> {
        Self::setup(config)
    }
    /// The shared set-up of a run under `layout`, told whether it is a quick run (for set-ups
    /// that load other experiments' configs with their quick overlays). Defaults to
    /// [`Experiment::setup_at`].
    fn setup_in(config: &Self::Config, layout: &Layout, _quick: bool) -> Result<Self::Setup> {
        Self::setup_at(config, layout)
    }
    /// Runs one case.
    fn run(case: &Self::Case, ctx: &Ctx<'_, Self>) -> Result<Vec<Self::Row>>;
    /// The tables made from all rows (in case order), written to the results folder.
    fn tables(rows: &[Self::Row], ctx: &Ctx<'_, Self>) -> Result<Vec<TableOut>>;
    /// The figures made from all rows, written to the figures folder.
    fn figures(_rows: &[Self::Row], _ctx: &Ctx<'_, Self>) -> Result<()> {
        Ok(())
    }
    /// Text files made from all rows, `(file name, text)`, written to the results folder (and
    /// printed): e.g. a Markdown table in the paper's layout.
    fn documents(_rows: &[Self::Row], _ctx: &Ctx<'_, Self>) -> Result<Vec<(String, String)>> {
        Ok(Vec::new())
    }
}

/// A table to write: `<results>/<stem>.{csv,parquet}`, and optionally as Markdown.
pub struct TableOut {
    /// The file stem (`summary`, `raw`).
    pub stem: &'static str,
    /// The table.
    pub table: Table,
    /// `(file stem, digits)`: also write `<results>/<file stem>.md` with that many decimals
    /// (and print it).
    pub markdown: Option<(&'static str, usize)>,
}

impl TableOut {
    /// The table of `rows` (columns from the row type) as `stem`.
    pub fn of<R: Serialize>(stem: &'static str, rows: &[R]) -> Result<Self> {
        Ok(Self {
            stem,
            table: table::table(rows)?,
            markdown: None,
        })
    }

    /// The table of `rows` as the artifact `a` (the experiment writing it must be `a`'s).
    pub fn artifact<R: Serialize>(a: &crate::layout::Artifact<R>, rows: &[R]) -> Result<Self> {
        Self::of(a.stem, rows)
    }

    /// Also write it as `<file>.md` with `digits` decimals.
    pub fn with_markdown(mut self, file: &'static str, digits: usize) -> Self {
        self.markdown = Some((file, digits));
        self
    }
}

/// What a case sees: the config, the output layout, whether this is a quick run, and the shared
/// set-up (made on first use).
pub struct Ctx<'a, E: Experiment> {
    /// The config.
    pub config: &'a E::Config,
    /// Where outputs go.
    pub layout: &'a Layout,
    /// A `--quick` run?
    pub quick: bool,
    setup: OnceLock<std::result::Result<E::Setup, String>>,
}

impl<'a, E: Experiment> Ctx<'a, E> {
    /// A context over `config` and `layout`.
    pub fn new(config: &'a E::Config, layout: &'a Layout, quick: bool) -> Self {
        Self {
            config,
            layout,
            quick,
            setup: OnceLock::new(),
        }
    }

    /// The shared set-up (made by [`Experiment::setup`] on the first call).
    pub fn setup(&self) -> Result<&E::Setup> {
        self.setup
            .get_or_init(|| {
                E::setup_in(self.config, self.layout, self.quick).map_err(|e| e.to_string())
            })
            .as_ref()
            .map_err(|e| HarnessError::Experiment(e.clone()))
    }

    /// This experiment's results folder.
    pub fn results(&self) -> std::path::PathBuf {
        self.layout.results(E::NAME)
    }

    /// The figures folder.
    pub fn figures(&self) -> &std::path::Path {
        self.layout.figures()
    }
}
