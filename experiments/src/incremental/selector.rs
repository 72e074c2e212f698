//! The field's landmark selection in the replay: the planning maps' rule
//! ([`crate::planning::WarehouseSelector`]: distance range, view cone about the landmark's view
//! direction, line of sight), with the distance bound declared so that a new landmark updates
//! only the blocks within reach of it.

use std::sync::Arc;

use fif_core::{LandmarkSelector, Point3, Vector3};
use fif_scene::{Condition, Scene};

use crate::planning::{MapBuildSpec, PlanningWorld, WarehouseSelector};

/// [`WarehouseSelector`] over landmarks in the order they became known, with its reach.
#[derive(Debug, Clone)]
pub struct ExplorationSelector {
    inner: WarehouseSelector,
    reach: f64,
}

impl ExplorationSelector {
    /// The selection over `landmarks` with view directions `views` (index = the block field's
    /// landmark index), admitting distances `distance` and a view cone of `cone_deg`.
    pub fn new(
        condition: Condition,
        scene: Arc<Scene>,
        landmarks: &[Point3],
        views: &[Vector3],
        distance: [f64; 2],
        cone_deg: f64,
    ) -> Self {
        let world = PlanningWorld {
            scene,
            condition,
            landmarks: landmarks.to_vec(),
            views: views.to_vec(),
            name: "exploration".into(),
            stand_in: true,
            tracks: None,
        };
        let spec = MapBuildSpec {
            view_cone_deg: cone_deg,
            distance: (distance[0], distance[1]),
            cache_dir: None,
            ..MapBuildSpec::default()
        };
        Self {
            inner: WarehouseSelector::new(&world, &spec),
            reach: distance[1],
        }
    }
}

impl LandmarkSelector for ExplorationSelector {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.inner.admits(position, index, landmark)
    }
    fn describe(&self) -> String {
        self.inner.describe()
    }
    fn max_distance(&self) -> f64 {
        self.reach
    }
}
