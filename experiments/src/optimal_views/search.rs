//! The optimal-view search. Finer than the paper's 10-degree latitude/longitude grid, whose step
//! floors the error: golden-spiral axes (2000: about 4.5 deg apart), then rounds of a 5 x 5 grid
//! in the tangent plane around the best axis, the step starting at half the spiral spacing and
//! halving each round (4 rounds: about 0.15 deg). The camera has no roll (x axis horizontal).

use fif_core::{InformationMap, Metric, Pose, Vector3};

/// The camera at `t` looking along `z` (no roll).
pub fn pose_for(t: Vector3, z: &Vector3) -> Pose {
    Pose::new(fif_sim::rotation_for_axis(z), t)
}

/// The axis maximising `metric` of `map` at `t` and the maximum (coarse spiral, then local
/// refinement).
pub fn best_axis(
    map: &dyn InformationMap,
    t: Vector3,
    metric: Metric,
    coarse: &[Vector3],
    rounds: usize,
) -> (Vector3, f64) {
    let value = |z: &Vector3| {
        metric
            .eval(map, &pose_for(t, z))
            .unwrap_or(f64::NEG_INFINITY)
    };
    let mut best = (coarse[0], f64::NEG_INFINITY);
    for z in coarse {
        let v = value(z);
        if v > best.1 {
            best = (*z, v);
        }
    }
    let mut step = (4.0 * std::f64::consts::PI / coarse.len() as f64).sqrt() / 2.0;
    for _ in 0..rounds {
        let c = best.0;
        let e1 = {
            let a = if c.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            c.cross(&a).normalize()
        };
        let e2 = c.cross(&e1);
        for i in -2..=2 {
            for j in -2..=2 {
                if i == 0 && j == 0 {
                    continue;
                }
                let z = (c + e1 * (i as f64 * step) + e2 * (j as f64 * step)).normalize();
                let v = value(&z);
                if v > best.1 {
                    best = (z, v);
                }
            }
        }
        step /= 2.0;
    }
    best
}

/// The angle between two unit vectors (deg).
pub fn angle_deg(a: &Vector3, b: &Vector3) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}
