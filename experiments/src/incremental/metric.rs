//! The information metric the replay records: the planners' log det (`ln(det + offset)`,
//! [`crate::planning::planning_log_det`], of the FIM of eq. `fim_separation`) at the best of
//! `yaws` horizontal headings.

use fif_core::error::Result;
use fif_core::{InformationMap, Metric, Point3, Pose, Vector3};

use crate::planning::planning_log_det;

/// The best log det over `yaws` evenly spaced horizontal headings at `position`; an error (e.g.
/// `NotCovered`) when the map cannot answer there.
pub fn best_yaw_log_det<M: InformationMap + ?Sized>(
    map: &M,
    position: &Vector3,
    yaws: usize,
) -> Result<f64> {
    let mut best = f64::NEG_INFINITY;
    for k in 0..yaws {
        let a = std::f64::consts::TAU * k as f64 / yaws as f64;
        let pose = Pose::looking(
            Point3::from(*position),
            Vector3::new(a.cos(), a.sin(), 0.0),
            -Vector3::z(),
        )?;
        best = best.max(planning_log_det(Metric::Det.eval(map, &pose)?).0);
    }
    Ok(best)
}
