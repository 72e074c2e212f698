//! The voxel ESDF: exact at voxel centres, trilinear gradient consistent with finite
//! differences, memory accounting.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_plan::esdf::{Esdf, grid_dims};
use fif_scene::Scene;
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn room_esdf() -> (Scene, Esdf) {
    let scene = Scene::room(3);
    let esdf = Esdf::from_scene(
        &scene,
        [0.0, 0.0, 0.0],
        [6.0, 5.0, 3.0],
        0.25,
        f64::INFINITY,
    )
    .unwrap();
    (scene, esdf)
}

#[test]
fn voxel_centres_hold_the_analytic_distance() {
    let (scene, esdf) = room_esdf();
    assert_eq!(esdf.dims(), [24, 20, 12]);
    let [nx, ny, nz] = esdf.dims();
    for k in (0..nz).step_by(3) {
        for j in (0..ny).step_by(2) {
            for i in 0..nx {
                let c = esdf.voxel_centre(i, j, k);
                let exact = scene.signed_distance(&c);
                let stored = esdf.voxel(i, j, k).unwrap() as f64;
                assert!((stored - exact).abs() <= 1e-6 * (1.0 + exact.abs()));
                let looked_up = esdf.distance(&c).unwrap();
                assert!(
                    (looked_up - exact).abs() <= 1e-6 * (1.0 + exact.abs()),
                    "{c:?}"
                );
            }
        }
    }
    assert!(esdf.voxel(nx, 0, 0).is_none());
    assert!(esdf.distance(&Vector3::new(-0.1, 1.0, 1.0)).is_none());
    assert!(esdf.distance(&Vector3::new(f64::NAN, 1.0, 1.0)).is_none());
}

#[test]
fn the_truncated_esdf_is_the_exact_one_clamped() {
    let (scene, exact) = room_esdf();
    let t = Esdf::from_scene(&scene, [0.0, 0.0, 0.0], [6.0, 5.0, 3.0], 0.25, 0.6).unwrap();
    let [nx, ny, nz] = exact.dims();
    let mut clamped = 0;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let e = exact.voxel(i, j, k).unwrap();
                let v = t.voxel(i, j, k).unwrap();
                assert!(
                    (v - e.min(0.6)).abs() < 1e-6,
                    "voxel {i} {j} {k}: {v} vs {e}"
                );
                clamped += (e > 0.6) as usize;
            }
        }
    }
    assert!(
        clamped > 100,
        "the room must have voxels beyond the truncation"
    );
    assert!(Esdf::from_scene(&scene, [0.0; 3], [1.0; 3], 0.25, 0.0).is_err());
}

#[test]
fn trilinear_gradient_matches_finite_differences() {
    let (_, esdf) = room_esdf();
    let mut rng = StdRng::seed_from_u64(1);
    let h = 1e-6;
    let mut tested = 0;
    while tested < 300 {
        let p = Vector3::new(
            rng.random_range(0.2..5.8),
            rng.random_range(0.2..4.8),
            rng.random_range(0.2..2.8),
        );
        // Skip points within 2h of a cell boundary (the interpolant's kinks).
        let near_kink = (0..3).any(|k| {
            let u = p[k] / esdf.resolution() - 0.5;
            (u - u.round()).abs() < 1e-4
        });
        if near_kink {
            continue;
        }
        let (_, g) = esdf.distance_gradient(&p).unwrap();
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let fd =
                (esdf.distance(&(p + e)).unwrap() - esdf.distance(&(p - e)).unwrap()) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-5 * (1.0 + fd.abs()),
                "axis {k} at {p:?}: {fd} vs {}",
                g[k]
            );
        }
        tested += 1;
    }
}

#[test]
fn trilinear_values_stay_close_to_the_analytic_distance() {
    let (scene, esdf) = room_esdf();
    let mut rng = StdRng::seed_from_u64(2);
    for _ in 0..500 {
        let p = Vector3::new(
            rng.random_range(0.2..5.8),
            rng.random_range(0.2..4.8),
            rng.random_range(0.2..2.8),
        );
        let d = esdf.distance(&p).unwrap();
        let exact = scene.signed_distance(&p);
        // 1-Lipschitz: within the half diagonal of a voxel.
        assert!(
            (d - exact).abs() <= 0.5 * 3f64.sqrt() * esdf.resolution() + 1e-6,
            "{p:?}"
        );
    }
}

#[test]
fn memory_is_four_bytes_per_voxel_and_bad_boxes_are_errors() {
    let (_, esdf) = room_esdf();
    let [nx, ny, nz] = esdf.dims();
    assert!(
        esdf.memory_bytes() >= 4 * nx * ny * nz && esdf.memory_bytes() < 4 * nx * ny * nz + 256
    );
    assert_eq!(
        Esdf::memory_bytes_for([0.0; 3], [6.0, 5.0, 3.0], 0.25).unwrap(),
        esdf.memory_bytes()
    );
    // The paper's warehouse at 0.1 m: 500 x 300 x 90 voxels.
    assert_eq!(
        grid_dims([0.0; 3], [50.0, 30.0, 9.0], 0.1).unwrap(),
        [500, 300, 90]
    );
    assert!(Esdf::from_fn([0.0; 3], [1.0, 1.0, 0.0], 0.1, |_| 0.0).is_err());
    assert!(Esdf::from_fn([0.0; 3], [1.0; 3], 0.0, |_| 0.0).is_err());
    assert!(Esdf::from_fn([0.0; 3], [1.0; 3], f64::NAN, |_| 0.0).is_err());
}
