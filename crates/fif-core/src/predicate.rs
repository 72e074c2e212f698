//! Which landmarks a position may see: position-only predicates for the build (Sec. IV: the set
//! `V_t` is selected by the position alone, before the rotation-dependent visibility).

use crate::{Point3, Vector3};

/// A position-only landmark predicate: may a camera at `position` observe landmark `index`
/// (at `landmark`) for some rotation? `index` refers to the landmark slice being processed.
pub trait LandmarkSelector: Sync {
    /// Whether the landmark is admitted.
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool;
    /// A one-line description recorded in field headers.
    fn describe(&self) -> String;
    /// A distance beyond which no landmark is admitted (m); infinite when the predicate has no
    /// such bound. Block fields use it to update only the blocks a new landmark can reach.
    fn max_distance(&self) -> f64 {
        f64::INFINITY
    }
}

/// Admits every landmark (the paper's simulation setting).
#[derive(Debug, Clone, Copy, Default)]
pub struct AllLandmarks;

impl LandmarkSelector for AllLandmarks {
    #[inline(always)]
    fn admits(&self, _: &Vector3, _: usize, _: &Point3) -> bool {
        true
    }
    fn describe(&self) -> String {
        "all".into()
    }
}

/// Admits landmarks whose Euclidean distance to the camera lies in `[min, max]`.
#[derive(Debug, Clone, Copy)]
pub struct DistanceRange {
    /// Smallest distance (m).
    pub min: f64,
    /// Largest distance (m).
    pub max: f64,
}

impl LandmarkSelector for DistanceRange {
    #[inline(always)]
    fn admits(&self, position: &Vector3, _: usize, landmark: &Point3) -> bool {
        let d2 = (landmark.coords - position).norm_squared();
        d2 >= self.min * self.min && d2 <= self.max * self.max
    }
    fn describe(&self) -> String {
        format!("distance[{}, {}]", self.min, self.max)
    }
    fn max_distance(&self) -> f64 {
        self.max
    }
}

/// Admits landmarks seen from within `max_angle` of their average view direction: the angle
/// between `position - landmark` and `directions[index]` (unit vectors from each landmark towards
/// the cameras that observed it) is at most `max_angle` (radians; the paper uses 60 deg).
#[derive(Debug, Clone)]
pub struct ViewCone {
    /// Average view direction per landmark, aligned with the landmark slice.
    pub directions: Vec<Vector3>,
    /// Cone half-angle (radians).
    pub max_angle: f64,
}

impl LandmarkSelector for ViewCone {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        let Some(dir) = self.directions.get(index) else {
            return false;
        };
        let to_cam = position - landmark.coords;
        let n = to_cam.norm();
        n > 0.0 && to_cam.dot(dir) >= self.max_angle.cos() * n * dir.norm()
    }
    fn describe(&self) -> String {
        format!("view_cone[{} deg]", self.max_angle.to_degrees())
    }
}

/// Both predicates must admit.
#[derive(Debug, Clone)]
pub struct Both<A, B>(pub A, pub B);

impl<A: LandmarkSelector, B: LandmarkSelector> LandmarkSelector for Both<A, B> {
    #[inline(always)]
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.0.admits(position, index, landmark) && self.1.admits(position, index, landmark)
    }
    fn describe(&self) -> String {
        format!("{} & {}", self.0.describe(), self.1.describe())
    }
    fn max_distance(&self) -> f64 {
        self.0.max_distance().min(self.1.max_distance())
    }
}

impl<T: LandmarkSelector + ?Sized> LandmarkSelector for &T {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        (**self).admits(position, index, landmark)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn max_distance(&self) -> f64 {
        (**self).max_distance()
    }
}

impl<T: LandmarkSelector + ?Sized> LandmarkSelector for Box<T> {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        (**self).admits(position, index, landmark)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
    fn max_distance(&self) -> f64 {
        (**self).max_distance()
    }
}

/// A selector seen through a subset of the landmarks: index `i` of the subset is landmark
/// `ids[i]` of the full set (so an index-based predicate such as [`ViewCone`] still applies).
#[derive(Debug, Clone, Copy)]
pub struct Remapped<'a, P: ?Sized> {
    /// The selector over the full set.
    pub inner: &'a P,
    /// Full-set index of each subset landmark.
    pub ids: &'a [usize],
}

impl<P: LandmarkSelector + ?Sized> LandmarkSelector for Remapped<'_, P> {
    #[inline(always)]
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        self.inner.admits(position, self.ids[index], landmark)
    }
    fn describe(&self) -> String {
        self.inner.describe()
    }
    fn max_distance(&self) -> f64 {
        self.inner.max_distance()
    }
}
