//! Top-view quiver plots (Fig. `sim_viz`) as a checkable spec: landmarks as dots, one segment
//! per position along the horizontal part of a view, coloured by its value on a labelled colour
//! bar, and a ring around positions whose view is more than [`STEEP_DEG`] from horizontal,
//! i.e. closer to vertical than to horizontal (their segment is short in a top view, so the
//! ring is what shows them). Legend and colour
//! bar sit in a column to the right of the plot.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::axis::{data_range, tick_label};
use crate::figure::Arrow;
use crate::legend::{self, Entry, Swatch};

/// Views steeper than this elevation (deg) get a ring: closer to vertical than to horizontal.
pub const STEEP_DEG: f64 = 45.0;
/// The pixel size of the plot part (the side column is extra).
pub const PANEL: (u32, u32) = (680, 640);
const LANDMARK: RGBColor = RGBColor(40, 90, 200);
const RING: RGBColor = RGBColor(220, 30, 30);

/// What the colours mean: the value range the arrows' `value` in `[0, 1]` spans.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar {
    /// Title above the bar (e.g. "det at the optimal view").
    pub label: String,
    /// The value of colour 0.
    pub lo: f64,
    /// The value of colour 1.
    pub hi: f64,
}

/// A quiver plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Quiver {
    /// Caption.
    pub title: String,
    /// Landmarks (x, y).
    pub landmarks: Vec<(f64, f64)>,
    /// One arrow per position.
    pub arrows: Vec<Arrow>,
    /// `[x_min, x_max, y_min, y_max]`.
    pub area: [f64; 4],
    /// The colour scale.
    pub colour_bar: ColourBar,
}

/// The colour of `v` in `[0, 1]`: dark purple to yellow (brighter is larger).
pub fn shade(v: f64) -> RGBColor {
    let v = if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        0.0
    };
    RGBColor(
        (60.0 + 190.0 * v) as u8,
        (20.0 + 200.0 * v) as u8,
        (90.0 - 60.0 * v) as u8,
    )
}

impl Quiver {
    /// Whether arrow `a` is drawn with a ring (a steep view).
    pub fn steep(a: &Arrow) -> bool {
        a.elevation_deg.abs() > STEEP_DEG
    }

    /// The legend: landmarks, views, and the ring (counting what each draws).
    pub fn legend(&self) -> Vec<Entry> {
        let steep = self.arrows.iter().filter(|a| Self::steep(a)).count();
        vec![
            Entry {
                name: "landmark".into(),
                swatch: Swatch::Dot(LANDMARK),
                drawn: self.landmarks.len(),
            },
            Entry {
                name: "optimal view (top view)".into(),
                swatch: Swatch::Line {
                    colour: shade(0.6),
                    width: 2,
                    dashed: false,
                },
                drawn: self.arrows.len(),
            },
            Entry {
                name: format!(
                    "view > {STEEP_DEG:.0} deg from horizontal ({steep} of {})",
                    self.arrows.len()
                ),
                swatch: Swatch::Ring(RING),
                drawn: steep.max(usize::from(!self.arrows.is_empty())),
            },
        ]
    }

    /// The x and y ranges of everything drawn (landmarks, arrow tails and tips).
    pub fn data_ranges(&self) -> (Option<[f64; 2]>, Option<[f64; 2]>) {
        let xs = self.landmarks.iter().map(|p| p.0);
        let ax = self.arrows.iter().flat_map(|a| [a.x, a.x + a.dx]);
        let ys = self.landmarks.iter().map(|p| p.1);
        let ay = self.arrows.iter().flat_map(|a| [a.y, a.y + a.dy]);
        (data_range(xs.chain(ax)), data_range(ys.chain(ay)))
    }

    /// The pixel size: the plot plus the side column.
    pub fn size(&self) -> (u32, u32) {
        (PANEL.0 + legend::width(&self.legend()).max(190), PANEL.1)
    }
}

/// Draws `q` into `root`.
pub fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, q: &Quiver) -> Result<(), String> {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(s)?;
    let (plot, side) = root.split_horizontally(PANEL.0);
    let a = q.area;
    let mut chart = ChartBuilder::on(&plot)
        .caption(&q.title, ("sans-serif", 17))
        .margin(12)
        .margin_right(20)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(a[0]..a[1], a[2]..a[3])
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .label_style(("sans-serif", 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(s)?;
    chart
        .draw_series(
            q.landmarks
                .iter()
                .map(|&p| Circle::new(p, 2, LANDMARK.filled())),
        )
        .map_err(s)?;
    chart
        .draw_series(q.arrows.iter().map(|r| {
            PathElement::new(
                vec![(r.x, r.y), (r.x + r.dx, r.y + r.dy)],
                shade(r.value).stroke_width(2),
            )
        }))
        .map_err(s)?;
    chart
        .draw_series(
            q.arrows
                .iter()
                .map(|r| Circle::new((r.x, r.y), 2, BLACK.filled())),
        )
        .map_err(s)?;
    chart
        .draw_series(
            q.arrows
                .iter()
                .filter(|r| Quiver::steep(r))
                .map(|r| Circle::new((r.x, r.y), 7, RING.stroke_width(2))),
        )
        .map_err(s)?;
    let entries = q.legend();
    legend::draw(&side, &entries, 40)?;
    colour_bar(
        &side,
        &q.colour_bar,
        40 + legend::ROW * entries.len() as i32 + 40,
    )?;
    root.present().map_err(s)
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bar: &ColourBar,
    top: i32,
) -> Result<(), String> {
    let s = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    let left = Pos::new(HPos::Left, VPos::Center);
    area.draw(&Text::new(
        bar.label.clone(),
        (8, top),
        font.clone().pos(left),
    ))
    .map_err(s)?;
    let (y0, h, x0, w) = (top + 18, 300, 10, 22);
    for k in 0..h {
        let v = 1.0 - k as f64 / (h - 1) as f64;
        area.draw(&Rectangle::new(
            [(x0, y0 + k), (x0 + w, y0 + k + 1)],
            shade(v).filled(),
        ))
        .map_err(s)?;
    }
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + h)],
        BLACK.stroke_width(1),
    ))
    .map_err(s)?;
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let y = y0 + ((1.0 - f) * h as f64) as i32;
        let v = bar.lo + f * (bar.hi - bar.lo);
        area.draw(&PathElement::new(vec![(x0 + w, y), (x0 + w + 5, y)], BLACK))
            .map_err(s)?;
        area.draw(&Text::new(
            tick_label(v),
            (x0 + w + 8, y),
            font.clone().pos(left),
        ))
        .map_err(s)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::{clipped, texts};

    fn arrow(x: f64, elevation_deg: f64) -> Arrow {
        let c = elevation_deg.to_radians().cos();
        Arrow {
            x,
            y: 1.0,
            dx: 0.7 * c,
            dy: 0.0,
            value: x / 4.0,
            elevation_deg,
        }
    }

    #[test]
    fn steep_views_are_ringed_and_the_bar_is_labelled() {
        let q = Quiver {
            title: "Q-I-0.5: optimal views (det), layout two_walls".into(),
            landmarks: vec![(5.0, 5.0), (-5.0, 5.0)],
            arrows: vec![arrow(0.0, 10.0), arrow(2.0, 85.0), arrow(4.0, -70.0)],
            area: [-5.5, 5.5, -5.5, 5.5],
            colour_bar: ColourBar {
                label: "det at the optimal view".into(),
                lo: 0.0,
                hi: 1.234e8,
            },
        };
        assert_eq!(q.arrows.iter().filter(|a| Quiver::steep(a)).count(), 2);
        let legend = q.legend();
        assert!(legend.iter().all(|e| e.drawn > 0));
        assert!(
            legend[2].label().contains("(2 of 3)"),
            "{}",
            legend[2].label()
        );
        // everything drawn lies in the plotted area
        let (xr, yr) = q.data_ranges();
        let inside =
            |r: Option<[f64; 2]>, lo: f64, hi: f64| r.is_some_and(|r| r[0] >= lo && r[1] <= hi);
        assert!(inside(xr, q.area[0], q.area[1]) && inside(yr, q.area[2], q.area[3]));
        let dims = q.size();
        let drawn = texts(dims, |root| draw(root, &q));
        assert!(
            clipped(&drawn, dims).is_empty(),
            "{:?}",
            clipped(&drawn, dims)
        );
        assert!(drawn.iter().any(|t| t.1 == "det at the optimal view"));
        assert!(drawn.iter().any(|t| t.1 == "1.23e8"), "{drawn:?}");
    }
}
