//! Top-view (x-y) plan figures for the planning experiments (the paper's Figs. `rrt_r2_a20_top`,
//! `rrt_vert_top` and the trajectory-optimisation views): obstacle footprints, landmarks, a
//! thin edge set (e.g. an RRT* tree), coloured point sets (e.g. tree vertices), labelled paths,
//! heading arrows along them, and start/goal markers, with a legend in a column to the right
//! of the plot (never over the plan).
//!
//! Written as PNG and SVG through the same drawing code with the bundled font (see
//! [`crate::figure`]); the files are drawn into temporaries and renamed only on success.
//!
//! Obstacles: the caller passes footprints `[x_min, y_min, x_max, y_max]`. Footprints covering
//! more than [`TopView::max_obstacle_fraction`] of the plotted area (floor, ceiling, the slabs
//! that cover the whole plan) are skipped, so a scene's box list can be passed unfiltered.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor;

use crate::colour_bar;
use crate::figure::register_fonts;
use crate::legend::{self, Entry, Swatch};
use crate::palette;
use crate::{ReportError, Result};

/// A heading arrow: from `from` to `to` (plot coordinates), in the colour of path `path`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heading {
    /// Index into [`TopView::paths`] whose colour the arrow takes.
    pub path: usize,
    /// Tail (x, y).
    pub from: [f64; 2],
    /// Tip (x, y).
    pub to: [f64; 2],
}

/// Everything a top-view figure shows. Build with [`TopView::new`] and fill the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct TopView {
    /// Caption.
    pub title: String,
    /// Plotted x range (m).
    pub x_range: [f64; 2],
    /// Plotted y range (m).
    pub y_range: [f64; 2],
    /// Obstacle footprints `[x_min, y_min, x_max, y_max]`, drawn filled grey.
    pub obstacles: Vec<[f64; 4]>,
    /// Footprints larger than this fraction of the plotted area are not drawn (default 0.5).
    pub max_obstacle_fraction: f64,
    /// Landmarks (x, y), drawn as small blue dots.
    pub landmarks: Vec<[f64; 2]>,
    /// Thin light segments (e.g. the edges of a search tree).
    pub edges: Vec<[[f64; 2]; 2]>,
    /// Labelled point sets (e.g. tree vertices), each in its own palette colour, small dots.
    pub point_sets: Vec<(String, Vec<[f64; 2]>)>,
    /// Labelled polylines (e.g. final paths), each in its own palette colour, drawn thick.
    pub paths: Vec<(String, Vec<[f64; 2]>)>,
    /// Heading arrows along the paths (e.g. camera view directions).
    pub headings: Vec<Heading>,
    /// Labelled markers (e.g. "start", "goal"), drawn as black-rimmed triangles with the text.
    pub markers: Vec<(String, [f64; 2])>,
    /// Colours of the paths, by index; a path without one takes its palette colour.
    pub path_colours: Vec<Option<RGBColor>>,
    /// Points coloured by a value (e.g. RRT* vertices by insertion time), drawn over the edges
    /// and under the paths, with a colour bar below the legend.
    pub valued: Option<ValuedPoints>,
}

/// Points coloured by a value on the sequential scale of [`crate::colour_bar`].
#[derive(Debug, Clone, PartialEq)]
pub struct ValuedPoints {
    /// Legend entry.
    pub name: String,
    /// The points (x, y).
    pub points: Vec<[f64; 2]>,
    /// One value per point.
    pub values: Vec<f64>,
    /// The scale's range.
    pub range: [f64; 2],
    /// The colour bar's label (with its unit).
    pub label: String,
}

impl TopView {
    /// An empty view of `[x0, x1] x [y0, y1]`.
    pub fn new(title: &str, x_range: [f64; 2], y_range: [f64; 2]) -> Self {
        Self {
            title: title.into(),
            x_range,
            y_range,
            obstacles: Vec::new(),
            max_obstacle_fraction: 0.5,
            landmarks: Vec::new(),
            edges: Vec::new(),
            point_sets: Vec::new(),
            paths: Vec::new(),
            headings: Vec::new(),
            markers: Vec::new(),
            path_colours: Vec::new(),
            valued: None,
        }
    }

    /// The footprints that are drawn (those not covering more than
    /// `max_obstacle_fraction` of the plotted area).
    pub fn drawn_obstacles(&self) -> Vec<[f64; 4]> {
        let area = (self.x_range[1] - self.x_range[0]) * (self.y_range[1] - self.y_range[0]);
        self.obstacles
            .iter()
            .copied()
            .filter(|o| {
                let a = (o[2] - o[0]).abs() * (o[3] - o[1]).abs();
                o.iter().all(|v| v.is_finite()) && a <= self.max_obstacle_fraction * area
            })
            .collect()
    }
}

impl TopView {
    /// The colour of path `i`: its own, else the palette's.
    pub fn path_colour(&self, i: usize) -> RGBColor {
        self.path_colours
            .get(i)
            .copied()
            .flatten()
            .unwrap_or_else(|| palette::colour(i))
    }

    /// The colour of point set `i` (palette colours after the paths').
    pub fn set_colour(&self, i: usize) -> RGBColor {
        palette::colour(self.paths.len() + i)
    }

    /// The pixel width of the column right of the plot: the legend, and the colour bar when
    /// there are valued points.
    fn side_width(&self) -> u32 {
        let lw = legend::width(&legend_entries(self));
        if self.valued.is_some() {
            lw.max(colour_bar::WIDTH)
        } else {
            lw
        }
    }
}

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn finite2(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    v: &TopView,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let (plot, side) =
        root.split_horizontally(root.dim_in_pixel().0.saturating_sub(v.side_width()));
    let mut chart = ChartBuilder::on(&plot)
        .caption(&v.title, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(v.x_range[0]..v.x_range[1], v.y_range[0]..v.y_range[1])
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&|v| crate::axis::tick_label(*v))
        .y_label_formatter(&|v| crate::axis::tick_label(*v))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE)
        .draw()
        .map_err(s)?;
    let grey = RGBColor(150, 150, 150);
    chart
        .draw_series(
            v.drawn_obstacles()
                .into_iter()
                .map(|o| Rectangle::new([(o[0], o[1]), (o[2], o[3])], grey.mix(0.6).filled())),
        )
        .map_err(s)?;
    chart
        .draw_series(
            v.landmarks
                .iter()
                .filter(|p| finite2(p))
                .map(|p| Circle::new((p[0], p[1]), 1, RGBColor(40, 90, 200).mix(0.7).filled())),
        )
        .map_err(s)?;
    chart
        .draw_series(
            v.edges
                .iter()
                .filter(|e| finite2(&e[0]) && finite2(&e[1]))
                .map(|e| {
                    PathElement::new(
                        vec![(e[0][0], e[0][1]), (e[1][0], e[1][1])],
                        RGBColor(120, 120, 120).mix(0.35).stroke_width(1),
                    )
                }),
        )
        .map_err(s)?;
    if let Some(vp) = &v.valued {
        // Small dots for a dense set, so that its colours stay readable.
        let r = if vp.points.len() > 5000 { 1 } else { 2 };
        chart
            .draw_series(
                vp.points
                    .iter()
                    .zip(&vp.values)
                    .filter(|(p, _)| finite2(p))
                    .map(|(p, &val)| {
                        Circle::new(
                            (p[0], p[1]),
                            r,
                            colour_bar::sequential(val, vp.range).filled(),
                        )
                    }),
            )
            .map_err(s)?;
    }
    for (i, (_, pts)) in v.point_sets.iter().enumerate() {
        let c = v.set_colour(i);
        chart
            .draw_series(
                pts.iter()
                    .filter(|p| finite2(p))
                    .map(move |p| Circle::new((p[0], p[1]), 2, c.mix(0.7).filled())),
            )
            .map_err(s)?;
    }
    for (i, (_, pts)) in v.paths.iter().enumerate() {
        let c = v.path_colour(i);
        let line: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| finite2(p))
            .map(|p| (p[0], p[1]))
            .collect();
        chart
            .draw_series(LineSeries::new(line.clone(), c.stroke_width(3)))
            .map_err(s)?;
        chart
            .draw_series(line.into_iter().map(|p| Circle::new(p, 3, c.filled())))
            .map_err(s)?;
    }
    chart
        .draw_series(
            v.headings
                .iter()
                .filter(|h| finite2(&h.from) && finite2(&h.to))
                .map(|h| {
                    PathElement::new(
                        vec![(h.from[0], h.from[1]), (h.to[0], h.to[1])],
                        v.path_colour(h.path).stroke_width(2),
                    )
                }),
        )
        .map_err(s)?;
    // Labels in the right quarter of the plot go to the left of their marker, inside the frame.
    let merged = merge_markers(&v.markers);
    let (x_lo, x_hi) = (
        v.x_range[0].min(v.x_range[1]),
        v.x_range[0].max(v.x_range[1]),
    );
    for (name, [x, y]) in merged {
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (x, y),
                9,
                BLACK.filled(),
            )))
            .map_err(s)?;
        let left_of_marker = x > x_lo + 0.75 * (x_hi - x_lo);
        let anchor = if left_of_marker {
            text_anchor::HPos::Right
        } else {
            text_anchor::HPos::Left
        };
        chart
            .draw_series(std::iter::once(Text::new(
                format!("  {name}  "),
                (x, y),
                ("sans-serif", 15)
                    .into_font()
                    .color(&BLACK)
                    .pos(text_anchor::Pos::new(anchor, text_anchor::VPos::Center)),
            )))
            .map_err(s)?;
    }
    let entries = legend_entries(v);
    legend::draw(&side, &entries, 40)?;
    if let Some(vp) = &v.valued {
        let below = 40 + legend::ROW * entries.len() as i32 + 30;
        let (_, h) = side.dim_in_pixel();
        let (_, bar) = side.split_vertically(below.clamp(0, h as i32 / 2));
        colour_bar::draw(&bar, vp.range, &vp.label, 10, 50)?;
    }
    root.present().map_err(s)
}

/// The legend: point sets, then paths, in their colours (a set or path with no finite point
/// says "no data").
fn legend_entries(v: &TopView) -> Vec<Entry> {
    let valued = v.valued.iter().map(|vp| Entry {
        name: vp.name.clone(),
        swatch: Swatch::Dot(colour_bar::sequential(0.5, [0.0, 1.0])),
        drawn: vp.points.iter().filter(|p| finite2(p)).count(),
    });
    let sets = v
        .point_sets
        .iter()
        .enumerate()
        .map(|(i, (name, pts))| Entry {
            name: name.clone(),
            swatch: Swatch::Dot(v.set_colour(i)),
            drawn: pts.iter().filter(|p| finite2(p)).count(),
        });
    let paths = v.paths.iter().enumerate().map(|(i, (name, pts))| Entry {
        name: name.clone(),
        swatch: Swatch::Line {
            colour: v.path_colour(i),
            width: 3,
            dashed: false,
        },
        drawn: pts.iter().filter(|p| finite2(p)).count(),
    });
    valued.chain(sets).chain(paths).collect()
}

/// Pixel size: the plan's aspect ratio at 1000 px width (clamped to 400-1000 px height) plus
/// room for the axes and the caption, plus the legend column to the right of the plot.
fn size(v: &TopView) -> (u32, u32) {
    let w = (v.x_range[1] - v.x_range[0]).abs().max(1e-9);
    let h = (v.y_range[1] - v.y_range[0]).abs();
    let ph = (900.0 * h / w).clamp(400.0, 1000.0) as u32;
    let min_h = if v.valued.is_some() {
        (40 + legend::ROW * legend_entries(v).len() as i32 + 260) as u32
    } else {
        0
    };
    (1000 + v.side_width(), (ph + 110).max(min_h))
}

/// Markers at one spot share a triangle and a label: `[("bottom start", p), ("diagonal start",
/// p)]` becomes `[("bottom start / diagonal start", p)]`. Non-finite markers are dropped.
fn merge_markers(markers: &[(String, [f64; 2])]) -> Vec<(String, [f64; 2])> {
    let mut merged: Vec<(String, [f64; 2])> = Vec::new();
    for (name, p) in markers.iter().filter(|m| finite2(&m.1)) {
        let same = |q: &[f64; 2]| (q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9;
        match merged.iter_mut().find(|(_, q)| same(q)) {
            Some((n, _)) => {
                n.push_str(" / ");
                n.push_str(name);
            }
            None => merged.push((name.clone(), *p)),
        }
    }
    merged
}

/// Draws `view` into `stem.png` and `stem.svg` (the extension is appended, so dotted stems are
/// kept whole) and returns the two paths. Errors (bad ranges, I/O, drawing) name the file; no
/// partial image is left behind.
pub fn top_view(stem: &Path, view: &TopView) -> Result<Vec<PathBuf>> {
    register_fonts();
    let png = PathBuf::from(format!("{}.png", stem.display()));
    let svg = PathBuf::from(format!("{}.svg", stem.display()));
    let fig_err = |p: &Path, why: String| ReportError::Figure {
        path: p.display().to_string(),
        why,
    };
    let ok_range = |r: [f64; 2]| r[0].is_finite() && r[1].is_finite() && r[1] > r[0];
    if !ok_range(view.x_range) || !ok_range(view.y_range) {
        return Err(fig_err(
            &png,
            format!("bad plot ranges {:?} x {:?}", view.x_range, view.y_range),
        ));
    }
    if let Some(dir) = stem.parent() {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
            path: dir.display().to_string(),
            why: e.to_string(),
        })?;
    }
    let dims = size(view);
    let (tp, ts) = (crate::tmp_sibling(&png), crate::tmp_sibling(&svg));
    {
        let root = BitMapBackend::new(&tp, dims).into_drawing_area();
        if let Err(why) = draw(root, view) {
            let _ = std::fs::remove_file(&tp);
            return Err(fig_err(&png, why));
        }
    }
    {
        let root = SVGBackend::new(&ts, dims).into_drawing_area();
        if let Err(why) = draw(root, view) {
            let _ = std::fs::remove_file(&ts);
            let _ = std::fs::remove_file(&tp);
            return Err(fig_err(&svg, why));
        }
    }
    std::fs::rename(&tp, &png).map_err(|e| fig_err(&png, e.to_string()))?;
    std::fs::rename(&ts, &svg).map_err(|e| fig_err(&svg, e.to_string()))?;
    Ok(vec![png, svg])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn top_views_are_written_and_slabs_are_skipped() {
        let dir = std::env::temp_dir().join(format!("fif-report-top-{}", std::process::id()));
        let mut v = TopView::new("plan", [0.0, 50.0], [0.0, 30.0]);
        v.obstacles = vec![[-0.3, -0.3, 50.3, 30.3], [6.0, 4.0, 44.0, 5.0]];
        assert_eq!(v.drawn_obstacles(), vec![[6.0, 4.0, 44.0, 5.0]]);
        v.landmarks = vec![[1.0, 1.0], [f64::NAN, 2.0]];
        v.edges = vec![[[1.0, 1.0], [2.0, 2.0]]];
        v.point_sets = vec![("vertices".into(), vec![[3.0, 3.0]])];
        v.paths = vec![(
            "GP-det".into(),
            vec![[2.0, 2.0], [20.0, 20.0], [45.0, 25.0]],
        )];
        v.headings = vec![Heading {
            path: 0,
            from: [2.0, 2.0],
            to: [3.0, 2.0],
        }];
        v.markers = vec![("start".into(), [2.0, 2.0]), ("goal".into(), [45.0, 25.0])];
        let files = top_view(&dir.join("rrt_top.v1"), &v).expect("drawn");
        assert_eq!(files.len(), 2);
        let png = std::fs::read(&files[0]).expect("png");
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(&files[1]).expect("svg");
        assert!(svg.contains("GP-det") && svg.contains("goal"));
        assert!(files[1].ends_with("rrt_top.v1.svg"));
        // the legend sits right of the plot: its labels start beyond the plot's width
        let dims = size(&v);
        let drawn = crate::audit::texts(dims, |root| draw(root, &v));
        assert!(crate::audit::clipped(&drawn, dims).is_empty());
        let plot_w = dims.0 - v.side_width();
        let label = drawn
            .iter()
            .find(|t| t.1 == "GP-det")
            .expect("legend entry");
        assert!(
            label.0[0] >= plot_w as i32,
            "{label:?} inside the plot ({plot_w} px)"
        );
        // A degenerate range is an error, with nothing written.
        let bad = TopView::new("bad", [1.0, 1.0], [0.0, 1.0]);
        assert!(top_view(&dir.join("bad"), &bad).is_err());
        assert!(!dir.join("bad.png").exists());
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }

    #[test]
    fn valued_points_get_a_legend_entry_and_a_colour_bar_beside_the_plot() {
        let mut v = TopView::new("tree", [0.0, 50.0], [0.0, 30.0]);
        v.valued = Some(ValuedPoints {
            name: "vertices".into(),
            points: (0..100).map(|i| [i as f64 * 0.4, 10.0]).collect(),
            values: (0..100).map(|i| i as f64 * 0.015).collect(),
            range: [0.0, 1.5],
            label: "added at (s)".into(),
        });
        v.paths = vec![("path".into(), vec![[1.0, 1.0], [40.0, 20.0]])];
        v.path_colours = vec![Some(RGBColor(0, 160, 0))];
        assert_eq!(v.path_colour(0), RGBColor(0, 160, 0));
        assert_eq!(v.path_colour(1), palette::colour(1));
        let dims = size(&v);
        let drawn = crate::audit::texts(dims, |root| draw(root, &v));
        assert!(crate::audit::clipped(&drawn, dims).is_empty(), "{drawn:?}");
        let plot_w = (dims.0 - v.side_width()) as i32;
        for want in ["vertices", "added at (s)", "path"] {
            let t = drawn
                .iter()
                .find(|t| t.1 == want)
                .unwrap_or_else(|| panic!("'{want}' not drawn: {drawn:?}"));
            assert!(t.0[0] >= plot_w, "'{want}' inside the plot: {t:?}");
        }
        // The colour bar's ticks span the scale.
        assert!(drawn.iter().any(|t| t.1 == "0.0") && drawn.iter().any(|t| t.1 == "1.4"));
    }

    #[test]
    fn markers_at_one_spot_share_a_label() {
        let m = |n: &str, x: f64, y: f64| (n.to_string(), [x, y]);
        let merged = merge_markers(&[
            m("bottom start", 3.0, 2.0),
            m("top start", 3.0, 26.0),
            m("diagonal start", 3.0, 2.0),
            m("lost", f64::NAN, 1.0),
        ]);
        assert_eq!(
            merged,
            vec![
                m("bottom start / diagonal start", 3.0, 2.0),
                m("top start", 3.0, 26.0)
            ]
        );
    }
}
