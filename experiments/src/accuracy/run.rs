//! One case: build a map's field and compare its FIM with the point cloud's at every pose.

use fif_core::map::SampledAt;
use fif_core::{InformationMap, Lattice, PointCloudMap, Pose, QueryAt};
use serde::{Deserialize, Serialize};

use super::Config;
use crate::MapName;
use crate::harness::Result;

/// One comparison: a map, a query mode, a pose and the difference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The map (paper notation).
    pub map: String,
    /// `nearest` or `trilinear`.
    pub at: String,
    /// Index of the pose.
    pub pose: u64,
    /// Eq. `fim_rel_diff`, in percent.
    pub rel_diff_pct: f64,
}

/// What every case shares: the paper's setting and its exact point cloud.
pub struct Setup {
    lattice: Lattice,
    landmarks: Vec<fif_core::Point3>,
    poses: Vec<Pose>,
    pc: PointCloudMap,
}

impl Setup {
    /// The setting of `config`.
    pub fn new(config: &Config) -> Result<Self> {
        let s = fif_sim::PaperSetting::new(
            config.landmarks,
            config.landmark_seed,
            config.poses,
            config.pose_seed,
        );
        Ok(Self {
            pc: crate::point_cloud(&s.landmarks)?,
            lattice: s.lattice,
            landmarks: s.landmarks,
            poses: s.poses,
        })
    }
}

/// The rows of `map`: nearest, then trilinear, each over every pose.
pub fn run(map: &str, setup: &Setup) -> Result<Vec<Row>> {
    let name: MapName = map.parse()?;
    let field = name.build(setup.lattice, &setup.landmarks)?;
    let pc_near = SampledAt {
        map: &setup.pc,
        lattice: setup.lattice,
        at: QueryAt::Nearest,
    };
    let mut rows = Vec::with_capacity(2 * setup.poses.len());
    for (at, mode) in [
        (QueryAt::Nearest, "nearest"),
        (QueryAt::Trilinear, "trilinear"),
    ] {
        let q = field.at(at);
        for (i, p) in setup.poses.iter().enumerate() {
            let exact = match at {
                QueryAt::Nearest => pc_near.fim(p),
                QueryAt::Trilinear => setup.pc.fim(p),
            }?;
            let approx = q.fim(p)?;
            rows.push(Row {
                map: map.to_string(),
                at: mode.to_string(),
                pose: i as u64,
                rel_diff_pct: fif_core::fim_rel_diff::fim_rel_diff_pct(&approx, &exact),
            });
        }
    }
    Ok(rows)
}
