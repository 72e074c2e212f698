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
    // The sets are nested (r1-a30 is a stricter filter of the same model than r2-a20): each is
    // drawn without the points of the sets after it, so no point is hidden under another.
    let mut sets = Vec::new();
    for name in &ctx.config.filters {
        let path = ctx.layout.landmark_set(cond, name);
        let (points, _) =
            fif_sim::files::read_landmarks_with_views(&path).map_err(|e| e.to_string())?;
        let xy: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
        sets.push((name.clone(), xy));
    }
    for (k, (name, xy)) in sets.iter().enumerate() {
        let later: std::collections::HashSet<[u64; 2]> = sets[k + 1..]
            .iter()
            .flat_map(|(_, v)| v.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]))
            .collect();
        let own: Vec<[f64; 2]> = xy
            .iter()
            .filter(|p| !later.contains(&[p[0].to_bits(), p[1].to_bits()]))
            .copied()
            .collect();
        let label = match k + 1 < sets.len() {
            true => format!(
                "{name}: {} points, {} not in the sets below",
                xy.len(),
                own.len()
            ),
            false => format!("{name}: {} points", xy.len()),
        };
        view.point_sets.push((label, own));
    }
    top_view(&ctx.layout.figure(&stem("exp_mapping", cond)), &view).map_err(|e| e.to_string())?;
    Ok(())
}
