//! What the planners' run folders hold, read back for figures: columns of a run's tables, and
//! the top view of a world that the planning figures draw on.

use std::path::Path;

use fif_report::Table;
use fif_report::top_view::TopView;
use fif_scene::WAREHOUSE_INTERIOR;

use crate::planning::PlanningWorld;

/// The `(x, y)` columns of `dir/stem.csv` (empty when the run wrote none).
pub fn read_xy(dir: &Path, stem: &str) -> Vec<[f64; 2]> {
    let Ok(t) = Table::read_csv(&dir.join(format!("{stem}.csv"))) else {
        return Vec::new();
    };
    match (t.f64_column("x"), t.f64_column("y")) {
        (Ok(x), Ok(y)) => x.into_iter().zip(y).map(|(a, b)| [a, b]).collect(),
        _ => Vec::new(),
    }
}

/// The states `[x, y, z, yaw]` of `dir/stem.csv` (empty when the run wrote none).
pub fn read_states(dir: &Path, stem: &str) -> Vec<[f64; 4]> {
    let Ok(t) = Table::read_csv(&dir.join(format!("{stem}.csv"))) else {
        return Vec::new();
    };
    let cols: Vec<Vec<f64>> = ["x", "y", "z", "yaw"]
        .iter()
        .map(|c| t.f64_column(c).unwrap_or_default())
        .collect();
    let n = cols.iter().map(Vec::len).min().unwrap_or(0);
    (0..n)
        .map(|i| [cols[0][i], cols[1][i], cols[2][i], cols[3][i]])
        .collect()
}

/// The column `name` of `dir/stem.csv` (empty when missing).
pub fn read_col(dir: &Path, stem: &str, name: &str) -> Vec<f64> {
    Table::read_csv(&dir.join(format!("{stem}.csv")))
        .and_then(|t| t.f64_column(name))
        .unwrap_or_default()
}

/// A top view of the whole warehouse: the boxes that reach into the height band `z_band`, and
/// the landmarks when asked.
pub fn base_view(title: &str, world: &PlanningWorld, z_band: [f64; 2], landmarks: bool) -> TopView {
    let mut v = TopView::new(
        title,
        [0.0, WAREHOUSE_INTERIOR[0]],
        [0.0, WAREHOUSE_INTERIOR[1]],
    );
    v.obstacles = world
        .scene
        .boxes()
        .iter()
        .filter(|b| b.max[2] > z_band[0] && b.min[2] < z_band[1])
        .map(|b| [b.min[0], b.min[1], b.max[0], b.max[1]])
        .collect();
    if landmarks {
        v.landmarks = world.landmarks.iter().map(|p| [p.x, p.y]).collect();
    }
    v
}
