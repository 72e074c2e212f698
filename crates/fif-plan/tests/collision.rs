//! The collision potential: its three branches, continuity, and its gradient in a box scene.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fif_plan::collision::{Branch, CollisionPotential};
use fif_scene::geometry::Aabb;
use fif_scene::scene::SceneBuilder;
use nalgebra::Vector3;

#[test]
fn three_branches_with_continuous_value_and_slope() {
    let p = CollisionPotential::default();
    let m = p.margin;
    assert_eq!((p.robot_radius, m), (0.5, 1.5));
    // Penetrating: -d + m / 2.
    assert_eq!(p.branch(-0.4), Branch::Penetrating);
    assert!((p.cost(-0.4) - (0.4 + 0.75)).abs() < 1e-15);
    assert_eq!(p.derivative(-0.4), -1.0);
    // Margin: (d - m)^2 / (2 m).
    assert_eq!(p.branch(0.6), Branch::Margin);
    assert!((p.cost(0.6) - 0.81 / 3.0).abs() < 1e-15);
    assert!((p.derivative(0.6) - (0.6 - 1.5) / 1.5).abs() < 1e-15);
    // Free.
    assert_eq!(p.branch(1.6), Branch::Free);
    assert_eq!((p.cost(1.6), p.derivative(1.6)), (0.0, 0.0));
    let h = 1e-9;
    for x in [0.0, m] {
        assert!((p.cost(x - h) - p.cost(x + h)).abs() < 1e-8, "value at {x}");
        assert!(
            (p.derivative(x - h) - p.derivative(x + h)).abs() < 1e-8,
            "slope at {x}"
        );
    }
    for x in [-1.0, -0.1, 0.3, 1.2, 2.0] {
        let fd = (p.cost(x + 1e-6) - p.cost(x - 1e-6)) / 2e-6;
        assert!((fd - p.derivative(x)).abs() < 1e-6, "{x}");
    }
    assert!(CollisionPotential::new(-0.1, 1.0).is_err());
    assert!(CollisionPotential::new(0.5, 0.0).is_err());
}

#[test]
fn potential_in_a_scene_uses_the_clearance_and_matches_finite_differences() {
    let mut b = SceneBuilder::new();
    b.add_textured_box(Aabb::new([0.0, 0.0, 0.0], [1.0, 2.0, 3.0]), 1, false);
    b.add_textured_box(Aabb::new([4.0, -1.0, 0.0], [5.0, 1.0, 1.0]), 2, false);
    let scene = b.build();
    let p = CollisionPotential::default();
    // At sdf = r the clearance is 0: cost m / 2.
    let (c, _) = p.at(&scene, &Vector3::new(1.5, 1.0, 1.5));
    assert!((c - 0.75).abs() < 1e-12, "{c}");
    let points = [
        (Vector3::new(1.2, 0.7, 1.1), Branch::Penetrating),
        (Vector3::new(0.6, 1.3, 2.2), Branch::Penetrating), // inside the box
        (Vector3::new(1.9, 1.1, 1.4), Branch::Margin),
        (Vector3::new(4.3, 1.8, 1.6), Branch::Margin),
        (Vector3::new(2.8, 4.9, 1.0), Branch::Free),
    ];
    for (x, want) in points {
        let d = scene.signed_distance(&x) - p.robot_radius;
        assert_eq!(p.branch(d), want, "{x:?}");
        let (_, g) = p.at(&scene, &x);
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = 1e-6;
            let fd = (p.at(&scene, &(x + e)).0 - p.at(&scene, &(x - e)).0) / 2e-6;
            assert!((fd - g[j]).abs() < 1e-6, "{x:?} axis {j}: {fd} vs {}", g[j]);
        }
        if want == Branch::Free {
            assert_eq!(g, Vector3::zeros());
        } else {
            assert!(g.norm() > 1e-3);
        }
    }
}
