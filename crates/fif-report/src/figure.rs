//! Figures with plotters: every figure is drawn twice through the same code, as PNG and SVG,
//! with the DejaVu Sans font bundled (registered for every style used; no system fonts needed).
//! A figure is written to temporary files and renamed only when drawing succeeded, so a failure
//! never leaves a blank image behind.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::boxplot::BoxPlot;
use crate::line::LineChart;
use crate::quiver::{ColourBar, Quiver};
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
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
}

/// An arrow of a top-view quiver plot: from `(x, y)` along `(dx, dy)`, coloured by `value` in
/// `[0, 1]` (brighter is larger).
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Elevation of the view above the horizontal plane (deg; views steeper than
    /// [`crate::quiver::STEEP_DEG`] are ringed).
    pub elevation_deg: f64,
}

/// Draws with `$draw` (a closure taking a `DrawingArea`) into `$stem.png` and `$stem.svg` of
/// `$size` pixels.
macro_rules! render_both {
    ($stem:expr, $size:expr, $draw:expr) => {{
        register_fonts();
        let stem: &Path = $stem;
        let size: (u32, u32) = $size;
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
            let root = BitMapBackend::new(&tp, size).into_drawing_area();
            let r: std::result::Result<(), String> = ($draw)(root);
            if let Err(why) = r {
                let _ = std::fs::remove_file(&tp);
                return Err(fig_err(&png, why));
            }
        }
        {
            let root = SVGBackend::new(&ts, size).into_drawing_area();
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

/// A line chart of `series` into `stem.png` / `stem.svg` (axes from the data, legend beside
/// the plot; see [`LineChart`]).
pub fn line_chart(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    line_charts(stem, &[LineChart::new(title, x_label, y_label, series)])
}

/// Several line charts stacked in one figure (e.g. the same curves under two normalisations).
pub fn line_charts(stem: &Path, panels: &[LineChart]) -> Result<()> {
    render_both!(stem, crate::line::size(panels), |root| {
        crate::line::draw_panels(root, panels)
    })
}

/// Tukey box plots of each group (see [`BoxPlot`]).
pub fn box_plot(
    stem: &Path,
    title: &str,
    y_label: &str,
    groups: &[(String, Vec<f64>)],
) -> Result<()> {
    let b = BoxPlot {
        title: title.into(),
        y_label: y_label.into(),
        groups: groups.to_vec(),
    };
    render_both!(stem, crate::boxplot::SIZE, |root| crate::boxplot::draw(
        root, &b
    ))
}

/// A top-view quiver plot (see [`Quiver`]).
pub fn quiver(stem: &Path, q: &Quiver) -> Result<()> {
    render_both!(stem, q.size(), |root| crate::quiver::draw(root, q))
}

/// A top-view quiver plot: landmarks as dots, one arrow per position (e.g. the optimal view),
/// coloured by `value` on a bar from 0 (smallest) to 1 (largest). `area` is `[x_min, x_max,
/// y_min, y_max]`.
pub fn quiver_plot(
    stem: &Path,
    title: &str,
    landmarks: &[(f64, f64)],
    arrows: &[Arrow],
    area: [f64; 4],
) -> Result<()> {
    quiver(
        stem,
        &Quiver {
            title: title.into(),
            landmarks: landmarks.to_vec(),
            arrows: arrows.to_vec(),
            area,
            colour_bar: ColourBar {
                label: "value (0: smallest, 1: largest)".into(),
                lo: 0.0,
                hi: 1.0,
            },
        },
    )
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
                elevation_deg: 0.0,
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
