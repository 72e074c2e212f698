//! `scaling_query.png`: time per query against the landmark count, one line per map, random poses
//! solid and trajectory poses dashed (one call per pose); `scaling_build.png`: build time and
//! memory against the landmark count and the lattice size. Log-log, the paper's operating point
//! (1000 landmarks, 3249 lattice points) marked.

use fif_report::{LogLine, LogLogFigure, LogLogPanel, loglog_figure};

use super::Scaling;
use super::run::Row;
use super::tables::PAPER_POINT;
use crate::harness::{Ctx, Result};

/// The maps in row order (`PC` first when present): their colour is their index.
fn maps(rows: &[Row]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        if !out.contains(&r.map) {
            out.push(r.map.clone());
        }
    }
    out
}

/// The (x, y) points of `rows` matching `keep`, sorted by x.
fn line(
    rows: &[Row],
    keep: impl Fn(&Row) -> bool,
    xy: impl Fn(&Row) -> (f64, f64),
) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = rows.iter().filter(|r| keep(r)).map(xy).collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    p
}

fn query_panel(rows: &[Row], maps: &[String], metric: &str, at: &str) -> LogLogPanel {
    let mut lines = Vec::new();
    for (c, m) in maps.iter().enumerate() {
        for (poses, dashed) in [("random", false), ("trajectory", true)] {
            let want_at = if m == "PC" { "exact" } else { at };
            let points = line(
                rows,
                |r| {
                    r.sweep == "landmarks"
                        && r.stage == "query"
                        && &r.map == m
                        && r.metric == metric
                        && r.at == want_at
                        && r.poses == poses
                        && r.mode == "single"
                },
                |r| (r.landmarks as f64, r.median_us),
            );
            if !points.is_empty() {
                lines.push(LogLine {
                    name: m.clone(),
                    colour: c,
                    dashed,
                    points,
                });
            }
        }
    }
    let title = if metric == "fim" {
        format!("FIM ({at})")
    } else {
        format!("{metric} ({at})")
    };
    LogLogPanel {
        title,
        x_label: "landmarks".into(),
        y_label: "time per query (us)".into(),
        lines,
        mark: Some((PAPER_POINT.0 as f64, "paper: 1000".into())),
    }
}

fn build_panel(rows: &[Row], maps: &[String], sweep: &str, memory: bool) -> LogLogPanel {
    let lines = maps
        .iter()
        .enumerate()
        // The point cloud has no build and no lattice: only its memory against the landmarks.
        .filter(|(_, m)| m.as_str() != "PC" || (memory && sweep == "landmarks"))
        .map(|(c, m)| LogLine {
            name: m.clone(),
            colour: c,
            dashed: false,
            points: line(
                rows,
                |r| r.sweep == sweep && r.stage == "build" && &r.map == m && r.status == "ok",
                |r| {
                    let x = if sweep == "landmarks" {
                        r.landmarks
                    } else {
                        r.lattice_points
                    };
                    let y = if memory {
                        r.bytes / 1e6
                    } else {
                        r.median_us / 1e6
                    };
                    (x as f64, y)
                },
            ),
        })
        .collect();
    let (x_label, mark) = if sweep == "landmarks" {
        (
            "landmarks",
            (PAPER_POINT.0 as f64, "paper: 1000".to_string()),
        )
    } else {
        (
            "lattice points",
            (PAPER_POINT.1 as f64, "paper: 3249".to_string()),
        )
    };
    LogLogPanel {
        title: format!(
            "{} vs {x_label}",
            if memory { "memory" } else { "build time" }
        ),
        x_label: x_label.into(),
        y_label: if memory { "memory (MB)" } else { "build (s)" }.into(),
        lines,
        mark: Some(mark),
    }
}

/// Draws both figures.
pub fn draw(rows: &[Row], ctx: &Ctx<'_, Scaling>) -> Result<()> {
    let maps = maps(rows);
    let threads = rows
        .iter()
        .find(|r| r.stage == "build" && r.map != "PC")
        .map_or(0, |r| r.threads);
    let query = LogLogFigure {
        title: "Query time vs landmark count (one call per pose)".into(),
        panels: vec![
            query_panel(rows, &maps, "fim", "nearest"),
            query_panel(rows, &maps, "det", "trilinear"),
            query_panel(rows, &maps, "trace", "trilinear"),
        ],
        cols: 3,
        styles: vec![
            ("random poses".into(), false),
            ("trajectory poses".into(), true),
        ],
    };
    loglog_figure(
        &ctx.layout.figure(&crate::figure_names::stem(
            crate::figure_names::FigureKind::ScalingQuery,
            &[],
        )?),
        &query,
    )?;
    let build = LogLogFigure {
        title: format!("Build time (builds on {threads} thread(s)) and memory vs size"),
        panels: vec![
            build_panel(rows, &maps, "landmarks", false),
            build_panel(rows, &maps, "landmarks", true),
            build_panel(rows, &maps, "lattice", false),
            build_panel(rows, &maps, "lattice", true),
        ],
        cols: 2,
        styles: vec![],
    };
    loglog_figure(
        &ctx.layout.figure(&crate::figure_names::stem(
            crate::figure_names::FigureKind::ScalingBuild,
            &[],
        )?),
        &build,
    )?;
    Ok(())
}
