//! One case: a map's metric values along both trajectories, for every metric.

use fif_core::{Lattice, Pose, QueryAt, Vector3};
use serde::{Deserialize, Serialize};

use super::Config;
use crate::harness::Result;

/// The two trajectories: `(name, x-axis label)`.
pub const TRAJECTORIES: [(&str, &str); 2] = [
    ("rotation", "rotation angle (deg)"),
    ("translation", "distance along the diagonal (m)"),
];

/// One metric value along a trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The map.
    pub map: String,
    /// `rotation` or `translation`.
    pub trajectory: String,
    /// The metric.
    pub metric: String,
    /// Pose index.
    pub i: u64,
    /// Position along the trajectory (deg or m).
    pub x: f64,
    /// The metric's value (NaN where it failed).
    pub value: f64,
}

/// The landmarks, the lattice, the point cloud and the two trajectories with their x values.
pub struct Setup {
    landmarks: Vec<fif_core::Point3>,
    lattice: Lattice,
    pc: fif_core::PointCloudMap,
    trajectories: [(Vec<Pose>, Vec<f64>); 2],
}

impl Setup {
    /// The setting of `config`.
    pub fn new(config: &Config) -> Result<Self> {
        let landmarks = crate::paper_box_landmarks(config.landmarks, config.landmark_seed);
        let rotation = fif_sim::pure_rotation(
            Vector3::new(0.1, 0.2, 0.3),
            config.rotation_step_deg,
            config.rotation_poses,
        );
        let look = fif_sim::rotation_for_axis(&Vector3::new(1.0, 0.3, 0.0));
        let translation = fif_sim::straight_line(
            Vector3::new(-3.6, -3.6, -1.6),
            Vector3::new(3.6, 3.6, 1.6),
            config.translation_poses,
            look,
        );
        let angles = (0..rotation.len())
            .map(|i| i as f64 * config.rotation_step_deg)
            .collect();
        let distances = translation
            .iter()
            .map(|p| (p.translation - translation[0].translation).norm())
            .collect();
        Ok(Self {
            pc: crate::point_cloud(&landmarks)?,
            landmarks,
            lattice: crate::paper_lattice(),
            trajectories: [(rotation, angles), (translation, distances)],
        })
    }
}

/// The rows of `map`.
pub fn run(map: &str, config: &Config, setup: &Setup) -> Result<Vec<Row>> {
    let name: crate::MapName = map.parse()?;
    let field = if map == "PC" {
        None
    } else {
        Some(name.build(setup.lattice, &setup.landmarks)?)
    };
    let mut rows = Vec::new();
    for ((tname, _), (poses, xs)) in TRAJECTORIES.iter().zip(&setup.trajectories) {
        for metric in config.metrics()? {
            for (i, (p, x)) in poses.iter().zip(xs).enumerate() {
                let value = match &field {
                    None => metric.eval(&setup.pc, p),
                    Some(f) => metric.eval(&f.at(QueryAt::Trilinear), p),
                }
                .unwrap_or(f64::NAN);
                rows.push(Row {
                    map: map.into(),
                    trajectory: (*tname).into(),
                    metric: metric.name().into(),
                    i: i as u64,
                    x: *x,
                    value,
                });
            }
        }
    }
    Ok(rows)
}

/// `rows` ordered by trajectory, then metric, then map (the config's orders), then pose.
pub fn in_table_order(rows: &[Row], config: &Config) -> Result<Vec<Row>> {
    let metrics: Vec<String> = config
        .metrics()?
        .iter()
        .map(|m| m.name().to_string())
        .collect();
    let pos = |list: &[String], v: &str| list.iter().position(|x| x == v).unwrap_or(usize::MAX);
    let traj = |t: &str| {
        TRAJECTORIES
            .iter()
            .position(|x| x.0 == t)
            .unwrap_or(usize::MAX)
    };
    let mut out = rows.to_vec();
    out.sort_by_key(|r| {
        (
            traj(&r.trajectory),
            pos(&metrics, &r.metric),
            pos(&config.maps, &r.map),
            r.i,
        )
    });
    Ok(out)
}

/// One curve: the rows of one (map, trajectory, metric), in pose order.
pub struct Curve<'a> {
    /// The map.
    pub map: &'a str,
    /// The trajectory.
    pub trajectory: &'a str,
    /// The metric.
    pub metric: &'a str,
    /// Positions along the trajectory.
    pub xs: Vec<f64>,
    /// The metric's values.
    pub values: Vec<f64>,
}

/// The curves of `rows` (consecutive rows of the same map, trajectory and metric).
pub fn curves(rows: &[Row]) -> Vec<Curve<'_>> {
    let mut out: Vec<Curve<'_>> = Vec::new();
    for r in rows {
        let same = out.last().is_some_and(|c| {
            c.map == r.map && c.trajectory == r.trajectory && c.metric == r.metric
        });
        if !same {
            out.push(Curve {
                map: &r.map,
                trajectory: &r.trajectory,
                metric: &r.metric,
                xs: vec![],
                values: vec![],
            });
        }
        if let Some(c) = out.last_mut() {
            c.xs.push(r.x);
            c.values.push(r.value);
        }
    }
    out
}
