//! A sequential colour scale (viridis-like, dark = low, bright = high) and its colour bar: the
//! one scale of every figure that colours by a value (the incremental field's cells, the
//! insertion time of RRT* vertices).

use plotters::coord::Shift;
use plotters::prelude::*;

/// Viridis-like anchors, dark (low) to bright (high).
const ANCHORS: [(u8, u8, u8); 6] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (190, 220, 40),
    (253, 231, 37),
];

/// Pixel width of a colour bar column (bar, ticks and the rotated label).
pub const WIDTH: u32 = 130;

/// The colour of `v` on `range` (linear between the anchors, clamped; grey for a non-finite
/// value).
pub fn sequential(v: f64, range: [f64; 2]) -> RGBColor {
    if !v.is_finite() {
        return RGBColor(190, 190, 190);
    }
    let span = (range[1] - range[0]).max(1e-300);
    let t = ((v - range[0]) / span).clamp(0.0, 1.0) * (ANCHORS.len() - 1) as f64;
    let i = (t.floor() as usize).min(ANCHORS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Draws a vertical colour bar of `range` into `area`, its ticks and `label` on the left,
/// leaving `top` and `bottom` pixels free.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: [f64; 2],
    label: &str,
    top: u32,
    bottom: u32,
) -> Result<(), String> {
    let [lo, hi] = range;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(format!("colour bar: bad range {range:?}"));
    }
    let mut chart = ChartBuilder::on(area)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_right(8)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())?;
    let n = 100;
    chart
        .draw_series((0..n).map(|i| {
            let (a, b) = (
                lo + (hi - lo) * i as f64 / n as f64,
                lo + (hi - lo) * (i + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                sequential(0.5 * (a + b), range).filled(),
            )
        }))
        .map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_is_clamped_and_brightens_with_the_value() {
        let r = [0.0, 1.0];
        let lum = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        assert_eq!(sequential(-5.0, r), sequential(0.0, r));
        assert_eq!(sequential(7.0, r), sequential(1.0, r));
        for k in 0..10 {
            let (a, b) = (k as f64 / 10.0, (k + 1) as f64 / 10.0);
            assert!(lum(sequential(a, r)) < lum(sequential(b, r)), "{a} -> {b}");
        }
        assert_eq!(sequential(f64::NAN, r), RGBColor(190, 190, 190));
    }
}
