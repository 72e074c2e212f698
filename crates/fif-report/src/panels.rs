//! Panels of line charts stacked vertically over one shared x axis (e.g. update time and memory
//! against the step of an exploration), each with a linear or log10 y axis; series drawn as
//! lines or as markers, with the legend to the right of each panel, outside its plot area.
//!
//! Series named `group: quantity` (e.g. `dense: blocks`, `paper-like: blocks`) take one colour
//! per group, in the order the groups first appear over every panel, and one line style per
//! quantity within a panel (solid, dashed, dotted), so that a comparison between groups reads
//! by colour in every panel. A name without `: ` is its own group.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{Series, register_fonts};
use crate::{ReportError, Result};

/// One panel.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The y axis label.
    pub y_label: String,
    /// Whether y is shown as log10 (non-positive values are dropped).
    pub log_y: bool,
    /// Series drawn as lines.
    pub lines: Vec<Series>,
    /// Series drawn as markers only (e.g. values measured at a few x).
    pub markers: Vec<Series>,
}

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A series as drawn: name, points (y in axis units), markers only?
type Shown = (String, Vec<(f64, f64)>, bool);

fn shown(p: &Panel) -> Vec<Shown> {
    let keep = |(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!p.log_y || *y > 0.0);
    let map = |(x, y): (f64, f64)| (x, if p.log_y { y.log10() } else { y });
    let one = |se: &Series, marker: bool| {
        let pts = se.points.iter().copied().filter(keep).map(map).collect();
        (se.name.clone(), pts, marker)
    };
    p.lines
        .iter()
        .map(|se| one(se, false))
        .chain(p.markers.iter().map(|se| one(se, true)))
        .collect()
}

fn range(v: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let p = if hi > lo { (hi - lo) * pad } else { 0.5 };
    (lo - p, hi + p)
}

/// A tick label: plain decimals between 0.01 and 10^4, else scientific.
fn tick(x: f64) -> String {
    if x == 0.0 || (0.01..1e4).contains(&x.abs()) {
        let t = format!("{x:.3}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.0e}")
    }
}

/// The group of a series name: the text before `: `, or the whole name.
fn group(name: &str) -> &str {
    name.split_once(": ").map_or(name, |(g, _)| g)
}

/// The quantity of a series name: the text after `: `, or the whole name.
fn quantity(name: &str) -> &str {
    name.split_once(": ").map_or(name, |(_, q)| q)
}

/// Line patterns by quantity index: solid, dashed, dotted, then again.
fn pattern(k: usize) -> Option<(u32, u32)> {
    [None, Some((8, 5)), Some((2, 4))][k % 3]
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x: (f64, f64),
    x_label: &str,
    groups: &[String],
) -> std::result::Result<(), String> {
    let series = shown(panel);
    let (y0, y1) = range(series.iter().flat_map(|s| s.1.iter().map(|p| p.1)), 0.05);
    let (plot, legend) = area.split_horizontally(area.dim_in_pixel().0 - 230);
    let mut chart = ChartBuilder::on(&plot)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x.0..x.1, y0..y1)
        .map_err(s)?;
    let log = panel.log_y;
    let fmt = move |v: &f64| tick(if log { 10f64.powf(*v) } else { *v });
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&|v| crate::axis::tick_label(*v))
        .y_label_formatter(&fmt)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(s)?;
    let font = ("sans-serif", 13).into_font().color(&BLACK);
    let mut quantities: Vec<&str> = Vec::new();
    for (name, _, marker) in &series {
        if !marker && !quantities.contains(&quantity(name)) {
            quantities.push(quantity(name));
        }
    }
    for (i, (name, pts, marker)) in series.iter().enumerate() {
        let g = groups.iter().position(|g| g == group(name)).unwrap_or(0);
        let c = crate::palette::colour(g);
        let dash = if *marker {
            None
        } else {
            pattern(
                quantities
                    .iter()
                    .position(|q| *q == quantity(name))
                    .unwrap_or(0),
            )
        };
        if *marker {
            chart
                .draw_series(pts.iter().map(|p| Cross::new(*p, 5, c.stroke_width(2))))
                .map_err(s)?;
        } else if let Some((on, off)) = dash {
            chart
                .draw_series(DashedLineSeries::new(
                    pts.clone(),
                    on,
                    off,
                    c.stroke_width(2),
                ))
                .map_err(s)?;
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(s)?;
        }
        let y = 30 + 22 * i as i32;
        if *marker {
            legend
                .draw(&Cross::new((19, y), 5, c.stroke_width(2)))
                .map_err(s)?;
        } else if let Some((on, off)) = dash {
            let mut a = 8;
            while a < 30 {
                let b = (a + on as i32).min(30);
                legend
                    .draw(&PathElement::new(vec![(a, y), (b, y)], c.stroke_width(3)))
                    .map_err(s)?;
                a = b + off as i32;
            }
        } else {
            legend
                .draw(&PathElement::new(vec![(8, y), (30, y)], c.stroke_width(3)))
                .map_err(s)?;
        }
        legend
            .draw(&Text::new(name.clone(), (36, y - 7), font.clone()))
            .map_err(s)?;
    }
    Ok(())
}

/// Draws `panels` stacked (`title` on top, `x_label` on each) into `stem.png`; returns the path.
pub fn stacked_lines(stem: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<PathBuf> {
    register_fonts();
    let png = PathBuf::from(format!("{}.png", stem.display()));
    let err = |why: String| ReportError::Figure {
        path: png.display().to_string(),
        why,
    };
    if panels.is_empty() {
        return Err(err("no panels".into()));
    }
    if let Some(dir) = stem.parent() {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
            path: dir.display().to_string(),
            why: e.to_string(),
        })?;
    }
    let x = range(
        panels
            .iter()
            .flat_map(shown)
            .flat_map(|s| s.1.into_iter().map(|p| p.0)),
        0.0,
    );
    let tmp = crate::tmp_sibling(&png);
    let dims = (1100, 40 + 330 * panels.len() as u32);
    let drawn = (|| -> std::result::Result<(), String> {
        let root = BitMapBackend::new(&tmp, dims).into_drawing_area();
        root.fill(&WHITE).map_err(s)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(s)?;
        let mut groups: Vec<String> = Vec::new();
        for se in panels.iter().flat_map(|p| p.lines.iter().chain(&p.markers)) {
            if !groups.iter().any(|g| g == group(&se.name)) {
                groups.push(group(&se.name).to_string());
            }
        }
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            draw_panel(area, panel, x, x_label, &groups)?;
        }
        root.present().map_err(s)
    })();
    if let Err(why) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(why));
    }
    std::fs::rename(&tmp, &png).map_err(|e| err(e.to_string()))?;
    Ok(png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stacked_panels_are_written_and_log_axes_drop_non_positive_values() {
        let dir = std::env::temp_dir().join(format!("fif-report-panels-{}", std::process::id()));
        let line = |name: &str, f: fn(f64) -> f64| Series {
            name: name.into(),
            points: (0..20).map(|i| (i as f64, f(i as f64))).collect(),
        };
        let log = Panel {
            y_label: "s".into(),
            log_y: true,
            lines: vec![line("update", |x| 0.01 * (x + 1.0)), line("zero", |_| 0.0)],
            markers: vec![line("rebuild", |x| x + 1.0)],
        };
        assert!(
            shown(&log)[1].1.is_empty(),
            "zeros are not drawn on a log axis"
        );
        let lin = Panel {
            y_label: "MB".into(),
            log_y: false,
            lines: vec![line("memory", |x| x * 2.0)],
            markers: vec![],
        };
        let png = stacked_lines(&dir.join("cost"), "cost", "step", &[log, lin]).expect("drawn");
        assert_eq!(&std::fs::read(&png).expect("png")[1..4], b"PNG");
        assert!(stacked_lines(&dir.join("none"), "x", "y", &[]).is_err());
        assert_eq!(
            (group("dense: blocks"), quantity("dense: blocks")),
            ("dense", "blocks")
        );
        assert_eq!((group("memory"), quantity("memory")), ("memory", "memory"));
        assert_eq!((pattern(0), pattern(3)), (None, None));
        assert!(pattern(1).is_some() && pattern(2).is_some() && pattern(1) != pattern(2));
        assert_eq!(
            (tick(0.5), tick(2.0), tick(1e-4)),
            ("0.5".into(), "2".into(), "1e-4".into())
        );
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }
}
