//! When a landmark becomes known: at the first step of the path whose camera observes it.
//!
//! "Observed" is geometric (the replay has no feature tracks): the landmark projects into the
//! paper's camera image (640 x 480, 90 deg horizontal field of view), lies within the
//! observation distance range, and the segment to it is not occluded by the scene's boxes (ray
//! cast). Its view direction is the unit vector from it to the camera that first observed it:
//! what an estimator knows of the landmark at that moment, and what the field's view cone uses.

use fif_core::{LandmarkSelector, PinholeCamera, Point3, Pose, Vector3};
use fif_scene::{LineOfSight, Scene};
use rayon::prelude::*;

/// The observation rule of one scene.
#[derive(Debug, Clone, Copy)]
pub struct Observer<'a> {
    /// The occluding scene.
    pub scene: &'a Scene,
    /// The camera.
    pub camera: PinholeCamera,
    /// Observed distances (m).
    pub distance: [f64; 2],
}

/// The first observation of a landmark: the step and the view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstSeen {
    /// Index of the pose.
    pub step: usize,
    /// Unit vector from the landmark to that pose's camera.
    pub view: Vector3,
}

impl<'a> Observer<'a> {
    /// The paper's camera in `scene`, observing within `distance`.
    pub fn new(scene: &'a Scene, distance: [f64; 2]) -> Self {
        Self {
            scene,
            camera: PinholeCamera::default(),
            distance,
        }
    }

    /// Whether the camera at `pose` observes `landmark` (image, distance, line of sight).
    pub fn observes(&self, pose: &Pose, landmark: &Point3) -> bool {
        let d = landmark.coords - pose.translation;
        let n = d.norm();
        if !(n >= self.distance[0] && n <= self.distance[1]) {
            return false;
        }
        let c = pose.rotation.inverse() * d;
        self.camera.sees(c.x, c.y, c.z)
            && LineOfSight::new(self.scene).admits(&pose.translation, 0, landmark)
    }

    /// The first pose of `path` that observes each of `landmarks` (None: never observed).
    pub fn first_seen(&self, path: &[Pose], landmarks: &[Point3]) -> Vec<Option<FirstSeen>> {
        landmarks
            .par_iter()
            .map(|l| {
                path.iter().enumerate().find_map(|(step, pose)| {
                    self.observes(pose, l).then(|| FirstSeen {
                        step,
                        view: (pose.translation - l.coords).normalize(),
                    })
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fif_scene::{Aabb, SceneBuilder};

    #[test]
    fn a_landmark_is_known_at_the_first_unoccluded_view_in_range_and_in_the_image() {
        // A wall at x in [5, 6] hides the landmark behind it from the start of the path.
        let mut b = SceneBuilder::new();
        b.add_textured_box(Aabb::new([5.0, -1.0, -1.0], [6.0, 1.0, 1.0]), 1, false);
        let scene = b.build();
        let obs = Observer::new(&scene, [0.5, 8.0]);
        let landmark = Point3::new(10.0, 0.0, 0.0);
        let along_x = |x: f64, y: f64| {
            Pose::looking(Point3::new(x, y, 0.0), Vector3::x(), -Vector3::z()).expect("pose")
        };
        let back =
            Pose::looking(Point3::new(9.0, 3.0, 0.0), -Vector3::x(), -Vector3::z()).expect("pose");
        let path = vec![
            along_x(0.0, 0.0), // occluded by the wall (and 10 m: beyond range)
            along_x(3.0, 0.0), // in range (7 m) and in the image, but occluded
            back,              // beside the wall, unoccluded, 3.2 m, but looking away
            along_x(4.0, 3.0), // unoccluded, 6.7 m, 27 deg off the axis: observed
            along_x(7.0, 0.0), // observed again: not the first time
        ];
        assert!(!obs.observes(&path[1], &landmark));
        assert!(!obs.observes(&path[2], &landmark));
        let seen = obs.first_seen(&path, &[landmark, Point3::new(-20.0, 0.0, 0.0)]);
        let first = seen[0].expect("observed");
        assert_eq!(first.step, 3);
        let expected = (Vector3::new(4.0, 3.0, 0.0) - landmark.coords).normalize();
        assert!((first.view - expected).norm() < 1e-12);
        assert_eq!(seen[1], None, "behind every camera");
    }
}
