//! Tukey box plots as a checkable spec: [`Tukey`] computes a group's box (quartiles as in
//! [`fif_core::stats::quantile_sorted`], the same as the summary tables), its whiskers (at the
//! most extreme data point inside the 1.5 IQR fences, never at the fences themselves) and its
//! outliers (every point beyond the fences, drawn as dots); [`BoxPlot`] holds the groups, one
//! slot each, and computes the y range from all data, outliers included.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::axis::{PAD, data_range, padded, tick_label};
use crate::line::{text_width, tick_candidates};
use crate::palette;

/// The statistics drawn for one group.
#[derive(Debug, Clone, PartialEq)]
pub struct Tukey {
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Lower whisker: the smallest value at or above `q1 - 1.5 IQR`.
    pub low: f64,
    /// Upper whisker: the largest value at or below `q3 + 1.5 IQR`.
    pub high: f64,
    /// Values outside the fences, ascending.
    pub outliers: Vec<f64>,
}

impl Tukey {
    /// The statistics of the finite values of `v` (`None` when there is none).
    pub fn of(v: &[f64]) -> Option<Self> {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if s.is_empty() {
            return None;
        }
        s.sort_by(f64::total_cmp);
        let q = |p| fif_core::stats::quantile_sorted(&s, p);
        let (q1, median, q3) = (q(0.25), q(0.5), q(0.75));
        let (lo_fence, hi_fence) = (q1 - 1.5 * (q3 - q1), q3 + 1.5 * (q3 - q1));
        let inside = |x: &&f64| **x >= lo_fence && **x <= hi_fence;
        let low = s.iter().find(inside).copied().unwrap_or(q1);
        let high = s.iter().rev().find(inside).copied().unwrap_or(q3);
        let outliers = s
            .iter()
            .copied()
            .filter(|x| *x < lo_fence || *x > hi_fence)
            .collect();
        Some(Self {
            q1,
            median,
            q3,
            low,
            high,
            outliers,
        })
    }
}

/// A box plot: one slot per group, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxPlot {
    /// Caption.
    pub title: String,
    /// y axis title.
    pub y_label: String,
    /// `(name, values)` per group.
    pub groups: Vec<(String, Vec<f64>)>,
}

/// The pixel size of a box plot.
pub const SIZE: (u32, u32) = (900, 600);

impl BoxPlot {
    /// The statistics of each group (`None` for a group without finite values).
    pub fn stats(&self) -> Vec<Option<Tukey>> {
        self.groups.iter().map(|g| Tukey::of(&g.1)).collect()
    }

    /// The range of all finite values.
    pub fn data_y(&self) -> Option<[f64; 2]> {
        data_range(self.groups.iter().flat_map(|g| g.1.iter().copied()))
    }

    /// The drawn y range: all data, outliers included, padded by [`PAD`] (not clamped at 0).
    pub fn y_range(&self) -> [f64; 2] {
        padded(self.data_y(), PAD)
    }

    /// The drawn x range: one unit-wide slot per group, centred on its index.
    pub fn x_range(&self) -> [f64; 2] {
        [-0.5, self.groups.len().max(1) as f64 - 0.5]
    }
}

/// Draws `b` into `root`.
pub fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, b: &BoxPlot) -> Result<(), String> {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let ([x0, x1], [y0, y1]) = (b.x_range(), b.y_range());
    let yl = text_width(tick_candidates([y0, y1]), 14) + 34;
    let mut chart = ChartBuilder::on(&root)
        .caption(&b.title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(yl)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(s)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(b.y_label.as_str())
        .y_label_formatter(&|v| tick_label(*v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(s)?;
    for (i, (st, g)) in b.stats().iter().zip(&b.groups).enumerate() {
        let x = i as f64;
        let c = palette::colour(i);
        let name_at = chart.backend_coord(&(x, y0));
        root.draw(&Text::new(
            g.0.clone(),
            (name_at.0, name_at.1 + 8),
            ("sans-serif", 14)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(s)?;
        let Some(t) = st else { continue };
        let line =
            |a: (f64, f64), b: (f64, f64), w: u32| PathElement::new(vec![a, b], c.stroke_width(w));
        let (h, cap) = (0.25, 0.12);
        chart
            .draw_series([
                line((x, t.q3), (x, t.high), 2),
                line((x, t.q1), (x, t.low), 2),
                line((x - cap, t.high), (x + cap, t.high), 2),
                line((x - cap, t.low), (x + cap, t.low), 2),
                line((x - h, t.median), (x + h, t.median), 4),
            ])
            .map_err(s)?;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x - h, t.q1), (x + h, t.q3)],
                c.stroke_width(2),
            )))
            .map_err(s)?;
        chart
            .draw_series(
                t.outliers
                    .iter()
                    .map(|&v| Circle::new((x, v), 3, c.stroke_width(1))),
            )
            .map_err(s)?;
    }
    root.present().map_err(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::{clipped, texts};
    use crate::axis::fits;

    #[test]
    fn whiskers_stop_at_the_data_and_outliers_are_kept() {
        // q1 = 2, q3 = 4 (IQR 2, fences -1 and 7): the whiskers end at 1 and 6, not at the fences
        let t = Tukey::of(&[1.0, 2.0, 2.0, 3.0, 3.0, 4.0, 4.0, 6.0, 20.0, f64::NAN]).expect("data");
        assert_eq!((t.q1, t.median, t.q3), (2.0, 3.0, 4.0));
        assert_eq!((t.low, t.high), (1.0, 6.0));
        assert_eq!(t.outliers, vec![20.0]);
        assert!(Tukey::of(&[f64::NAN]).is_none());
        // a whisker is never clamped at 0: negative data keep their whisker
        let n = Tukey::of(&[-3.0, -1.0, 0.0, 1.0, 2.0]).expect("data");
        assert_eq!((n.low, n.high), (-3.0, 2.0));
        assert!(n.outliers.is_empty());
    }

    #[test]
    fn one_slot_per_group_and_the_axis_holds_every_outlier() {
        let b = BoxPlot {
            title: "Optimal-view difference to the point cloud (det)".into(),
            y_label: "angle to the PC optimum (deg)".into(),
            groups: (0..8)
                .map(|i| {
                    let mut v: Vec<f64> = (0..50).map(|k| (k % 10) as f64 + i as f64).collect();
                    v.push(160.0);
                    (format!("G-I-{}", 30 + 10 * i), v)
                })
                .collect(),
        };
        assert_eq!(b.x_range(), [-0.5, 7.5]);
        assert!(fits(b.y_range(), b.data_y()));
        assert!(
            b.stats()
                .iter()
                .flatten()
                .all(|t| t.outliers == vec![160.0])
        );
        let drawn = texts(SIZE, |root| draw(root, &b));
        assert!(
            clipped(&drawn, SIZE).is_empty(),
            "{:?}",
            clipped(&drawn, SIZE)
        );
        for g in &b.groups {
            assert_eq!(drawn.iter().filter(|t| t.1 == g.0).count(), 1, "{}", g.0);
        }
    }
}
