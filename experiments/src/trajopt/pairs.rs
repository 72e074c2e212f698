//! Seeded random start/goal pairs in the free space of a warehouse: both ends at least the
//! clearance from every obstacle, inside the field region, at a straight-line distance in the
//! configured range, each end facing the other.

use fif_scene::Scene;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};

use super::config::{RandomPairs, StartGoal};

/// The pairs `random-0`, `random-1`, ... of `cfg` in `scene`, inside `[lo, hi]` (x, y); fewer
/// than asked only when 10,000 tries per pair find no free pair.
pub fn random_pairs(
    scene: &Scene,
    cfg: &RandomPairs,
    lo: [f64; 2],
    hi: [f64; 2],
) -> Vec<StartGoal> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(cfg.seed);
    let mut out = Vec::with_capacity(cfg.count);
    let free = |p: &Vector3<f64>| scene.signed_distance(p) >= cfg.clearance_m;
    let mut tries = 0usize;
    while out.len() < cfg.count && tries < 10_000 * cfg.count.max(1) {
        tries += 1;
        let a = Vector3::new(
            rng.random_range(lo[0]..hi[0]),
            rng.random_range(lo[1]..hi[1]),
            rng.random_range(cfg.z[0]..=cfg.z[1]),
        );
        let length = rng.random_range(cfg.length_m[0]..=cfg.length_m[1]);
        let heading = rng.random_range(0.0..std::f64::consts::TAU);
        let b = Vector3::new(
            a.x + length * heading.cos(),
            a.y + length * heading.sin(),
            rng.random_range(cfg.z[0]..=cfg.z[1]),
        );
        let inside = b.x >= lo[0] && b.x <= hi[0] && b.y >= lo[1] && b.y <= hi[1];
        if !(inside && free(&a) && free(&b)) {
            continue;
        }
        let yaw = heading.to_degrees();
        out.push(StartGoal {
            name: format!("random-{}", out.len()),
            start: [a.x, a.y, a.z, yaw],
            goal: [b.x, b.y, b.z, yaw],
            via: Vec::new(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_free_in_range_and_reproducible() {
        let scene = Scene::warehouse_with(0, fif_scene::Condition::PaperLike);
        let cfg = RandomPairs {
            count: 8,
            seed: 3,
            length_m: [12.0, 16.0],
            z: [2.5, 4.0],
            clearance_m: 1.5,
        };
        let p = random_pairs(&scene, &cfg, [2.0, 2.0], [48.0, 28.0]);
        assert_eq!(p.len(), 8);
        assert_eq!(p, random_pairs(&scene, &cfg, [2.0, 2.0], [48.0, 28.0]));
        for sg in &p {
            let a = Vector3::new(sg.start[0], sg.start[1], sg.start[2]);
            let b = Vector3::new(sg.goal[0], sg.goal[1], sg.goal[2]);
            let d = ((a - b).xy()).norm();
            assert!((12.0 - 1e-9..=16.0 + 1e-9).contains(&d), "{d}");
            assert!(scene.signed_distance(&a) >= 1.5 && scene.signed_distance(&b) >= 1.5);
            assert!((2.5..=4.0).contains(&sg.start[2]) && (2.5..=4.0).contains(&sg.goal[2]));
        }
        let other = RandomPairs { seed: 4, ..cfg };
        assert_ne!(p, random_pairs(&scene, &other, [2.0, 2.0], [48.0, 28.0]));
    }
}
