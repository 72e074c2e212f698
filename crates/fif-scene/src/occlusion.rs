//! Which landmarks a position can see past the scene's obstacles: the occlusion part of the
//! position-only landmark selection for field builds (Sec. IV, the set `V_t`; the original
//! implementation used rendered depth maps, we use exact ray casting against the boxes).

use fif_core::{LandmarkSelector, Point3, Vector3};

use crate::Scene;

/// Admits a landmark when the segment from the camera position to it hits no box before the
/// landmark itself (within `tolerance` metres of it, since landmarks lie on surfaces).
#[derive(Debug, Clone, Copy)]
pub struct LineOfSight<'a> {
    /// The scene whose boxes occlude.
    pub scene: &'a Scene,
    /// Distance short of the landmark below which a hit still counts as the landmark's own
    /// surface (m).
    pub tolerance: f64,
}

impl<'a> LineOfSight<'a> {
    /// Line of sight in `scene` with a 5 cm surface tolerance.
    pub fn new(scene: &'a Scene) -> Self {
        Self {
            scene,
            tolerance: 0.05,
        }
    }

    /// Whether `landmark` is visible from `position` (no occluder on the segment).
    pub fn visible(&self, position: &Vector3, landmark: &Point3) -> bool {
        let d = landmark.coords - position;
        let n = d.norm();
        if n <= self.tolerance {
            return true;
        }
        // `t` is in units of |d|: stop `tolerance` short of the landmark.
        self.scene
            .cast_ray(position, &d, 0.0, 1.0 - self.tolerance / n)
            .is_none()
    }
}

impl LandmarkSelector for LineOfSight<'_> {
    fn admits(&self, position: &Vector3, _: usize, landmark: &Point3) -> bool {
        self.visible(position, landmark)
    }
    fn describe(&self) -> String {
        format!(
            "line_of_sight[{} boxes, tol {} m]",
            self.scene.boxes().len(),
            self.tolerance
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Aabb, SceneBuilder};

    fn wall_scene() -> Scene {
        let mut b = SceneBuilder::new();
        // A wall at x in [2, 2.2], y, z in [-1, 1]; a target box behind it at x in [5, 6].
        b.add_textured_box(Aabb::new([2.0, -1.0, -1.0], [2.2, 1.0, 1.0]), 1, false);
        b.add_textured_box(Aabb::new([5.0, -3.0, -1.0], [6.0, 3.0, 1.0]), 2, false);
        b.build()
    }

    #[test]
    fn a_wall_hides_the_surface_behind_it_and_only_that() {
        let s = wall_scene();
        let los = LineOfSight::new(&s);
        let eye = Vector3::zeros();
        // Straight behind the wall: occluded.
        assert!(!los.visible(&eye, &Point3::new(5.0, 0.0, 0.0)));
        // Beside the wall's shadow: visible, although the landmark lies on the box's face.
        assert!(los.visible(&eye, &Point3::new(5.0, 2.8, 0.0)));
        // On the wall's own front face: visible.
        assert!(los.visible(&eye, &Point3::new(2.0, 0.3, 0.2)));
        // The wall's back face is hidden by the wall itself.
        assert!(!los.visible(&eye, &Point3::new(2.2, 0.3, 0.2)));
        assert!(los.admits(&eye, 0, &Point3::new(5.0, 2.8, 0.0)));
    }
}
