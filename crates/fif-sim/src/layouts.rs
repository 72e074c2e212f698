//! Structured landmark layouts for the field visualisations (Fig. `sim_viz`): walls, a square
//! pillar and a cluster, inside the paper's 10 x 10 x 5 m box centred at the origin. Each is a
//! seeded function of a few parameters; points are uniform on the named surfaces.

use fif_core::{Point3, Vector3};
use rand::RngExt;
use rand_distr::{Distribution, Normal};

use crate::landmarks::{PAPER_LANDMARK_MAX, PAPER_LANDMARK_MIN};

/// A vertical wall of the paper's box: `side` 0: y = max (north), 1: x = max (east),
/// 2: y = min (south), 3: x = min (west); landmarks uniform over its 10 x 5 m face.
fn wall_point(side: usize, r: &mut rand::rngs::StdRng) -> Point3 {
    let (lo, hi) = (PAPER_LANDMARK_MIN, PAPER_LANDMARK_MAX);
    let a = r.random_range(lo[0]..hi[0]);
    let z = r.random_range(lo[2]..hi[2]);
    match side % 4 {
        0 => Point3::new(a, hi[1], z),
        1 => Point3::new(hi[0], a, z),
        2 => Point3::new(a, lo[1], z),
        _ => Point3::new(lo[0], a, z),
    }
}

/// `n` landmarks on the walls `sides` (see the side numbering above), split evenly in turn.
pub fn walls(n: usize, sides: &[usize], seed: u64) -> Vec<Point3> {
    let mut r = crate::rng(seed);
    if sides.is_empty() {
        return Vec::new();
    }
    (0..n)
        .map(|i| wall_point(sides[i % sides.len()], &mut r))
        .collect()
}

/// `n` landmarks on one wall (north, y = 5 m).
pub fn one_wall(n: usize, seed: u64) -> Vec<Point3> {
    walls(n, &[0], seed)
}

/// `n` landmarks on two adjacent walls (north and east: a corner).
pub fn two_walls(n: usize, seed: u64) -> Vec<Point3> {
    walls(n, &[0, 1], seed)
}

/// `n` landmarks on all four walls.
pub fn four_walls(n: usize, seed: u64) -> Vec<Point3> {
    walls(n, &[0, 1, 2, 3], seed)
}

/// `n` landmarks on the four vertical faces of a square pillar of side `side` (m) centred at
/// `center` (x, y), spanning the box height.
pub fn square(n: usize, center: [f64; 2], side: f64, seed: u64) -> Vec<Point3> {
    let mut r = crate::rng(seed);
    let h = side / 2.0;
    (0..n)
        .map(|i| {
            let a = r.random_range(-h..h);
            let z = r.random_range(PAPER_LANDMARK_MIN[2]..PAPER_LANDMARK_MAX[2]);
            let (x, y) = match i % 4 {
                0 => (a, h),
                1 => (h, a),
                2 => (a, -h),
                _ => (-h, a),
            };
            Point3::new(center[0] + x, center[1] + y, z)
        })
        .collect()
}

/// `n` landmarks in an isotropic Gaussian cluster of standard deviation `sigma` (m) at `center`.
pub fn cluster(n: usize, center: [f64; 3], sigma: f64, seed: u64) -> Vec<Point3> {
    let mut r = crate::rng(seed);
    let normal =
        Normal::new(0.0, sigma.max(0.0)).unwrap_or_else(|_| Normal::new(0.0, 0.0).expect("valid"));
    (0..n)
        .map(|_| {
            Point3::from(Vector3::from(center) + Vector3::from_fn(|_, _| normal.sample(&mut r)))
        })
        .collect()
}

/// The named layouts of the visualisation experiment, with their default parameters:
/// `uniform`, `one_wall`, `two_walls`, `four_walls`, `square` (2 m pillar at the origin) and
/// `cluster` (sigma 0.8 m at (2.5, 2.5, 0)).
pub fn named_layout(name: &str, n: usize, seed: u64) -> Option<Vec<Point3>> {
    Some(match name {
        "uniform" => crate::uniform_box(n, PAPER_LANDMARK_MIN, PAPER_LANDMARK_MAX, seed),
        "one_wall" => one_wall(n, seed),
        "two_walls" => two_walls(n, seed),
        "four_walls" => four_walls(n, seed),
        "square" => square(n, [0.0, 0.0], 2.0, seed),
        "cluster" => cluster(n, [2.5, 2.5, 0.0], 0.8, seed),
        _ => return None,
    })
}

/// The names accepted by [`named_layout`].
pub const LAYOUT_NAMES: [&str; 6] = [
    "uniform",
    "one_wall",
    "two_walls",
    "four_walls",
    "square",
    "cluster",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_lie_on_their_surfaces() {
        assert!(one_wall(50, 1).iter().all(|p| p.y == 5.0));
        let tw = two_walls(50, 1);
        assert!(tw.iter().all(|p| p.y == 5.0 || p.x == 5.0));
        assert_eq!(tw.iter().filter(|p| p.x == 5.0).count(), 25);
        assert!(
            square(40, [0.0, 0.0], 2.0, 2)
                .iter()
                .all(|p| p.x.abs() == 1.0 || p.y.abs() == 1.0)
        );
        let c = cluster(2000, [2.5, 2.5, 0.0], 0.8, 3);
        let mean: Vector3 = c.iter().map(|p| p.coords).sum::<Vector3>() / 2000.0;
        assert!((mean - Vector3::new(2.5, 2.5, 0.0)).norm() < 0.1);
        for name in LAYOUT_NAMES {
            assert_eq!(named_layout(name, 12, 0).unwrap().len(), 12);
        }
        assert!(named_layout("spiral", 1, 0).is_none());
    }
}
