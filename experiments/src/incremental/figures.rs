//! Figures: `incremental_top_<condition>.png` (top views at the config's moments),
//! `incremental_<condition>.gif` (every recorded frame) and `incremental_cost.png` (the step's
//! cost, the rebuilds and memory against the step).

use fif_report::Series;
use fif_report::block_view::{BlockFrame, BlockScene, Cell, block_gif, block_sequence};
use fif_report::panels::{Panel, stacked_lines};
use fif_scene::{Condition, Scene};

use super::{Incremental, Row, of_kind};
use crate::harness::{Ctx, Result};

/// Milliseconds per GIF frame.
const FRAME_MS: u32 = 250;

/// Draws every figure from `rows`.
pub fn draw(rows: &[Row], ctx: &Ctx<'_, Incremental>) -> Result<()> {
    for condition in ctx.config.conditions()? {
        let name = condition.name();
        let mine: Vec<Row> = rows
            .iter()
            .filter(|r| r.condition == name)
            .cloned()
            .collect();
        if mine.is_empty() {
            continue;
        }
        let frames = frames(&mine, ctx.config.resolution);
        let scene = block_scene(condition, &mine, ctx);
        let picked = moments(&frames, &ctx.config.moments);
        block_sequence(
            &ctx.layout.figure(&crate::figure_names::stem(
                crate::figure_names::FigureKind::IncrementalTop,
                &[name],
            )?),
            &scene,
            &picked,
            3,
        )?;
        block_gif(
            &ctx.layout
                .figure(&format!("incremental_{name}"))
                .with_extension("gif"),
            &scene,
            &frames.iter().map(|f| f.1.clone()).collect::<Vec<_>>(),
            FRAME_MS,
        )?;
    }
    cost(rows, ctx)
}

/// The frames of one condition's rows: `(step, frame)` in step order.
fn frames(rows: &[Row], res: f64) -> Vec<(i64, BlockFrame)> {
    let mut steps: Vec<i64> = of_kind(rows, "cell").map(|r| r.step).collect();
    steps.dedup();
    let path: Vec<&Row> = of_kind(rows, "step").collect();
    let total = path.len();
    steps
        .into_iter()
        .map(|k| {
            let known = path.get(k as usize).map_or(0, |r| r.known);
            let frame = BlockFrame {
                title: format!("step {} of {total}: {known} landmarks known", k + 1),
                cells: of_kind(rows, "cell")
                    .filter(|r| r.step == k)
                    .map(|r| Cell {
                        rect: [
                            r.x - 0.5 * res,
                            r.y - 0.5 * res,
                            r.x + 0.5 * res,
                            r.y + 0.5 * res,
                        ],
                        value: r.value,
                    })
                    .collect(),
                landmarks: of_kind(rows, "landmark")
                    .filter(|r| r.step >= 0 && r.step <= k)
                    .map(|r| [r.x, r.y])
                    .collect(),
                path: path
                    .iter()
                    .take(k as usize + 1)
                    .map(|r| [r.x, r.y])
                    .collect(),
            };
            (k, frame)
        })
        .collect()
}

/// The frames nearest to each fraction of the replay (each frame once).
fn moments(frames: &[(i64, BlockFrame)], fractions: &[f64]) -> Vec<BlockFrame> {
    let Some(last) = frames.last().map(|f| f.0) else {
        return Vec::new();
    };
    let mut picked: Vec<usize> = fractions
        .iter()
        .filter_map(|f| {
            let target = f * last as f64;
            (0..frames.len()).min_by(|&a, &b| {
                let d = |i: usize| (frames[i].0 as f64 - target).abs();
                d(a).total_cmp(&d(b))
            })
        })
        .collect();
    picked.dedup();
    picked.into_iter().map(|i| frames[i].1.clone()).collect()
}

/// Extent, obstacles in the height band and the colour scale of one condition.
fn block_scene(condition: Condition, rows: &[Row], ctx: &Ctx<'_, Incremental>) -> BlockScene {
    let scene = Scene::warehouse_with(ctx.config.scene_seed, condition);
    let (lx, ly) = scene
        .interior()
        .map_or((50.0, 30.0), |i| (i.max[0], i.max[1]));
    let (h, band) = (ctx.config.height, ctx.config.height_band);
    let obstacles = scene
        .boxes()
        .iter()
        .filter(|b| b.min[2] < band[1] && b.max[2] > band[0])
        .filter(|b| (b.max[0] - b.min[0]) * (b.max[1] - b.min[1]) < 0.5 * lx * ly)
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    let values = of_kind(rows, "cell")
        .map(|r| r.value)
        .filter(|v| v.is_finite());
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let value_range = if lo.is_finite() && hi > lo {
        [lo, hi]
    } else {
        [0.0, 1.0]
    };
    BlockScene {
        title: format!(
            "{} warehouse, {} block field at {h} m",
            condition.name(),
            ctx.config.map
        ),
        x_range: [0.0, lx],
        y_range: [0.0, ly],
        obstacles,
        value_range,
        value_label: "ln(det + 2) at the best yaw".into(),
    }
}

/// `incremental_cost.png`: seconds per step (allocate + update) and per rebuild, and memory.
fn cost(rows: &[Row], ctx: &Ctx<'_, Incremental>) -> Result<()> {
    let series = |name: String, cond: &str, f: &dyn Fn(&Row) -> f64| Series {
        name,
        points: of_kind(rows, "step")
            .filter(|r| r.condition == cond)
            .map(|r| (r.step as f64 + 1.0, f(r)))
            .collect(),
    };
    let mb = 1e-6;
    let (mut time, mut rebuild, mut memory) = (Vec::new(), Vec::new(), Vec::new());
    for c in ctx.config.conditions()? {
        let n = c.name();
        time.push(series(format!("{n}: step"), n, &|r| {
            r.allocate_s + r.update_s
        }));
        rebuild.push(series(format!("{n}: rebuild"), n, &|r| r.rebuild_s));
        memory.push(series(format!("{n}: blocks"), n, &|r| r.bytes as f64 * mb));
        memory.push(series(format!("{n}: dense extent"), n, &|r| {
            r.dense_extent_bytes as f64 * mb
        }));
        let site = series(format!("{n}: dense site"), n, &|r| {
            r.site_dense_bytes as f64 * mb
        });
        // The conditions share the site's box: a second equal line would hide the first, so
        // one line is drawn for both and named after both.
        let range = |s: &Series| {
            s.points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.1), b.max(p.1))
                })
        };
        match memory
            .iter_mut()
            .find(|m| m.name.ends_with(": dense site") && range(m) == range(&site))
        {
            Some(same) => {
                let groups = same.name.trim_end_matches(": dense site").to_string();
                same.name = format!("{groups}, {n}: dense site");
            }
            None => memory.push(site),
        }
    }
    let panels = [
        Panel {
            y_label: "seconds (log scale)".into(),
            log_y: true,
            lines: time,
            markers: rebuild,
        },
        Panel {
            y_label: "factor memory (MB)".into(),
            log_y: false,
            lines: memory,
            markers: vec![],
        },
    ];
    stacked_lines(
        &ctx.layout.figure(&crate::figure_names::stem(
            crate::figure_names::FigureKind::IncrementalCost,
            &[],
        )?),
        &format!(
            "{}: cost of a step (allocate + update) vs a rebuild, and memory",
            ctx.config.map
        ),
        "step",
        &panels,
    )?;
    Ok(())
}
