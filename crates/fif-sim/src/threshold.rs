//! Random landmark sets for the information threshold (Sec. V-B).

use fif_core::{Point3, Vector3};
use nalgebra::{Rotation3, Unit};
use rand::RngExt;

/// `n_sets` sets of `m` landmarks each, for a camera at the identity pose: each landmark is the
/// optical axis `e_3` rotated about a uniformly random axis by an angle uniform in
/// `[-hfov, hfov]` (`hfov` the half FoV, radians), times a depth uniform in `[d_min, d_max]`.
pub fn threshold_landmark_sets(
    m: usize,
    d_min: f64,
    d_max: f64,
    hfov: f64,
    n_sets: usize,
    seed: u64,
) -> Vec<Vec<Point3>> {
    let mut r = crate::rng(seed);
    (0..n_sets)
        .map(|_| {
            (0..m)
                .map(|_| {
                    let axis = loop {
                        let v = Vector3::new(
                            r.random_range(-1.0..1.0),
                            r.random_range(-1.0..1.0),
                            r.random_range(-1.0..1.0),
                        );
                        let n = v.norm();
                        if n > 1e-3 && n <= 1.0 {
                            break v / n;
                        }
                    };
                    let angle = r.random_range(-hfov..=hfov);
                    let depth = if d_max > d_min {
                        r.random_range(d_min..=d_max)
                    } else {
                        d_min
                    };
                    let dir = Rotation3::from_axis_angle(&Unit::new_unchecked(axis), angle)
                        * Vector3::z();
                    Point3::from(dir * depth)
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_are_in_the_cone_and_depth_range() {
        let sets = threshold_landmark_sets(10, 1.0, 3.0, 0.785, 50, 0);
        assert_eq!(sets.len(), 50);
        for p in sets.iter().flatten() {
            let n = p.coords.norm();
            assert!((1.0 - 1e-12..=3.0 + 1e-12).contains(&n));
            assert!((p.z / n).acos() <= 0.785 + 1e-12);
        }
        assert_eq!(sets, threshold_landmark_sets(10, 1.0, 3.0, 0.785, 50, 0));
    }
}
