//! The files of one RRT* run folder: `path_poses.csv` (the final path's vertices as CAMERA
//! poses, `tx,ty,tz,qw,qx,qy,qz`, for rendering and COLMAP localization), `body_path` (x, y, z,
//! yaw), `growth` (vertices, edges, edges checked and best cost over time) and `tree` (the
//! vertices added in the first part of the budget, with parents and insertion times, for Fig.
//! `rrt_vert_top`).

use std::path::Path;

use fif_plan::rrt_star::{RrtStarResult, State};
use fif_report::Table;
use fif_report::table::Values;

use super::run::Validity;

fn fe(e: fif_report::ReportError) -> String {
    e.to_string()
}

/// The states localized along `path`: its vertices and, on an edge longer than `spacing` (m),
/// evenly spaced states at most `spacing` apart (position and shortest-arc yaw interpolated,
/// as the planner checks its edges).
pub fn view_states(path: &[State], spacing: f64) -> Vec<State> {
    let mut out: Vec<State> = path.first().copied().into_iter().collect();
    for w in path.windows(2) {
        let d = (w[1].position - w[0].position).norm();
        let n = ((d / spacing).ceil() as usize).max(1);
        for i in 1..=n {
            out.push(w[0].interpolate(&w[1], i as f64 / n as f64));
        }
    }
    out
}

/// Writes the folder `dir` of `result` (the tree's vertices up to `window_s`; the views to
/// localize at most `view_spacing` apart).
pub fn write(
    dir: &Path,
    result: &RrtStarResult,
    validity: &Validity<'_>,
    window_s: f64,
    view_spacing: f64,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = result.path.clone().unwrap_or_default();
    let poses: Vec<fif_core::Pose> = view_states(&path, view_spacing)
        .iter()
        .map(|s| validity.mount().camera_pose_level(&s.position, s.yaw))
        .collect();
    fif_sim::files::write_poses(&dir.join(crate::layout::RRT_POSES), &poses)
        .map_err(|e| e.to_string())?;
    let col = |f: &dyn Fn(&State) -> f64| Values::F64(path.iter().map(f).collect());
    Table::new(vec![
        ("i", Values::U64((0..path.len() as u64).collect())),
        ("x", col(&|s| s.position.x)),
        ("y", col(&|s| s.position.y)),
        ("z", col(&|s| s.position.z)),
        ("yaw", col(&|s| s.yaw)),
    ])
    .map_err(fe)?
    .write(dir, "body_path")
    .map_err(fe)?;
    write_growth(dir, result)?;
    write_tree(dir, result, window_s)
}

fn write_growth(dir: &Path, result: &RrtStarResult) -> Result<(), String> {
    let h = &result.history;
    let u = |f: &dyn Fn(usize) -> u64| Values::U64((0..h.len()).map(f).collect());
    let x = |f: &dyn Fn(usize) -> f64| Values::F64((0..h.len()).map(f).collect());
    Table::new(vec![
        ("iteration", u(&|i| h[i].iteration)),
        ("elapsed_s", x(&|i| h[i].elapsed_s)),
        ("vertices", u(&|i| h[i].vertices as u64)),
        ("edges", u(&|i| h[i].edges as u64)),
        ("edges_checked", u(&|i| h[i].edges_checked)),
        ("best_cost", x(&|i| h[i].best_cost)),
    ])
    .map_err(fe)?
    .write(dir, "growth")
    .map_err(fe)
}

fn write_tree(dir: &Path, result: &RrtStarResult, window_s: f64) -> Result<(), String> {
    let t = &result.tree;
    let keep: Vec<usize> = (0..t.len()).filter(|&i| t.added_s[i] <= window_s).collect();
    let x = |f: &dyn Fn(usize) -> f64| Values::F64(keep.iter().map(|&i| f(i)).collect());
    Table::new(vec![
        (
            "vertex",
            Values::U64(keep.iter().map(|&i| i as u64).collect()),
        ),
        ("x", x(&|i| t.states[i].position.x)),
        ("y", x(&|i| t.states[i].position.y)),
        ("z", x(&|i| t.states[i].position.z)),
        ("yaw", x(&|i| t.states[i].yaw)),
        (
            "parent",
            Values::U64(
                keep.iter()
                    .map(|&i| t.parents[i].unwrap_or(i) as u64)
                    .collect(),
            ),
        ),
        ("added_s", x(&|i| t.added_s[i])),
    ])
    .map_err(fe)?
    .write(dir, "tree")
    .map_err(fe)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_keep_every_vertex_and_are_at_most_the_spacing_apart() {
        let path = vec![
            State::new(0.0, 0.0, 1.0, 0.0),
            State::new(1.0, 0.0, 1.0, 0.5),
            State::new(11.0, 0.0, 1.0, 3.0),
        ];
        let v = view_states(&path, 4.0);
        // 0 -> 1: one step; 1 -> 11 (10 m): three steps of 3.33 m.
        assert_eq!(v.len(), 1 + 1 + 3);
        for p in &path {
            assert!(v.contains(p), "vertex {p:?} missing");
        }
        for w in v.windows(2) {
            assert!((w[1].position - w[0].position).norm() <= 4.0 + 1e-12);
        }
        assert!((v[2].position.x - (1.0 + 10.0 / 3.0)).abs() < 1e-12);
        assert!((v[2].yaw - (0.5 + 2.5 / 3.0)).abs() < 1e-12);
        assert!(view_states(&[], 4.0).is_empty());
        assert_eq!(view_states(&path[..1], 4.0).len(), 1);
    }
}
