//! RRT*'s state validity in the planning experiments (Sec. VI-B): the body's ESDF clearance above
//! the robot radius, then the information threshold of the [`InformationObjective`] at the camera
//! pose of the mount. Counts and times every information query; finds a localizable heading for
//! a start or goal ([`InformationValidity::localizable_yaw`]).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use fif_core::InformationMap;
use nalgebra::Vector3;

use crate::esdf::Esdf;
use crate::mount::CameraMount;
use crate::objective::InformationObjective;
use crate::rrt_star::{State, StateValidity};

/// Clearance, then information: the validity of a body state.
pub struct InformationValidity<'a, P> {
    esdf: &'a Esdf,
    radius: f64,
    objective: &'a InformationObjective<P>,
    mount: CameraMount,
    info_ns: AtomicU64,
    info_n: AtomicU64,
    info_rejected: AtomicU64,
}

impl<'a, P: InformationMap> InformationValidity<'a, P> {
    /// Valid where `esdf` is above `radius` and `objective` admits the camera pose of `mount`.
    pub fn new(
        esdf: &'a Esdf,
        radius: f64,
        objective: &'a InformationObjective<P>,
        mount: CameraMount,
    ) -> Self {
        Self {
            esdf,
            radius,
            objective,
            mount,
            info_ns: AtomicU64::new(0),
            info_n: AtomicU64::new(0),
            info_rejected: AtomicU64::new(0),
        }
    }

    /// The camera mount.
    pub fn mount(&self) -> &CameraMount {
        &self.mount
    }

    /// The objective.
    pub fn objective(&self) -> &InformationObjective<P> {
        self.objective
    }

    /// Information queries made so far and their mean time (us; NaN before the first).
    pub fn info_queries(&self) -> (u64, f64) {
        let n = self.info_n.load(Ordering::Relaxed);
        let us = self.info_ns.load(Ordering::Relaxed) as f64 / 1e3 / n.max(1) as f64;
        (n, if n > 0 { us } else { f64::NAN })
    }

    /// How often the information term decided: the share of the states that passed the
    /// clearance check and were then refused by the threshold (NaN before the first query).
    /// Zero means the term never acted in this run (the run is the geometry-only planner's).
    pub fn info_active_fraction(&self) -> f64 {
        let n = self.info_n.load(Ordering::Relaxed);
        if n == 0 {
            return f64::NAN;
        }
        self.info_rejected.load(Ordering::Relaxed) as f64 / n as f64
    }

    /// The objective's value / threshold at the camera pose of `s` (see
    /// [`InformationObjective::ratio`]).
    pub fn info_ratio(&self, s: &State) -> f64 {
        self.objective
            .ratio(&self.mount.camera_pose_level(&s.position, s.yaw))
    }

    /// The state if valid, else the same position with the valid heading (10 deg steps) of
    /// largest information: a start or goal may face any direction, and the configured heading
    /// may look at a feature-poor wall for one map and not another. Unchanged when no heading
    /// is valid.
    pub fn localizable_yaw(&self, state: State) -> State
    where
        P: Sync,
    {
        if self.is_valid(&state.position, state.yaw) {
            return state;
        }
        let mut best: Option<(f64, f64)> = None;
        for k in 0..36 {
            let yaw = state.yaw + (k as f64 * 10.0).to_radians();
            if !self.is_valid(&state.position, yaw) {
                continue;
            }
            let camera = self.mount.camera_pose_level(&state.position, yaw);
            let v = self.objective.value(&camera).unwrap_or(f64::NEG_INFINITY);
            if best.is_none_or(|(b, _)| v > b) {
                best = Some((v, yaw));
            }
        }
        match best {
            Some((_, yaw)) => State {
                position: state.position,
                yaw: yaw.rem_euclid(std::f64::consts::TAU),
            },
            None => state,
        }
    }
}

impl<P: InformationMap + Sync> StateValidity for InformationValidity<'_, P> {
    fn is_valid(&self, position: &Vector3<f64>, yaw: f64) -> bool {
        match self.esdf.distance(position) {
            Some(d) if d > self.radius => {}
            _ => return false,
        }
        let camera = self.mount.camera_pose_level(position, yaw);
        let t = Instant::now();
        let ok = self.objective.admits(&camera);
        self.info_ns
            .fetch_add(t.elapsed().as_nanos() as u64, Ordering::Relaxed);
        self.info_n.fetch_add(1, Ordering::Relaxed);
        if !ok {
            self.info_rejected.fetch_add(1, Ordering::Relaxed);
        }
        ok
    }
}

/// The smallest exact clearance along a path of states: `signed_distance` of the body position
/// sampled every `step` m along each edge (both ends included); `+inf` for fewer than 2 states.
pub fn path_clearance(
    path: &[State],
    step: f64,
    signed_distance: impl Fn(&Vector3<f64>) -> f64,
) -> f64 {
    let mut min_clear = f64::INFINITY;
    for w in path.windows(2) {
        let n = (((w[1].position - w[0].position).norm() / step).ceil() as usize).max(1);
        for i in 0..=n {
            let p = w[0].interpolate(&w[1], i as f64 / n as f64).position;
            min_clear = min_clear.min(signed_distance(&p));
        }
    }
    min_clear
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_clearance_is_the_smallest_distance_along_the_edges() {
        // Distance to the plane x = 1: the path from x = 0 to x = 0.9 comes within 0.1 m.
        let path = [
            State {
                position: Vector3::new(0.0, 0.0, 0.0),
                yaw: 0.0,
            },
            State {
                position: Vector3::new(0.9, 0.0, 0.0),
                yaw: 0.0,
            },
            State {
                position: Vector3::new(0.0, 1.0, 0.0),
                yaw: 0.0,
            },
        ];
        let c = path_clearance(&path, 0.05, |p| 1.0 - p.x);
        assert!((c - 0.1).abs() < 1e-12, "{c}");
        assert_eq!(
            path_clearance(&path[..1], 0.05, |p| 1.0 - p.x),
            f64::INFINITY
        );
    }

    #[test]
    fn the_active_fraction_counts_the_states_the_threshold_refused() {
        use crate::objective::ObjectiveMap;
        use fif_core::{AllLandmarks, Metric, PinholeCamera, Point3, PointCloudMap};
        // Landmarks ahead along +x: a camera at yaw 0 sees them, at yaw pi it sees none.
        let landmarks: Vec<Point3> = (0..40)
            .map(|i| Point3::new(4.0, 0.1 * (i % 7) as f64 - 0.3, 0.1 * (i % 5) as f64))
            .collect();
        let pc =
            PointCloudMap::new(landmarks, PinholeCamera::default(), AllLandmarks, 1.0).unwrap();
        let mount = CameraMount::default();
        let ahead = mount.camera_pose_level(&Vector3::zeros(), 0.0);
        let raw = Metric::Trace.eval(&pc, &ahead).unwrap();
        let objective = InformationObjective::new(
            ObjectiveMap::PointCloud(Box::new(pc)),
            Some(Metric::Trace),
            0.5 * raw,
        );
        let esdf = Esdf::from_fn([-2.0; 3], [2.0; 3], 0.5, |_| 10.0).unwrap();
        let v = InformationValidity::new(&esdf, 1.0, &objective, mount);
        assert!(v.info_active_fraction().is_nan());
        let p = Vector3::zeros();
        assert!(v.is_valid(&p, 0.0));
        assert!(!v.is_valid(&p, std::f64::consts::PI));
        assert!(v.is_valid(&p, 0.0));
        assert!(!v.is_valid(&p, std::f64::consts::PI));
        assert_eq!(v.info_active_fraction(), 0.5);
        // Outside the ESDF the clearance refuses first: the information term is not asked.
        assert!(!v.is_valid(&Vector3::new(5.0, 0.0, 0.0), 0.0));
        assert_eq!(v.info_queries().0, 4);
    }
}
