//! The RRT* figures, per scene condition (the paper-like ones carry a `_paper_like` suffix), for
//! the first configuration, landmark set and seed: Fig. `rrt_vert_edges` (tree size over time,
//! one line per map), the final paths of every map, the paper's `rrt_vert_top` panels (early
//! vertices and edges of GP-det and PC-det, per landmark set) and Fig. `rrt_r2_a20_top` (GP-det
//! and No Info paths of every configuration with their headings).

use fif_report::top_view::{Heading, TopView, ValuedPoints, top_view};
use fif_report::{Series, line_chart};

use super::Rrt;
use super::config::Config;
use super::run::start_goal;
use crate::harness::{Ctx, HarnessError, Result};
use crate::layout::{DEFAULT_CONDITION, RunKey};
use crate::planning::MapVariant;
use crate::run_files::{base_view, read_col, read_states, read_xy};
use crate::worlds::WorldMaps;

/// The analysis plan's definitions of identical and inert runs.
fn run_kinds() -> Result<crate::analysis_plan::RunKinds> {
    crate::analysis_plan::AnalysisPlan::shipped()
        .map(|p| p.runs)
        .map_err(HarnessError::Experiment)
}

fn fe(e: fif_report::ReportError) -> HarnessError {
    HarnessError::Experiment(e.to_string())
}

/// A figure stem of `condition`: `stem` for the dense warehouse, `stem_paper_like` otherwise.
pub fn stem(base: &str, condition: &str) -> String {
    if condition == DEFAULT_CONDITION {
        base.into()
    } else {
        format!("{base}_{}", condition.replace('-', "_"))
    }
}

/// Draws every figure.
pub fn draw(ctx: &Ctx<'_, Rrt>) -> Result<()> {
    let config = ctx.config;
    let setup = ctx.setup()?;
    let variants = MapVariant::parse_all(&config.maps).map_err(HarnessError::Experiment)?;
    for cond in &config.worlds.conditions {
        let settings = config.settings(cond)?;
        let Some(sg) = settings.configurations.first() else {
            continue;
        };
        let key = |landmarks: &str, config: &str, map: &MapVariant| RunKey {
            experiment: "rrt".into(),
            condition: cond.clone(),
            config: config.into(),
            landmarks: landmarks.into(),
            map: *map,
            seed: config_seed(ctx.config),
        };
        let Some(first) = config.worlds.landmark_sets.first() else {
            continue;
        };
        let wm = setup.worlds.get(cond, first)?;
        let z_band = [
            settings.bounds_min[2] - settings.robot_radius,
            settings.bounds_max[2] + settings.robot_radius,
        ];
        growth(ctx, cond, &sg.name, first, &variants, &|m| {
            key(first, &sg.name, m)
        })?;
        final_paths(ctx, cond, &wm, z_band, &variants, &|m| {
            key(first, &sg.name, m)
        })?;
        for lm in &config.worlds.landmark_sets {
            let w = setup.worlds.get(cond, lm)?;
            early_trees(ctx, cond, &w, z_band, &variants, &|m| key(lm, &sg.name, m))?;
        }
        paths_over_landmarks(ctx, cond, &wm, z_band, &variants, &|c, m| key(first, c, m))?;
    }
    Ok(())
}

fn config_seed(config: &Config) -> Option<u64> {
    config.seeds.first().copied()
}

fn growth(
    ctx: &Ctx<'_, Rrt>,
    cond: &str,
    sg: &str,
    landmarks: &str,
    variants: &[MapVariant],
    key: &dyn Fn(&MapVariant) -> RunKey,
) -> Result<()> {
    let (mut vert, mut checked) = (Vec::new(), Vec::new());
    for v in variants {
        let dir = ctx.layout.run_dir(&key(v));
        let t = read_col(&dir, "growth", "elapsed_s");
        let log = |a: &[f64]| -> Vec<(f64, f64)> {
            t.iter()
                .zip(a)
                .filter(|(_, y)| **y > 0.0)
                .map(|(x, y)| (*x, y.log10()))
                .collect()
        };
        vert.push(Series {
            name: v.label(),
            points: log(&read_col(&dir, "growth", "vertices")),
        });
        checked.push(Series {
            name: v.label(),
            points: log(&read_col(&dir, "growth", "edges_checked")),
        });
    }
    line_chart(
        &ctx.layout.figure(&stem("rrt_vert_edges", cond)),
        &format!("RRT* tree vertices (edges = vertices - 1), {cond} / {sg} / {landmarks}"),
        "planning time (s)",
        "log10 vertices",
        &vert,
    )
    .map_err(fe)?;
    line_chart(
        &ctx.layout.figure(&stem("rrt_edges_checked", cond)),
        &format!("RRT* edges checked, {cond} / {sg} / {landmarks}"),
        "planning time (s)",
        "log10 edges checked",
        &checked,
    )
    .map_err(fe)
}

fn start_goal_markers(ctx: &Ctx<'_, Rrt>, key: &RunKey) -> Result<Vec<(String, [f64; 2])>> {
    let (s, g) = start_goal(ctx.config, key)?.states();
    Ok(vec![
        ("start".into(), [s.position.x, s.position.y]),
        ("goal".into(), [g.position.x, g.position.y]),
    ])
}

fn final_paths(
    ctx: &Ctx<'_, Rrt>,
    cond: &str,
    wm: &WorldMaps,
    z_band: [f64; 2],
    variants: &[MapVariant],
    key: &dyn Fn(&MapVariant) -> RunKey,
) -> Result<()> {
    let Some(first) = variants.first() else {
        return Ok(());
    };
    let k0 = key(first);
    let mut view = base_view(
        &format!(
            "RRT* final paths, {cond} / {} / {}",
            k0.config, k0.landmarks
        ),
        &wm.world,
        z_band,
        true,
    );
    let kinds = run_kinds()?;
    let mut seen: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
    for v in variants {
        let dir = ctx.layout.run_dir(&key(v));
        let p = read_xy(&dir, "body_path");
        let states = read_states(&dir, "body_path");
        // A variant without a path stays in the legend (the paper's X); one identical to an
        // earlier variant's (the plan's definition: position and yaw) is named so (it is drawn
        // under the later one).
        let label = match seen.iter().find(|(_, q)| kinds.identical(&states, q)) {
            _ if p.is_empty() => format!("{}: X, no path", v.label()),
            Some((other, _)) => format!("{} (= {other})", v.label()),
            None => v.label(),
        };
        seen.push((v.label(), states));
        view.paths.push((label, p));
    }
    view.markers = start_goal_markers(ctx, &k0)?;
    top_view(&ctx.layout.figure(&stem("rrt_final_paths", cond)), &view).map_err(fe)?;
    Ok(())
}

fn early_trees(
    ctx: &Ctx<'_, Rrt>,
    cond: &str,
    wm: &WorldMaps,
    z_band: [f64; 2],
    variants: &[MapVariant],
    key: &dyn Fn(&MapVariant) -> RunKey,
) -> Result<()> {
    let window = ctx.config.tree_window_fraction * ctx.config.rrt.time_budget_s.unwrap_or(0.0);
    for label in ["GP-det", "PC-det"] {
        let Some(v) = variants.iter().find(|v| v.label() == label) else {
            continue;
        };
        let k = key(v);
        let dir = ctx.layout.run_dir(&k);
        let pts = read_xy(&dir, "tree");
        let parents = read_col(&dir, "tree", "parent");
        let ids = read_col(&dir, "tree", "vertex");
        let added = read_col(&dir, "tree", "added_s");
        let index: std::collections::HashMap<u64, usize> = ids
            .iter()
            .enumerate()
            .map(|(j, &i)| (i as u64, j))
            .collect();
        let mut view: TopView = base_view(
            &format!(
                "RRT* vertices of the first {window:.1} s: {label}, {cond} / {} / {}",
                k.landmarks, k.config
            ),
            &wm.world,
            z_band,
            true,
        );
        view.edges = parents
            .iter()
            .enumerate()
            .filter_map(|(j, &p)| index.get(&(p as u64)).map(|&i| [pts[i], pts[j]]))
            .collect();
        view.valued = Some(ValuedPoints {
            name: format!("{label} vertices ({})", pts.len()),
            points: pts,
            values: added,
            range: [0.0, window.max(1e-3)],
            label: "vertex added at (s)".into(),
        });
        view.markers = start_goal_markers(ctx, &k)?;
        let name = format!("rrt_vert_top_{}_{}", k.landmarks.to_lowercase(), v.slug());
        top_view(&ctx.layout.figure(&stem(&name, cond)), &view).map_err(fe)?;
    }
    Ok(())
}

fn paths_over_landmarks(
    ctx: &Ctx<'_, Rrt>,
    cond: &str,
    wm: &WorldMaps,
    z_band: [f64; 2],
    variants: &[MapVariant],
    key: &dyn Fn(&str, &MapVariant) -> RunKey,
) -> Result<()> {
    let settings = ctx.config.settings(cond)?;
    let kinds = run_kinds()?;
    let mut view = base_view(
        &format!("RRT* paths over the {} landmarks ({cond})", wm.world.name),
        &wm.world,
        z_band,
        true,
    );
    for sg in &settings.configurations {
        let (s0, g0) = sg.states();
        merge_marker(
            &mut view.markers,
            &format!("{} start", sg.name),
            [s0.position.x, s0.position.y],
        );
        merge_marker(
            &mut view.markers,
            &format!("{} goal", sg.name),
            [g0.position.x, g0.position.y],
        );
        // No Info first, GP-det over it; a GP-det run identical to No Info's (the plan's
        // definition: position and yaw) is named so.
        let mut no_info: Vec<[f64; 4]> = Vec::new();
        for label in ["No Info", "GP-det"] {
            let Some(v) = variants.iter().find(|v| v.label() == label) else {
                continue;
            };
            let dir = ctx.layout.run_dir(&key(&sg.name, v));
            let p = read_xy(&dir, "body_path");
            let yaw = read_col(&dir, "body_path", "yaw");
            let k = view.paths.len();
            for (q, y) in p.iter().zip(&yaw) {
                view.headings.push(Heading {
                    path: k,
                    from: *q,
                    to: [q[0] + 1.5 * y.cos(), q[1] + 1.5 * y.sin()],
                });
            }
            let states = read_states(&dir, "body_path");
            if label == "No Info" {
                no_info = states.clone();
            }
            if !p.is_empty() {
                let same = label != "No Info" && kinds.identical(&states, &no_info);
                let name = match same {
                    true => format!("{label} ({}, = No Info)", sg.name),
                    false => format!("{label} ({})", sg.name),
                };
                view.paths.push((name, p));
            }
        }
    }
    let name = format!("rrt_{}_top", wm.world.name.replace('-', "_"));
    top_view(&ctx.layout.figure(&stem(&name, cond)), &view).map_err(fe)?;
    Ok(())
}

/// Adds a labelled marker, or joins its name to a marker within 3 m (labels of nearby starts and
/// goals would overlap).
fn merge_marker(markers: &mut Vec<(String, [f64; 2])>, name: &str, at: [f64; 2]) {
    let near = |p: &[f64; 2]| ((p[0] - at[0]).powi(2) + (p[1] - at[1]).powi(2)).sqrt() < 3.0;
    match markers.iter_mut().find(|(_, p)| near(p)) {
        Some((n, _)) => {
            n.push_str(" / ");
            n.push_str(name);
        }
        None => markers.push((name.to_string(), at)),
    }
}
