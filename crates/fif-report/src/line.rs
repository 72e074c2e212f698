//! Line charts as a checkable spec: [`LineChart`] holds what is drawn and computes the axis
//! ranges (from the data, see [`crate::axis`]) and the legend (one entry per series, marked
//! "no data" when it has no finite point); [`draw_panels`] draws one or more charts stacked,
//! each with its legend in a column to the right of its plotting area.
//!
//! A series is drawn as lines through its runs of finite points (a NaN breaks the line rather
//! than being bridged); a run of one point is drawn as a dot.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{PAD, data_range, padded, tick_label};
use crate::figure::Series;
use crate::legend::{self, Entry, Swatch};
use crate::palette;

/// The pixel size of one panel's plot (caption, axes and plotting area; the legend is extra).
pub const PANEL: (u32, u32) = (780, 560);

/// One chart: caption, axis titles and the series.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Caption.
    pub title: String,
    /// x axis title.
    pub x_label: String,
    /// y axis title.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

impl LineChart {
    /// A chart of `series`.
    pub fn new(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: series.to_vec(),
        }
    }

    fn finite(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }

    /// The x range of the finite points.
    pub fn data_x(&self) -> Option<[f64; 2]> {
        data_range(self.finite().map(|p| p.0))
    }

    /// The y range of the finite points.
    pub fn data_y(&self) -> Option<[f64; 2]> {
        data_range(self.finite().map(|p| p.1))
    }

    /// The drawn x range: the data's, exactly.
    pub fn x_range(&self) -> [f64; 2] {
        padded(self.data_x(), 0.0)
    }

    /// The drawn y range: the data's, padded by [`PAD`].
    pub fn y_range(&self) -> [f64; 2] {
        padded(self.data_y(), PAD)
    }

    /// One legend entry per series, in order, counting its finite points.
    pub fn legend(&self) -> Vec<Entry> {
        self.series
            .iter()
            .enumerate()
            .map(|(i, s)| Entry {
                name: s.name.clone(),
                swatch: Swatch::Line {
                    colour: palette::colour(i),
                    width: 2,
                    dashed: palette::dashed(i),
                },
                drawn: runs(&s.points).iter().map(Vec::len).sum(),
            })
            .collect()
    }
}

/// The runs of consecutive finite points of `points`.
pub fn runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            if let Some(r) = out.last_mut() {
                r.push((x, y));
            }
        } else if out.last().is_some_and(|r| !r.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The pixel size of `panels` stacked: the panel size plus the widest legend column.
pub fn size(panels: &[LineChart]) -> (u32, u32) {
    let lw = panels
        .iter()
        .map(|p| legend::width(&p.legend()))
        .max()
        .unwrap_or(0);
    (PANEL.0 + lw, PANEL.1 * panels.len().max(1) as u32)
}

/// The pixel width of the widest of `labels` at `px`.
pub(crate) fn text_width(labels: impl IntoIterator<Item = String>, px: u32) -> u32 {
    let font = ("sans-serif", px).into_font();
    labels
        .into_iter()
        .map(|t| font.box_size(&t).map_or(0, |b| b.0))
        .max()
        .unwrap_or(0)
}

/// Tick-label candidates over `r` (widths of real ticks are no larger).
pub(crate) fn tick_candidates(r: [f64; 2]) -> Vec<String> {
    (0..=10)
        .map(|k| tick_label(r[0] + (r[1] - r[0]) * k as f64 / 10.0))
        .collect()
}

/// Draws `panels` stacked into `root`.
pub fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[LineChart],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    for (area, chart) in root
        .split_evenly((panels.len().max(1), 1))
        .iter()
        .zip(panels)
    {
        let (plot, side) = area.split_horizontally(PANEL.0);
        draw_chart(&plot, chart)?;
        legend::draw(&side, &chart.legend(), 48)?;
    }
    root.present().map_err(|e| e.to_string())
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &LineChart,
) -> Result<(), String> {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let ([x0, x1], [y0, y1]) = (c.x_range(), c.y_range());
    let right = text_width(tick_candidates([x0, x1]), 14) / 2 + 8;
    let yl = text_width(tick_candidates([y0, y1]), 14) + 34;
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, ("sans-serif", 20))
        .margin_top(10)
        .margin_left(10)
        .margin_bottom(10)
        .margin_right(right)
        .x_label_area_size(46)
        .y_label_area_size(yl)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(s)?;
    for (i, se) in c.series.iter().enumerate() {
        let style = palette::colour(i).stroke_width(2);
        for run in runs(&se.points) {
            if run.len() == 1 {
                chart
                    .draw_series(std::iter::once(Circle::new(run[0], 4, style.filled())))
                    .map_err(s)?;
            } else if palette::dashed(i) {
                chart
                    .draw_series(DashedLineSeries::new(run, 6, 4, style))
                    .map_err(s)?;
            } else {
                chart.draw_series(LineSeries::new(run, style)).map_err(s)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::{clipped, texts};
    use crate::axis::fits;

    fn series(name: &str, pts: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points: pts,
        }
    }

    /// The worst cases seen: a 0-180 deg axis (its last tick was clipped), a series with no
    /// finite point, one with a single point, long names, a NaN gap.
    fn awkward() -> LineChart {
        let t: Vec<f64> = (0..=180).map(f64::from).collect();
        LineChart::new(
            "Quadratic visibility in the simulation (90 deg FoV)",
            "theta (deg)",
            "visibility",
            &[
                series("v_alpha = 0.5", t.iter().map(|&x| (x, x.cos())).collect()),
                series("binary, alpha = 45 deg", vec![(0.0, 1.0), (180.0, 0.0)]),
                series("never finite", vec![(1.0, f64::NAN)]),
                series("one point", vec![(90.0, -0.3)]),
                series(
                    "gap",
                    vec![(0.0, 0.5), (1.0, f64::NAN), (2.0, 0.4), (3.0, 0.3)],
                ),
            ],
        )
    }

    #[test]
    fn axes_follow_the_data_and_the_legend_lists_what_is_drawn() {
        let c = awkward();
        assert!(fits(c.x_range(), c.data_x()));
        assert!(fits(c.y_range(), c.data_y()));
        assert_eq!(c.x_range(), [0.0, 180.0]);
        let legend = c.legend();
        assert_eq!(legend.len(), c.series.len());
        assert_eq!(legend[2].label(), "never finite (no data)");
        assert_eq!(legend[3].drawn, 1);
        assert_eq!(runs(&c.series[4].points).len(), 2);
    }

    #[test]
    fn no_text_runs_off_the_image() {
        let panels = [awkward(), awkward()];
        let dims = size(&panels);
        let drawn = texts(dims, |root| draw_panels(root, &panels));
        assert!(
            clipped(&drawn, dims).is_empty(),
            "{:?}",
            clipped(&drawn, dims)
        );
        assert!(drawn.iter().any(|t| t.1 == "180"), "{drawn:?}");
        // legends are in the column right of the plot, never over it
        let legend_texts: Vec<_> = drawn
            .iter()
            .filter(|t| t.1.starts_with("v_alpha"))
            .collect();
        assert_eq!(legend_texts.len(), 2);
        assert!(legend_texts.iter().all(|t| t.0[0] >= PANEL.0 as i32));
    }
}
