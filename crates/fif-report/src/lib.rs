//! # fif-report: result tables and figures
//!
//! The only crate that depends on polars and plotters (both are heavy to compile; nothing else
//! waits for them).
//! - [`table`]: named columns -> a polars `DataFrame`, written atomically as CSV and Parquet,
//!   read back, and rendered as Markdown (tables in the results page are generated from data,
//!   never typed in).
//! - [`figure`]: line charts, box plots, quiver (top-view arrow) plots and cumulative histograms,
//!   each written as PNG and SVG with a bundled font (no system fonts needed). Each kind is a
//!   spec that computes what it draws, so tests check it without pixels: [`line::LineChart`],
//!   [`boxplot::BoxPlot`], [`quiver::Quiver`], [`top_view::TopView`]; axis ranges come from the
//!   data ([`axis`]), legends sit beside the plot ([`legend`]), colours from [`palette`].
//! - [`loglog`]: log-log panels of cost against size, the legend outside the panels.
//! - [`provenance`]: the `run.json` beside every result: config, seed, git revision, machine.

#[cfg(test)]
mod audit;
pub mod axis;
pub mod block_view;
pub mod boxplot;
pub mod colour_bar;
pub mod figure;
pub mod legend;
pub mod line;
pub mod loglog;
pub mod palette;
pub mod panels;
pub mod provenance;
pub mod quiver;
pub mod table;
pub mod top_view;

pub use figure::{
    Arrow, Series, box_plot, cumulative, line_chart, line_charts, quiver, quiver_plot,
};
pub use loglog::{LogLine, LogLogFigure, LogLogPanel, loglog_figure};
pub use table::Table;

/// Errors of the reporting crate, naming the file concerned.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// polars failed.
    #[error("{path}: table error: {why}")]
    Table {
        /// The file.
        path: String,
        /// polars' message.
        why: String,
    },
    /// plotters failed (no file is left behind).
    #[error("{path}: figure error: {why}")]
    Figure {
        /// The file.
        path: String,
        /// plotters' message.
        why: String,
    },
    /// File system.
    #[error("{path}: {why}")]
    Io {
        /// The file.
        path: String,
        /// The OS message.
        why: String,
    },
}

/// Short alias.
pub type Result<T> = std::result::Result<T, ReportError>;

/// A temporary sibling of `p` that keeps the real extension last (plotters picks the image
/// format from it): `dir/.stem.tmpPID.ext`. Figures are drawn there and renamed into place, so
/// an interrupted run never leaves a half-written image.
pub(crate) fn tmp_sibling(p: &std::path::Path) -> std::path::PathBuf {
    let part = |o: Option<&std::ffi::OsStr>| o.map(|n| n.to_string_lossy().into_owned());
    let stem = part(p.file_stem()).unwrap_or_default();
    let ext = part(p.extension()).unwrap_or_default();
    p.with_file_name(format!(".{stem}.tmp{}.{ext}", std::process::id()))
}
