//! One case: a field's optimal axes at every position, as angles to the point cloud's.

use fif_core::{Lattice, Metric, QueryAt, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Config;
use super::search::{angle_deg, best_axis};
use super::views::elevation_deg;
use crate::harness::Result;

/// The metrics of Fig. `sim_orient_boxplot`, in its order.
pub const METRICS: [Metric; 3] = [Metric::Det, Metric::MinEig, Metric::Trace];

/// The angle between a field's and the point cloud's optimal axis at one position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The map.
    pub map: String,
    /// The metric.
    pub metric: String,
    /// Position index.
    pub position: u64,
    /// The angle (deg).
    pub angle_deg: f64,
    /// Elevation of the field's optimal axis above the horizontal plane (deg).
    pub elevation_deg: f64,
    /// Elevation of the point cloud's optimal axis (deg).
    pub pc_elevation_deg: f64,
}

/// The landmarks, lattice, positions, spiral axes and the point cloud's optimal axes.
pub struct Setup {
    landmarks: Vec<fif_core::Point3>,
    lattice: Lattice,
    positions: Vec<Vector3>,
    coarse: Vec<Vector3>,
    pc_best: Vec<[Vector3; 3]>,
}

impl Setup {
    /// The setting of `config`, with the point cloud's optimal axis per position and metric.
    pub fn new(config: &Config) -> Result<Self> {
        let coarse = fif_sim::sphere_axes(config.coarse_axes.max(8));
        let lattice = crate::paper_lattice();
        let landmarks = crate::paper_box_landmarks(config.landmarks, config.landmark_seed);
        let (lo, hi) = crate::paper_pose_box();
        let positions: Vec<Vector3> =
            fif_sim::random_poses(config.positions, lo, hi, config.position_seed)
                .iter()
                .map(|p| lattice.nearest(&p.translation).map(|i| lattice.point(i)))
                .collect::<std::result::Result<_, _>>()?;
        let pc = crate::point_cloud(&landmarks)?;
        let pc_best = positions
            .par_iter()
            .map(|t| METRICS.map(|m| best_axis(&pc, *t, m, &coarse, config.refine_rounds).0))
            .collect();
        Ok(Self {
            landmarks,
            lattice,
            positions,
            coarse,
            pc_best,
        })
    }
}

/// The rows of `map`: per metric, per position.
pub fn run(map: &str, config: &Config, setup: &Setup) -> Result<Vec<Row>> {
    let name: crate::MapName = map.parse()?;
    let field = name.build(setup.lattice, &setup.landmarks)?;
    let q = field.at(QueryAt::Nearest);
    let mut rows = Vec::new();
    for (k, metric) in METRICS.iter().enumerate() {
        let axes: Vec<(Vector3, Vector3)> = setup
            .positions
            .par_iter()
            .zip(&setup.pc_best)
            .map(|(t, best)| {
                let axis = best_axis(&q, *t, *metric, &setup.coarse, config.refine_rounds).0;
                (axis, best[k])
            })
            .collect();
        rows.extend(axes.into_iter().enumerate().map(|(i, (a, pc))| Row {
            map: map.into(),
            metric: metric.name().into(),
            position: i as u64,
            angle_deg: angle_deg(&a, &pc),
            elevation_deg: elevation_deg(&a),
            pc_elevation_deg: elevation_deg(&pc),
        }));
    }
    Ok(rows)
}

/// The angles of each (map, metric), in the order they first appear.
pub fn groups(rows: &[Row]) -> Vec<(&str, &str, Vec<f64>)> {
    grouped(rows, |r| r.angle_deg)
}

/// `value` of the rows of each (map, metric), in the order they first appear.
pub fn grouped(rows: &[Row], value: impl Fn(&Row) -> f64) -> Vec<(&str, &str, Vec<f64>)> {
    let mut out: Vec<(&str, &str, Vec<f64>)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|g| g.0 == r.map && g.1 == r.metric) {
            Some(g) => g.2.push(value(r)),
            None => out.push((r.map.as_str(), r.metric.as_str(), vec![value(r)])),
        }
    }
    out
}

/// The percentage of `elevations` (deg) steeper than [`fif_report::quiver::STEEP_DEG`].
pub fn steep_pct(elevations: &[f64]) -> f64 {
    let steep = elevations
        .iter()
        .filter(|e| e.abs() > fif_report::quiver::STEEP_DEG)
        .count();
    100.0 * steep as f64 / elevations.len().max(1) as f64
}
