//! Top views of a growing block field (Sec. VI-C): the allocated cells coloured by a value (e.g.
//! the log det at the best yaw at flight height), the known landmarks, obstacle footprints and
//! the camera path so far; as a sequence of moments in one PNG, or as an animated GIF with one
//! frame per moment. The colour bar and the legend sit outside the plot areas.
//!
//! Drawn into temporaries and renamed only on success, with the bundled font (see
//! [`crate::figure`]).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::register_fonts;
use crate::{ReportError, Result};

/// One coloured cell `[x_min, y_min, x_max, y_max]` with its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Footprint (m).
    pub rect: [f64; 4],
    /// Value (coloured on the view's scale; non-finite cells are drawn grey).
    pub value: f64,
}

/// One moment of the replay.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BlockFrame {
    /// Panel caption.
    pub title: String,
    /// Allocated cells.
    pub cells: Vec<Cell>,
    /// Known landmarks (x, y).
    pub landmarks: Vec<[f64; 2]>,
    /// The camera path so far (x, y); its last point is the camera.
    pub path: Vec<[f64; 2]>,
}

/// What every frame shares: extent, obstacles, the colour scale.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockScene {
    /// Figure title (sequence) or caption prefix (GIF).
    pub title: String,
    /// Plotted x range (m).
    pub x_range: [f64; 2],
    /// Plotted y range (m).
    pub y_range: [f64; 2],
    /// Obstacle footprints `[x_min, y_min, x_max, y_max]` (drawn as outlines).
    pub obstacles: Vec<[f64; 4]>,
    /// The colour scale's range (values outside are clamped).
    pub value_range: [f64; 2],
    /// The colour bar's label.
    pub value_label: String,
}

/// The colour of `v` on `range` (the sequential scale of [`crate::colour_bar`]).
pub use crate::colour_bar::sequential as colour_of;

fn s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

const LANDMARK: RGBColor = RGBColor(200, 30, 30);

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scene: &BlockScene,
    frame: &BlockFrame,
) -> std::result::Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .caption(&frame.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(40)
        .build_cartesian_2d(
            scene.x_range[0]..scene.x_range[1],
            scene.y_range[0]..scene.y_range[1],
        )
        .map_err(s)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 12))
        .disable_mesh()
        .draw()
        .map_err(s)?;
    chart
        .draw_series(frame.cells.iter().map(|c| {
            Rectangle::new(
                [(c.rect[0], c.rect[1]), (c.rect[2], c.rect[3])],
                colour_of(c.value, scene.value_range).filled(),
            )
        }))
        .map_err(s)?;
    let outline = RGBColor(90, 90, 90).stroke_width(1);
    chart
        .draw_series(
            scene
                .obstacles
                .iter()
                .map(|o| Rectangle::new([(o[0], o[1]), (o[2], o[3])], outline)),
        )
        .map_err(s)?;
    chart
        .draw_series(
            frame
                .landmarks
                .iter()
                .map(|p| Circle::new((p[0], p[1]), 1, LANDMARK.filled())),
        )
        .map_err(s)?;
    let path: Vec<(f64, f64)> = frame.path.iter().map(|p| (p[0], p[1])).collect();
    chart
        .draw_series(LineSeries::new(path.clone(), WHITE.stroke_width(4)))
        .map_err(s)?;
    chart
        .draw_series(LineSeries::new(path.clone(), BLACK.stroke_width(2)))
        .map_err(s)?;
    if let Some(&p) = path.last() {
        chart
            .draw_series(std::iter::once(TriangleMarker::new(p, 7, WHITE.filled())))
            .map_err(s)?;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(p, 5, BLACK.filled())))
            .map_err(s)?;
    }
    Ok(())
}

/// The legend strip: landmarks, path, camera, obstacles, unevaluated cells.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    let (w, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    let step = (w as i32 / 5).max(1);
    let items = [
        "known landmarks",
        "path so far",
        "camera",
        "obstacles (footprints)",
        "allocated, no value",
    ];
    for (i, text) in items.iter().enumerate() {
        let x = 20 + i as i32 * step;
        match i {
            0 => area.draw(&Circle::new((x + 8, y), 3, LANDMARK.filled())),
            1 => area.draw(&PathElement::new(
                vec![(x, y), (x + 18, y)],
                BLACK.stroke_width(2),
            )),
            2 => area.draw(&TriangleMarker::new((x + 8, y), 6, BLACK.filled())),
            3 => area.draw(&Rectangle::new(
                [(x, y - 6), (x + 18, y + 6)],
                RGBColor(90, 90, 90).stroke_width(1),
            )),
            _ => area.draw(&Rectangle::new(
                [(x, y - 6), (x + 18, y + 6)],
                colour_of(f64::NAN, [0.0, 1.0]).filled(),
            )),
        }
        .map_err(s)?;
        area.draw(&Text::new(*text, (x + 24, y - 8), font.clone()))
            .map_err(s)?;
    }
    Ok(())
}

/// Panel size for the scene's aspect ratio at `pw` pixels wide.
fn panel_size(scene: &BlockScene, pw: u32) -> (u32, u32) {
    let w = (scene.x_range[1] - scene.x_range[0]).abs().max(1e-9);
    let h = (scene.y_range[1] - scene.y_range[0]).abs();
    (
        pw,
        ((pw as f64 - 50.0) * h / w).clamp(200.0, 800.0) as u32 + 70,
    )
}

fn draw_sequence<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    scene: &BlockScene,
    frames: &[BlockFrame],
    columns: usize,
) -> std::result::Result<(), String> {
    root.fill(&WHITE).map_err(s)?;
    let root = root.titled(&scene.title, ("sans-serif", 20)).map_err(s)?;
    let (w, h) = root.dim_in_pixel();
    let (body, legend) = root.split_vertically(h - 40);
    let (grid, bar) = body.split_horizontally(w - 130);
    let rows = frames.len().div_ceil(columns.max(1)).max(1);
    for (panel, frame) in grid.split_evenly((rows, columns.max(1))).iter().zip(frames) {
        draw_panel(panel, scene, frame)?;
    }
    crate::colour_bar::draw(&bar, scene.value_range, &scene.value_label, 40, 50)?;
    draw_legend(&legend)?;
    root.present().map_err(s)
}

fn fig_err(p: &Path, why: String) -> ReportError {
    ReportError::Figure {
        path: p.display().to_string(),
        why,
    }
}

fn check(scene: &BlockScene, frames: &[BlockFrame], p: &Path) -> Result<()> {
    let ok = |r: [f64; 2]| r[0].is_finite() && r[1].is_finite() && r[1] > r[0];
    if !ok(scene.x_range) || !ok(scene.y_range) || !ok(scene.value_range) {
        return Err(fig_err(p, "bad plot or value range".into()));
    }
    if frames.is_empty() {
        return Err(fig_err(p, "no frames".into()));
    }
    if let Some(dir) = p.parent() {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::Io {
            path: dir.display().to_string(),
            why: e.to_string(),
        })?;
    }
    Ok(())
}

/// Draws `frames` as panels (`columns` per row) into `stem.png`; returns the path.
pub fn block_sequence(
    stem: &Path,
    scene: &BlockScene,
    frames: &[BlockFrame],
    columns: usize,
) -> Result<PathBuf> {
    register_fonts();
    let png = PathBuf::from(format!("{}.png", stem.display()));
    check(scene, frames, &png)?;
    let (pw, ph) = panel_size(scene, 560);
    let columns = columns.clamp(1, frames.len());
    let rows = frames.len().div_ceil(columns) as u32;
    let dims = (pw * columns as u32 + 130, ph * rows + 70);
    let tmp = crate::tmp_sibling(&png);
    let drawn = draw_sequence(
        BitMapBackend::new(&tmp, dims).into_drawing_area(),
        scene,
        frames,
        columns,
    );
    if let Err(why) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(fig_err(&png, why));
    }
    std::fs::rename(&tmp, &png).map_err(|e| fig_err(&png, e.to_string()))?;
    Ok(png)
}

/// Draws `frames` as an animated GIF at `path`, `frame_ms` per frame; returns the path.
pub fn block_gif(
    path: &Path,
    scene: &BlockScene,
    frames: &[BlockFrame],
    frame_ms: u32,
) -> Result<PathBuf> {
    register_fonts();
    check(scene, frames, path)?;
    let (pw, ph) = panel_size(scene, 860);
    let dims = (pw + 130, ph + 80);
    let tmp = crate::tmp_sibling(path);
    let drawn = (|| -> std::result::Result<(), String> {
        let root = BitMapBackend::gif(&tmp, dims, frame_ms)
            .map_err(s)?
            .into_drawing_area();
        for frame in frames {
            let one = BlockScene {
                title: format!("{}: {}", scene.title, frame.title),
                ..scene.clone()
            };
            let titled = BlockFrame {
                title: String::new(),
                ..frame.clone()
            };
            draw_sequence(root.clone(), &one, std::slice::from_ref(&titled), 1)?;
        }
        Ok(())
    })();
    if let Err(why) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(fig_err(path, why));
    }
    std::fs::rename(&tmp, path).map_err(|e| fig_err(path, e.to_string()))?;
    Ok(path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> BlockScene {
        BlockScene {
            title: "replay".into(),
            x_range: [0.0, 50.0],
            y_range: [0.0, 30.0],
            obstacles: vec![[6.0, 4.0, 44.0, 5.0]],
            value_range: [0.0, 10.0],
            value_label: "log det".into(),
        }
    }

    fn frame(n: usize) -> BlockFrame {
        BlockFrame {
            title: format!("step {n}"),
            cells: (0..n)
                .map(|i| Cell {
                    rect: [i as f64, 0.0, i as f64 + 1.0, 1.0],
                    value: i as f64,
                })
                .collect(),
            landmarks: vec![[3.0, 3.0]],
            path: (0..n).map(|i| [i as f64, 2.0]).collect(),
        }
    }

    #[test]
    fn sequences_and_gifs_are_written_and_bad_input_is_refused() {
        let dir = std::env::temp_dir().join(format!("fif-report-block-{}", std::process::id()));
        let frames: Vec<BlockFrame> = (1..=5).map(|n| frame(4 * n)).collect();
        let png = block_sequence(&dir.join("seq"), &scene(), &frames, 3).expect("drawn");
        assert_eq!(&std::fs::read(&png).expect("png")[1..4], b"PNG");
        let gif = block_gif(&dir.join("replay.gif"), &scene(), &frames, 200).expect("drawn");
        assert_eq!(&std::fs::read(&gif).expect("gif")[..3], b"GIF");
        assert!(block_sequence(&dir.join("none"), &scene(), &[], 3).is_err());
        let mut bad = scene();
        bad.value_range = [1.0, 1.0];
        assert!(block_gif(&dir.join("bad.gif"), &bad, &frames, 200).is_err());
        assert!(!dir.join("bad.gif").exists());
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }

    #[test]
    fn colours_run_from_dark_to_bright_and_clamp() {
        let r = [0.0, 1.0];
        let lum = |c: RGBColor| c.0 as u32 + c.1 as u32 + c.2 as u32;
        assert_eq!(colour_of(-5.0, r), colour_of(0.0, r));
        assert_eq!(colour_of(7.0, r), colour_of(1.0, r));
        assert!(lum(colour_of(0.0, r)) < lum(colour_of(0.5, r)));
        assert!(lum(colour_of(0.5, r)) < lum(colour_of(1.0, r)));
    }
}
