//! Figures with plotters: every figure is drawn twice through the same code, as PNG and SVG,
//! with the DejaVu Sans font bundled (registered for every style used; no system fonts needed).
//! A figure is written to temporary files and renamed only when drawing succeeded, so a failure
//! never leaves a blank image behind.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::{ReportError, Result};

static FONTS: Once = Once::new();

/// Registers the bundled font as `sans-serif` in every style the figures use.
pub fn register_fonts() {
    FONTS.call_once(|| {
        let _ = register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
        let _ = register_font("sans-serif", FontStyle::Oblique, dejavu::sans::oblique());
        let _ = register_font("sans-serif", FontStyle::Italic, dejavu::sans::oblique());
    });
}

/// A named line.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
}

/// An arrow of a top-view quiver plot: from `(x, y)` along `(dx, dy)`, coloured by `value` in
/// `[0, 1]` (brighter is larger).
#[derive(Debug, Clone, Copy)]
pub struct Arrow {
    /// Tail x.
    pub x: f64,
    /// Tail y.
    pub y: f64,
    /// Direction x (already scaled to the drawn length).
    pub dx: f64,
    /// Direction y.
    pub dy: f64,
    /// Colour value in `[0, 1]`.
    pub value: f64,
}

const SIZE: (u32, u32) = (900, 620);

/// Draws with `$draw` (a closure taking a `DrawingArea`) into `$stem.png` and `$stem.svg`.
macro_rules! render_both {
    ($stem:expr, $draw:expr) => {{
        register_fonts();
        let stem: &Path = $stem;
        if let Some(dir) = stem.parent() {
            std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
                path: dir.display().to_string(),
                why: e.to_string(),
            })?;
        }
        // Append (not replace) the extension: stems such as `sim_viz_Q-I-0.5` contain dots.
        let png = PathBuf::from(format!("{}.png", stem.display()));
        let svg = PathBuf::from(format!("{}.svg", stem.display()));
        let (tp, ts) = (crate::tmp_sibling(&png), crate::tmp_sibling(&svg));
        let fig_err = |p: &Path, why: String| ReportError::Figure {
            path: p.display().to_string(),
            why,
        };
        {
            let root = BitMapBackend::new(&tp, SIZE).into_drawing_area();
            let r: std::result::Result<(), String> = ($draw)(root);
            if let Err(why) = r {
                let _ = std::fs::remove_file(&tp);
                return Err(fig_err(&png, why));
            }
        }
        {
            let root = SVGBackend::new(&ts, SIZE).into_drawing_area();
            let r: std::result::Result<(), String> = ($draw)(root);
            if let Err(why) = r {
                let _ = std::fs::remove_file(&ts);
                let _ = std::fs::remove_file(&tp);
                return Err(fig_err(&svg, why));
            }
        }
        std::fs::rename(&tp, &png).map_err(|e| fig_err(&png, e.to_string()))?;
        std::fs::rename(&ts, &svg).map_err(|e| fig_err(&svg, e.to_string()))?;
        Ok(())
    }};
}

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn bounds(series: &[Series]) -> (f64, f64, f64, f64) {
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    // x exact (widened when degenerate), y padded by 5 %.
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    let py = if y1 > y0 { (y1 - y0) * 0.05 } else { 0.5 };
    (x0, x1, y0 - py, y1 + py)
}

fn draw_lines<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let (x0, x1, y0, y1) = bounds(series);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(s)?;
    for (i, se) in series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(
                se.points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite()),
                color.stroke_width(2),
            ))
            .map_err(s)?
            .label(se.name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(s)?;
    root.present().map_err(s)
}

/// A line chart of `series` into `stem.png` / `stem.svg`.
pub fn line_chart(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    render_both!(stem, |root| draw_lines(
        root, title, x_label, y_label, series
    ))
}

fn draw_boxes<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    y_label: &str,
    groups: &[(String, Vec<f64>)],
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let all: Vec<f64> = groups
        .iter()
        .flat_map(|g| g.1.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    // plotters' quartiles are f32.
    let ymax = (all.iter().copied().fold(0.0f64, f64::max).max(1e-9) * 1.05) as f32;
    let ymin = all.iter().copied().fold(0.0f64, f64::min) as f32;
    let n = groups.len() as i32;
    let names: Vec<String> = groups.iter().map(|g| g.0.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(14)
        .x_label_area_size(60)
        .y_label_area_size(70)
        .build_cartesian_2d((0..n).into_segmented(), ymin..ymax)
        .map_err(s)?;
    chart
        .configure_mesh()
        .y_desc(y_label)
        .x_labels(groups.len().max(1))
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                names.get(*i as usize).cloned().unwrap_or_default()
            }
            SegmentValue::Last => String::new(),
        })
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 16))
        .disable_x_mesh()
        .draw()
        .map_err(s)?;
    chart
        .draw_series(
            groups
                .iter()
                .enumerate()
                .filter(|(_, g)| !g.1.is_empty())
                .map(|(i, g)| {
                    Boxplot::new_vertical(SegmentValue::CenterOf(i as i32), &Quartiles::new(&g.1))
                        .width(26)
                        .style(Palette99::pick(i).stroke_width(2))
                }),
        )
        .map_err(s)?;
    root.present().map_err(s)
}

/// Box plots (median, quartiles, whiskers at 1.5 IQR) of each group.
pub fn box_plot(
    stem: &Path,
    title: &str,
    y_label: &str,
    groups: &[(String, Vec<f64>)],
) -> Result<()> {
    render_both!(stem, |root| draw_boxes(root, title, y_label, groups))
}

fn draw_quiver<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    landmarks: &[(f64, f64)],
    arrows: &[Arrow],
    area: [f64; 4],
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(area[0]..area[1], area[2]..area[3])
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(s)?;
    chart
        .draw_series(
            landmarks
                .iter()
                .map(|&(x, y)| Circle::new((x, y), 2, RGBColor(40, 90, 200).filled())),
        )
        .map_err(s)?;
    chart
        .draw_series(arrows.iter().map(|a| {
            let v = a.value.clamp(0.0, 1.0);
            // dark purple -> yellow
            let c = RGBColor(
                (60.0 + 190.0 * v) as u8,
                (20.0 + 200.0 * v) as u8,
                (90.0 - 60.0 * v) as u8,
            );
            PathElement::new(
                vec![(a.x, a.y), (a.x + a.dx, a.y + a.dy)],
                c.stroke_width(2),
            )
        }))
        .map_err(s)?;
    chart
        .draw_series(
            arrows
                .iter()
                .map(|a| Circle::new((a.x, a.y), 2, BLACK.filled())),
        )
        .map_err(s)?;
    root.present().map_err(s)
}

/// A top-view quiver plot: landmarks as dots, one arrow per position (e.g. the optimal view).
/// `area` is `[x_min, x_max, y_min, y_max]`.
pub fn quiver_plot(
    stem: &Path,
    title: &str,
    landmarks: &[(f64, f64)],
    arrows: &[Arrow],
    area: [f64; 4],
) -> Result<()> {
    render_both!(stem, |root| draw_quiver(
        root, title, landmarks, arrows, area
    ))
}

/// The cumulative distribution of `values` as `(x, percent of values <= x)` on `n` steps of
/// `[0, max]` (for cumulative error histograms).
pub fn cumulative(values: &[f64], max: f64, n: usize) -> Vec<(f64, f64)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let total = values.len().max(1) as f64;
    (0..=n)
        .map(|i| {
            let x = max * i as f64 / n as f64;
            let k = v.partition_point(|&e| e <= x);
            (x, 100.0 * k as f64 / total)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_are_written_as_png_and_svg_with_the_bundled_font() {
        let dir = std::env::temp_dir().join(format!("fif-report-fig-{}", std::process::id()));
        let stem = dir.join("lines");
        let series = vec![Series {
            name: "a".into(),
            points: (0..10).map(|i| (i as f64, (i * i) as f64)).collect(),
        }];
        line_chart(&stem, "test", "x (m)", "y", &series).unwrap();
        let png = std::fs::read(dir.join("lines.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(dir.join("lines.svg")).unwrap();
        assert!(svg.contains("<svg") && svg.contains("test"));
        box_plot(
            &dir.join("box"),
            "b",
            "deg",
            &[
                ("G-70".into(), vec![1.0, 2.0, 3.0, 10.0]),
                ("Q".into(), vec![5.0, 6.0]),
            ],
        )
        .unwrap();
        quiver_plot(
            &dir.join("q"),
            "q",
            &[(0.0, 0.0)],
            &[Arrow {
                x: 1.0,
                y: 1.0,
                dx: 0.3,
                dy: 0.0,
                value: 0.5,
            }],
            [-5.0, 5.0, -5.0, 5.0],
        )
        .unwrap();
        assert!(dir.join("q.svg").exists() && dir.join("box.png").exists());
        // regression: a dotted stem keeps its dot (it is not an extension)
        quiver_plot(
            &dir.join("map_Q-I-0.5"),
            "q",
            &[],
            &[],
            [-1.0, 1.0, -1.0, 1.0],
        )
        .unwrap();
        assert!(dir.join("map_Q-I-0.5.png").exists() && dir.join("map_Q-I-0.5.svg").exists());
        let c = cumulative(&[0.1, 0.2, 0.3, f64::NAN], 0.4, 4);
        assert_eq!(c[0], (0.0, 0.0));
        assert_eq!(c[4].1, 75.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
