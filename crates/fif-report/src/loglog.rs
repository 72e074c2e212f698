//! Log-log line charts in panels (cost against size: time or memory against the landmark count
//! or the lattice size), with the legend in its own column right of the panels (never over the
//! data) and an optional vertical mark per panel (an operating point). Written as PNG and SVG
//! through the same drawing code; drawn to temporary files and renamed only on success.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{ReportError, Result};

/// One line of a panel: `(x, y)` points with `x, y > 0` (others are skipped).
#[derive(Debug, Clone)]
pub struct LogLine {
    /// Legend text (lines with the same name share one legend entry).
    pub name: String,
    /// Colour index into the figure's palette (the same index is the same colour in every panel).
    pub colour: usize,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// One panel: its title, axis labels, lines and an optional vertical mark `(x, label)`.
#[derive(Debug, Clone)]
pub struct LogLogPanel {
    /// Panel title.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<LogLine>,
    /// A vertical mark (e.g. the paper's operating point) and its label.
    pub mark: Option<(f64, String)>,
}

/// A figure of log-log panels on a grid of `cols` columns, with a legend column: one entry per
/// line name (its colour, solid), then `styles` (`(text, dashed)`, drawn in black).
#[derive(Debug, Clone)]
pub struct LogLogFigure {
    /// Figure title.
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<LogLogPanel>,
    /// Panels per row (at least 1).
    pub cols: usize,
    /// Line-style keys of the legend.
    pub styles: Vec<(String, bool)>,
}

/// The colour of the line-style keys of the legend (not a line's colour).
const STYLE_KEY: RGBColor = RGBColor(110, 110, 110);

const PANEL_SIZE: (u32, u32) = (520, 400);
const LEGEND_WIDTH: u32 = 220;
const TITLE_HEIGHT: u32 = 40;

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// The positive finite points of a line.
fn positive(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
}

/// The axis ranges of a panel: the data's (and the mark's) range, widened by a factor on a log
/// scale so that no point sits on the frame.
pub fn log_bounds(panel: &LogLogPanel) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in panel.lines.iter().flat_map(|l| positive(&l.points)) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        return ((1.0, 10.0), (1.0, 10.0));
    }
    if let Some((m, _)) = &panel.mark
        && m.is_finite()
        && *m > 0.0
    {
        (x0, x1) = (x0.min(*m), x1.max(*m));
    }
    let widen = |lo: f64, hi: f64, f: f64| {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo / 2.0, hi * 2.0)
        };
        (lo / f, hi * f)
    };
    (widen(x0, x1, 1.25), widen(y0, y1, 1.6))
}

/// A log axis tick: over a decade or more, only the powers of ten are labelled (`1e3`); on a
/// narrower axis every tick, with two significant digits.
pub fn tick_label(v: f64, span: f64) -> String {
    if span >= 10.0 {
        let e = v.log10();
        if (e - e.round()).abs() < 1e-6 {
            format!("1e{}", e.round() as i64)
        } else {
            String::new()
        }
    } else {
        format!("{v:.2e}")
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &LogLogPanel,
) -> std::result::Result<(), String> {
    let ((x0, x1), (y0, y1)) = log_bounds(panel);
    // The marked x's label goes with the axis description: inside the plot it would sit on
    // whichever series passes there.
    let x_desc = match &panel.mark {
        Some((_, label)) => format!("{} (grey line: {label})", panel.x_label),
        None => panel.x_label.clone(),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 17))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(66)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc(&x_desc)
        .y_desc(&panel.y_label)
        .x_label_formatter(&|v| tick_label(*v, x1 / x0))
        .y_label_formatter(&|v| tick_label(*v, y1 / y0))
        .light_line_style(TRANSPARENT)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(s)?;
    if let Some((m, _)) = &panel.mark {
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(DashedLineSeries::new(
                [(*m, y0), (*m, y1)],
                6,
                4,
                grey.stroke_width(1),
            ))
            .map_err(s)?;
    }
    for line in &panel.lines {
        let c = crate::palette::colour(line.colour);
        let pts: Vec<(f64, f64)> = positive(&line.points).collect();
        if line.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, c.stroke_width(2)))
                .map_err(s)?;
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(s)?;
        }
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
            .map_err(s)?;
    }
    Ok(())
}

/// The legend entries: unique line names with their colour, in colour order.
pub fn legend_entries(figure: &LogLogFigure) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for line in figure.panels.iter().flat_map(|p| p.lines.iter()) {
        if !out.iter().any(|(n, _)| *n == line.name) {
            out.push((line.name.clone(), line.colour));
        }
    }
    out.sort_by_key(|e| e.1);
    out
}

/// One legend entry at height `y`: a line sample (solid or dashed) and its text.
fn legend_entry<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    y: i32,
    text: &str,
    c: RGBColor,
    dashed: bool,
) -> std::result::Result<(), String> {
    let dashes: Vec<(i32, i32)> = if dashed {
        (0..3).map(|k| (12 + 12 * k, 19 + 12 * k)).collect()
    } else {
        vec![(12, 44)]
    };
    for (x0, x1) in dashes {
        area.draw(&PathElement::new(vec![(x0, y), (x1, y)], c.stroke_width(2)))
            .map_err(s)?;
    }
    area.draw(&Text::new(
        text.to_string(),
        (52, y - 8),
        ("sans-serif", 14).into_font(),
    ))
    .map_err(s)
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    figure: &LogLogFigure,
) -> std::result::Result<(), String> {
    let mut y = 60;
    for (name, c) in legend_entries(figure) {
        legend_entry(area, y, &name, crate::palette::colour(c), false)?;
        y += 24;
    }
    y += 10;
    for (text, dashed) in &figure.styles {
        legend_entry(area, y, text, STYLE_KEY, *dashed)?;
        y += 24;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &LogLogFigure,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let (w, _) = root.dim_in_pixel();
    let (title, body) = root.split_vertically(TITLE_HEIGHT);
    title
        .draw(&Text::new(
            figure.title.clone(),
            (14, 10),
            ("sans-serif", 20).into_font(),
        ))
        .map_err(s)?;
    let (plots, legend) = body.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    let cols = figure.cols.max(1);
    let rows = figure.panels.len().div_ceil(cols).max(1);
    for (area, panel) in plots.split_evenly((rows, cols)).iter().zip(&figure.panels) {
        draw_panel(area, panel)?;
    }
    draw_legend(&legend, figure)?;
    root.present().map_err(s)
}

/// The pixel size of `figure`.
pub fn figure_size(figure: &LogLogFigure) -> (u32, u32) {
    let cols = figure.cols.max(1);
    let rows = figure.panels.len().div_ceil(cols).max(1);
    (
        PANEL_SIZE.0 * cols as u32 + LEGEND_WIDTH,
        PANEL_SIZE.1 * rows as u32 + TITLE_HEIGHT,
    )
}

/// Draws `figure` into `stem.png` and `stem.svg`.
pub fn loglog_figure(stem: &Path, figure: &LogLogFigure) -> Result<()> {
    crate::figure::register_fonts();
    if let Some(dir) = stem.parent() {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
            path: dir.display().to_string(),
            why: e.to_string(),
        })?;
    }
    let size = figure_size(figure);
    let png = PathBuf::from(format!("{}.png", stem.display()));
    let svg = PathBuf::from(format!("{}.svg", stem.display()));
    let (tp, ts) = (crate::tmp_sibling(&png), crate::tmp_sibling(&svg));
    let fail = |p: &Path, why: String, tmp: &[&Path]| {
        for t in tmp {
            let _ = std::fs::remove_file(t);
        }
        ReportError::Figure {
            path: p.display().to_string(),
            why,
        }
    };
    draw_figure(BitMapBackend::new(&tp, size).into_drawing_area(), figure)
        .map_err(|why| fail(&png, why, &[&tp]))?;
    draw_figure(SVGBackend::new(&ts, size).into_drawing_area(), figure)
        .map_err(|why| fail(&svg, why, &[&tp, &ts]))?;
    std::fs::rename(&tp, &png).map_err(|e| fail(&png, e.to_string(), &[&tp, &ts]))?;
    std::fs::rename(&ts, &svg).map_err(|e| fail(&svg, e.to_string(), &[&ts]))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(name: &str, colour: usize, points: Vec<(f64, f64)>) -> LogLine {
        LogLine {
            name: name.into(),
            colour,
            dashed: false,
            points,
        }
    }

    #[test]
    fn bounds_contain_every_positive_point_and_the_mark() {
        let p = LogLogPanel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            lines: vec![
                line("a", 0, vec![(100.0, 1.0), (1e5, 3.0), (-1.0, 5.0)]),
                line("b", 1, vec![(300.0, f64::NAN), (1e3, 1e3)]),
            ],
            mark: Some((50.0, "op".into())),
        };
        let ((x0, x1), (y0, y1)) = log_bounds(&p);
        assert!(x0 < 50.0 && x1 > 1e5, "{x0} {x1}");
        assert!(y0 < 1.0 && y1 > 1e3, "{y0} {y1}");
    }

    #[test]
    fn the_legend_has_one_entry_per_name_and_the_figure_is_written() {
        let panel = |n: &str| LogLogPanel {
            title: n.into(),
            x_label: "landmarks".into(),
            y_label: "us".into(),
            lines: vec![
                line("PC", 0, vec![(100.0, 1.0), (1e4, 100.0)]),
                LogLine {
                    dashed: true,
                    ..line("PC", 0, vec![(100.0, 0.8), (1e4, 80.0)])
                },
                line("G-I-70", 3, vec![(100.0, 5.0), (1e4, 5.5)]),
            ],
            mark: Some((1000.0, "paper".into())),
        };
        let fig = LogLogFigure {
            title: "scaling".into(),
            panels: vec![panel("a"), panel("b"), panel("c")],
            cols: 2,
            styles: vec![("random".into(), false), ("trajectory".into(), true)],
        };
        assert_eq!(
            legend_entries(&fig),
            vec![("PC".to_string(), 0), ("G-I-70".to_string(), 3)]
        );
        assert_eq!(tick_label(1000.0, 100.0), "1e3");
        assert_eq!(tick_label(2000.0, 100.0), "");
        assert_eq!(tick_label(2000.0, 5.0), "2.00e3");
        assert_eq!(figure_size(&fig), (2 * 520 + 220, 2 * 400 + 40));
        let dir = std::env::temp_dir().join(format!("fif-loglog-{}", std::process::id()));
        let stem = dir.join("fig");
        loglog_figure(&stem, &fig).unwrap();
        let png = std::fs::metadata(dir.join("fig.png")).unwrap();
        assert!(png.len() > 1000);
        assert!(dir.join("fig.svg").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
