//! Fig. `exp_mapping`: a top view of the mapped landmarks of every set over the scene's
//! footprint (`exp_mapping.png` for the dense warehouse, `exp_mapping_paper_like.png`).

use fif_report::top_view::{TopView, top_view};
use fif_scene::{Scene, WAREHOUSE_INTERIOR};

use super::MapWarehouse;
use crate::harness::Ctx;
use crate::planning::condition;
use crate::rrt::stem;

/// Draws the landmark sets of `cond`.
pub fn landmarks(ctx: &Ctx<'_, MapWarehouse>, cond: &str) -> Result<(), String> {
    let scene = Scene::warehouse_with(ctx.config.scene_seed, condition(cond)?);
    let mut view = TopView::new(
        &format!("COLMAP landmarks of the {cond} warehouse (top view)"),
        [0.0, WAREHOUSE_INTERIOR[0]],
        [0.0, WAREHOUSE_INTERIOR[1]],
    );
    view.obstacles = scene
        .boxes()
        .iter()
        .filter(|b| b.max[2] > 1.0 && b.min[2] < 5.0)
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    for name in &ctx.config.filters {
        let path = ctx.layout.landmark_set(cond, name);
        let (points, _) =
            fif_sim::files::read_landmarks_with_views(&path).map_err(|e| e.to_string())?;
        view.point_sets.push((
            format!("{name} ({} points)", points.len()),
            points.iter().map(|p| [p.x, p.y]).collect(),
        ));
    }
    top_view(&ctx.layout.figure(&stem("exp_mapping", cond)), &view).map_err(|e| e.to_string())?;
    Ok(())
}
