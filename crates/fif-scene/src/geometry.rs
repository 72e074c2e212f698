//! Axis-aligned boxes: exact slab ray intersection and analytic signed distance.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// 3-D vector type used throughout the crate (metres, world frame).
pub type Vec3 = Vector3<f64>;

/// An axis-aligned box `[min, max]` (metres).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aabb {
    /// Minimum corner.
    pub min: [f64; 3],
    /// Maximum corner.
    pub max: [f64; 3],
}

/// Result of a ray/box entry test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxEntry {
    /// Ray parameter of the entry point (`origin + t * dir`).
    pub t: f64,
    /// Axis (0 = x, 1 = y, 2 = z) of the entered face.
    pub axis: usize,
    /// `true` when the entered face is the `max` face of `axis` (outward normal `+e_axis`).
    pub positive_face: bool,
}

#[inline]
fn sgn(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

impl Aabb {
    /// Box spanned by two opposite corners (any order).
    pub fn new(a: [f64; 3], b: [f64; 3]) -> Self {
        Self {
            min: [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])],
            max: [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])],
        }
    }

    /// Box from its centre and half extents.
    pub fn from_center_half(c: [f64; 3], h: [f64; 3]) -> Self {
        Self::new(
            [c[0] - h[0], c[1] - h[1], c[2] - h[2]],
            [c[0] + h[0], c[1] + h[1], c[2] + h[2]],
        )
    }

    /// Thin box (a "quad" with thickness) lying in the plane `coord` of `axis`, spanning
    /// `[a0, a1] x [b0, b1]` along the two other axes (in increasing axis order), extruded by
    /// `thickness` towards `-e_axis` when `thickness < 0` and towards `+e_axis` otherwise.
    pub fn thin_rect(
        axis: usize,
        coord: f64,
        a0: f64,
        a1: f64,
        b0: f64,
        b1: f64,
        thickness: f64,
    ) -> Self {
        let (ua, va) = face_axes(axis);
        let mut p = [0.0; 3];
        let mut q = [0.0; 3];
        p[axis] = coord;
        q[axis] = coord + thickness;
        p[ua] = a0;
        q[ua] = a1;
        p[va] = b0;
        q[va] = b1;
        Self::new(p, q)
    }

    /// Minimum corner as a vector.
    pub fn min_v(&self) -> Vec3 {
        Vec3::from(self.min)
    }

    /// Maximum corner as a vector.
    pub fn max_v(&self) -> Vec3 {
        Vec3::from(self.max)
    }

    /// Centre of the box.
    pub fn center(&self) -> Vec3 {
        (self.min_v() + self.max_v()) * 0.5
    }

    /// Half extents of the box.
    pub fn half_extents(&self) -> Vec3 {
        (self.max_v() - self.min_v()) * 0.5
    }

    /// Smallest box containing both.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: [
                self.min[0].min(o.min[0]),
                self.min[1].min(o.min[1]),
                self.min[2].min(o.min[2]),
            ],
            max: [
                self.max[0].max(o.max[0]),
                self.max[1].max(o.max[1]),
                self.max[2].max(o.max[2]),
            ],
        }
    }

    /// Whether `p` lies inside or on the box.
    pub fn contains(&self, p: &Vec3) -> bool {
        (0..3).all(|a| p[a] >= self.min[a] && p[a] <= self.max[a])
    }

    /// Slab test returning the clipped interval `[t_near, t_far]` of the ray inside the box,
    /// intersected with `[t_min, t_max]`; `inv_dir` is the component-wise reciprocal of the
    /// ray direction (infinite components are fine).
    #[inline]
    pub fn slab_interval(
        &self,
        origin: &Vec3,
        inv_dir: &Vec3,
        t_min: f64,
        t_max: f64,
    ) -> Option<(f64, f64)> {
        let mut t0 = t_min;
        let mut t1 = t_max;
        for a in 0..3 {
            let ta = (self.min[a] - origin[a]) * inv_dir[a];
            let tb = (self.max[a] - origin[a]) * inv_dir[a];
            // f64::min/max ignore NaN (0 * inf), which keeps degenerate slabs permissive.
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
        }
        (t0 <= t1).then_some((t0, t1))
    }

    /// Exact entry intersection of the ray `origin + t * dir`, `t in (t_min, t_max)`, with the
    /// box surface. Rays starting inside the box (entry before `t_min`) return `None`: boxes are
    /// solid obstacles seen from outside.
    #[inline]
    pub fn ray_entry(
        &self,
        origin: &Vec3,
        dir: &Vec3,
        inv_dir: &Vec3,
        t_min: f64,
        t_max: f64,
    ) -> Option<BoxEntry> {
        let mut t0 = t_min;
        let mut t1 = t_max;
        let mut axis = usize::MAX;
        for a in 0..3 {
            if dir[a] == 0.0 {
                if origin[a] < self.min[a] || origin[a] > self.max[a] {
                    return None;
                }
                continue;
            }
            let ta = (self.min[a] - origin[a]) * inv_dir[a];
            let tb = (self.max[a] - origin[a]) * inv_dir[a];
            let (near, far) = if ta <= tb { (ta, tb) } else { (tb, ta) };
            if near > t0 {
                t0 = near;
                axis = a;
            }
            if far < t1 {
                t1 = far;
            }
            if t0 > t1 {
                return None;
            }
        }
        if axis == usize::MAX {
            return None;
        }
        Some(BoxEntry {
            t: t0,
            axis,
            positive_face: dir[axis] < 0.0,
        })
    }

    /// Exact signed distance from `p` to the box surface: positive outside, negative inside.
    pub fn signed_distance(&self, p: &Vec3) -> f64 {
        self.signed_distance_gradient(p).0
    }

    /// Signed distance and its analytic gradient (unit length wherever it is defined).
    ///
    /// Outside, the gradient points from the closest surface point to `p`; inside, it is the
    /// outward normal of the nearest face. On ties (medial surfaces, exact centre) one of the
    /// valid sub-gradients is returned.
    pub fn signed_distance_gradient(&self, p: &Vec3) -> (f64, Vec3) {
        let d = p - self.center();
        let h = self.half_extents();
        let q = d.abs() - h;
        let outside = q.map(|x| x.max(0.0));
        let n = outside.norm();
        if n > 0.0 {
            let g = Vec3::new(
                outside.x * sgn(d.x),
                outside.y * sgn(d.y),
                outside.z * sgn(d.z),
            ) / n;
            (n, g)
        } else {
            let axis = q.imax();
            let mut g = Vec3::zeros();
            g[axis] = sgn(d[axis]);
            (q[axis], g)
        }
    }
}

/// The two in-face axes `(u_axis, v_axis)` of a face whose normal is along `axis`.
#[inline]
pub fn face_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}
