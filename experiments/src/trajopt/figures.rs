//! The trajectory-optimisation figures per scene condition (paper-like ones carry a
//! `_paper_like` suffix), over the first landmark set: Fig. `traj_opt_viz` per configuration
//! (every map's trajectory, the initial guess, headings every second) and
//! `traj_opt_convergence` (cost over iterations for the first configuration).

use fif_report::top_view::{Heading, TopView, top_view};
use fif_report::{Series, line_chart};

use super::TrajOpt;
use super::config::StartGoal;
use super::run::configurations;
use crate::harness::{Ctx, HarnessError, Result};
use crate::layout::RunKey;
use crate::planning::MapVariant;
use crate::planning::WarehouseSelector;
use crate::rrt::stem;
use crate::run_files::{read_col, read_xy};
use crate::worlds::WorldMaps;
use fif_core::LandmarkSelector;
use fif_core::PinholeCamera;

fn fe(e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// Draws every figure.
pub fn draw(ctx: &Ctx<'_, TrajOpt>) -> Result<()> {
    let variants = MapVariant::parse_all(&ctx.config.maps).map_err(HarnessError::Experiment)?;
    for cond in &ctx.config.worlds.conditions {
        let Some(lm) = ctx.config.worlds.landmark_sets.first() else {
            continue;
        };
        let wm = ctx.setup()?.worlds.get(cond, lm)?;
        let key = |sg: &StartGoal, map: &MapVariant| RunKey {
            experiment: "trajopt".into(),
            condition: cond.clone(),
            config: sg.name.clone(),
            landmarks: lm.clone(),
            map: *map,
            seed: None,
        };
        let configs = configurations(ctx.config, cond)?;
        for (i, sg) in configs.iter().enumerate() {
            let dirs: Vec<_> = variants
                .iter()
                .map(|v| (v.label(), ctx.layout.run_dir(&key(sg, v))))
                .collect();
            if sg.name.starts_with("random-") {
                continue;
            }
            let v = viz(cond, sg, &wm, &dirs);
            top_view(
                &ctx.layout
                    .figure(&stem(&format!("traj_opt_viz_all_{}", sg.name), cond)),
                &v,
            )
            .map_err(fe)?;
            let selector = WarehouseSelector::new(&wm.world, &ctx.config.build);
            if let Some(v) = viz_paper(cond, sg, &wm, &dirs, &selector) {
                top_view(
                    &ctx.layout
                        .figure(&stem(&format!("traj_opt_viz_{}", sg.name), cond)),
                    &v,
                )
                .map_err(fe)?;
            }
            if i == 0 {
                convergence(ctx, cond, sg, &dirs)?;
            }
        }
    }
    Ok(())
}

fn convergence(
    ctx: &Ctx<'_, TrajOpt>,
    cond: &str,
    sg: &StartGoal,
    dirs: &[(String, std::path::PathBuf)],
) -> Result<()> {
    let reference = dirs
        .iter()
        .find(|(label, _)| label == "No Info")
        .map(|(_, dir)| read_col(dir, "iterations", "cost"));
    let series: Vec<Series> = dirs
        .iter()
        .map(|(label, dir)| {
            let c = read_col(dir, "iterations", "cost");
            // A run whose cost history equals No Info's (an inert information term) is drawn
            // under it: the legend says so.
            let same = label != "No Info" && reference.as_ref().is_some_and(|r| *r == c);
            let c0 = c.first().copied().unwrap_or(1.0).abs().max(1e-300);
            // A run that stopped at its initial guess is one point at (0, 0): the legend says
            // so, since the point lies under every other line's start. (Log scale: several
            // runs fall by orders of magnitude and lay on top of each other near 0 on a
            // linear axis.)
            let name = if c.len() <= 1 {
                format!("{label} (0 iterations)")
            } else if same {
                format!("{label} (identical to No Info)")
            } else {
                label.clone()
            };
            Series {
                name,
                points: c
                    .iter()
                    .enumerate()
                    .map(|(k, y)| (k as f64, (y / c0).log10()))
                    .collect(),
            }
        })
        .collect();
    line_chart(
        &ctx.layout.figure(&stem("traj_opt_convergence", cond)),
        &format!(
            "Trajectory optimisation cost over iterations, {cond} / {}",
            sg.name
        ),
        "L-BFGS iteration",
        "log10(cost / initial cost)",
        &series,
    )
    .map_err(fe)
}

/// The top view of one configuration: every map's trajectory over the obstacles of the flight
/// band and the landmarks nearby, with camera headings every second.
/// The x and y ranges of a top view of `sg`'s trajectories in `dirs`: the start and goal with
/// 5 m around them and every trajectory with 1 m, inside the warehouse's 50 x 30 m (0.5 m
/// margin).
fn extent(sg: &StartGoal, dirs: &[(String, std::path::PathBuf)]) -> ([f64; 2], [f64; 2]) {
    let pad = 5.0;
    let (s, g) = (sg.start, sg.goal);
    let mut lo = [s[0].min(g[0]) - pad, s[1].min(g[1]) - pad];
    let mut hi = [s[0].max(g[0]) + pad, s[1].max(g[1]) + pad];
    for (_, dir) in dirs {
        for p in read_xy(dir, "body") {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k] - 1.0);
                hi[k] = hi[k].max(p[k] + 1.0);
            }
        }
    }
    (
        [lo[0].max(-0.5), hi[0].min(50.5)],
        [lo[1].max(-0.5), hi[1].min(30.5)],
    )
}

fn viz(
    cond: &str,
    sg: &StartGoal,
    wm: &WorldMaps,
    dirs: &[(String, std::path::PathBuf)],
) -> TopView {
    let (s, g) = (sg.start, sg.goal);
    let ([x0, x1], [y0, y1]) = extent(sg, dirs);
    let mut view = TopView::new(
        &format!(
            "Optimised trajectories, {cond} / {} / {}",
            sg.name, wm.world.name
        ),
        [x0, x1],
        [y0, y1],
    );
    let (zmin, zmax) = (s[2].min(g[2]) - 1.5, s[2].max(g[2]) + 1.5);
    view.obstacles = wm
        .world
        .scene
        .boxes()
        .iter()
        .filter(|b| b.max[2] > zmin && b.min[2] < zmax)
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    view.landmarks = wm
        .world
        .landmarks
        .iter()
        .filter(|p| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1)
        .map(|p| [p.x, p.y])
        .collect();
    if let Some((_, dir)) = dirs.first() {
        let p = read_xy(dir, "initial_body");
        if !p.is_empty() {
            view.paths.push(("initial guess".into(), p));
        }
    }
    let reference: Option<Vec<[f64; 2]>> = dirs
        .iter()
        .find(|(label, _)| label == "No Info")
        .map(|(_, dir)| read_xy(dir, "body"));
    for (label, dir) in dirs {
        let p = read_xy(dir, "body");
        if p.is_empty() {
            continue;
        }
        let yaw = read_col(dir, "body", "yaw");
        let k = view.paths.len();
        // A trajectory that coincides with No Info's (within 1 cm everywhere) is drawn under
        // it and says so, instead of hiding behind it unannounced.
        let label = match &reference {
            Some(r) if label != "No Info" && coincide(r, &p, 0.01) => {
                format!("{label} (identical to No Info)")
            }
            _ => label.clone(),
        };
        for (q, y) in p.iter().zip(&yaw).step_by(10) {
            view.headings.push(Heading {
                path: k,
                from: *q,
                to: [q[0] + 0.8 * y.cos(), q[1] + 0.8 * y.sin()],
            });
        }
        view.paths.push((label, p));
    }
    view.markers = vec![
        ("start".into(), [s[0], s[1]]),
        ("goal".into(), [g[0], g[1]]),
    ];
    view
}

/// Whether two sampled trajectories have the same length and lie within `tol` (m) everywhere.
fn coincide(a: &[[f64; 2]], b: &[[f64; 2]], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) <= tol)
}

/// The paper's Fig. `traj_opt_viz`: GP-det (green) against No Info (red), the sampled camera
/// positions, the landmarks, and from a pose every 2 s lines to (up to 12 of) the landmarks in
/// the plot it could match (in its image, and admitted by the maps' selection: view cone,
/// distance, line of sight). `None` without both trajectories.
fn viz_paper(
    cond: &str,
    sg: &StartGoal,
    wm: &WorldMaps,
    dirs: &[(String, std::path::PathBuf)],
    selector: &WarehouseSelector,
) -> Option<TopView> {
    let find = |name: &str| dirs.iter().find(|(l, _)| l == name).map(|(_, d)| d);
    let (none, gp) = (find("No Info")?, find("GP-det")?);
    let pair: Vec<(String, std::path::PathBuf)> = vec![
        ("No Info".into(), none.clone()),
        ("GP-det".into(), gp.clone()),
    ];
    let mut view = viz(cond, sg, wm, &pair);
    view.title = format!(
        "GP-det against No Info, {cond} / {} / {} (lines: landmarks a pose every 2 s could match)",
        sg.name, wm.world.name
    );
    // viz() puts the initial guess first, then the two trajectories.
    let c = fif_report::palette::colour;
    view.path_colours = vec![Some(c(4)), Some(c(1)), Some(c(2))];
    let camera = PinholeCamera::default();
    let (xr, yr) = (view.x_range, view.y_range);
    let inside =
        |l: &fif_core::Point3| l.x >= xr[0] && l.x <= xr[1] && l.y >= yr[0] && l.y <= yr[1];
    for dir in [none, gp] {
        let Ok(poses) = fif_sim::read_poses(&dir.join(crate::layout::TRAJ_POSES)) else {
            continue;
        };
        // A pose every 2 s; of the landmarks it could match inside the plot, at most
        // LINES_PER_POSE evenly spread (hundreds of lines per pose hide the plan).
        for pose in poses.iter().step_by(20) {
            let c = pose.translation;
            let rt = pose.rotation.inverse();
            let seen: Vec<&fif_core::Point3> = wm
                .world
                .landmarks
                .iter()
                .enumerate()
                .filter(|(i, l)| {
                    let pc = rt * (l.coords - c);
                    inside(l) && camera.sees(pc.x, pc.y, pc.z) && selector.admits(&c, *i, l)
                })
                .map(|(_, l)| l)
                .collect();
            let step = seen.len().div_ceil(LINES_PER_POSE).max(1);
            for l in seen.iter().step_by(step) {
                view.edges.push([[c.x, c.y], [l.x, l.y]]);
            }
        }
    }
    Some(view)
}

/// Lines drawn from one pose of Fig. `traj_opt_viz` to the landmarks it could match.
const LINES_PER_POSE: usize = 12;
