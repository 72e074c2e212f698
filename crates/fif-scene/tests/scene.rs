//! Integration tests for fif-scene.
#![allow(clippy::unwrap_used)]

use fif_scene::{Aabb, Scene, SceneBuilder, SurfaceId, Texture, TextureKind, Vec3};

fn unit_box_scene() -> Scene {
    let mut b = SceneBuilder::new();
    b.add_textured_box(Aabb::new([1.0, -1.0, -1.0], [3.0, 1.0, 1.0]), 7, false);
    b.add_textured_box(Aabb::new([10.0, 5.0, 5.0], [11.0, 6.0, 6.0]), 8, false);
    b.build()
}

#[test]
fn ray_hits_box_at_known_distance_and_normal() {
    let s = unit_box_scene();
    let h = s
        .cast_ray(
            &Vec3::zeros(),
            &Vec3::new(1.0, 0.0, 0.0),
            0.0,
            f64::INFINITY,
        )
        .unwrap();
    assert!((h.t - 1.0).abs() < 1e-12);
    assert_eq!(h.normal, Vec3::new(-1.0, 0.0, 0.0));
    assert_eq!(h.surface, SurfaceId::new(0, 0, false));
    assert!((h.u - 1.0).abs() < 1e-12 && (h.v - 1.0).abs() < 1e-12);
    // Oblique ray from above hits the top face (+z) at a known point.
    let o = Vec3::new(2.0, 0.0, 3.0);
    let d = Vec3::new(0.25, 0.0, -1.0);
    let h = s.cast_ray(&o, &d, 0.0, f64::INFINITY).unwrap();
    assert!((h.t - 2.0).abs() < 1e-12);
    assert_eq!(h.normal, Vec3::new(0.0, 0.0, 1.0));
    assert!((h.point - Vec3::new(2.5, 0.0, 1.0)).norm() < 1e-12);
    assert_eq!(h.surface.box_index(), 0);
    // Unnormalised direction: t scales inversely.
    let h = s
        .cast_ray(
            &Vec3::zeros(),
            &Vec3::new(2.0, 0.0, 0.0),
            0.0,
            f64::INFINITY,
        )
        .unwrap();
    assert!((h.t - 0.5).abs() < 1e-12);
}

#[test]
fn ray_missing_everything_returns_none() {
    let s = unit_box_scene();
    assert!(
        s.cast_ray(
            &Vec3::zeros(),
            &Vec3::new(-1.0, 0.0, 0.0),
            0.0,
            f64::INFINITY
        )
        .is_none()
    );
    assert!(
        s.cast_ray(
            &Vec3::zeros(),
            &Vec3::new(0.0, 1.0, 0.0),
            0.0,
            f64::INFINITY
        )
        .is_none()
    );
    // Beyond t_max.
    assert!(
        s.cast_ray(&Vec3::zeros(), &Vec3::new(1.0, 0.0, 0.0), 0.0, 0.9)
            .is_none()
    );
    assert!(
        SceneBuilder::new()
            .build()
            .cast_ray(&Vec3::zeros(), &Vec3::x(), 0.0, 1.0)
            .is_none()
    );
}

#[test]
fn room_rays_from_inside_hit_walls() {
    let s = Scene::room(3);
    let o = Vec3::new(3.0, 2.5, 2.9);
    let h = s
        .cast_ray(&o, &Vec3::new(0.0, 0.0, 1.0), 0.0, f64::INFINITY)
        .unwrap();
    assert!((h.t - 0.1).abs() < 1e-9);
    assert_eq!(h.normal, Vec3::new(0.0, 0.0, -1.0));
    // Upward ray near the ceiling sees the ceiling, and BVH agrees with brute force elsewhere.
    for k in 0..200 {
        let a = k as f64 * 0.37;
        let d = Vec3::new(a.cos(), a.sin(), (a * 0.3).sin() - 0.2);
        let h = s.cast_ray(&o, &d, 0.0, f64::INFINITY).unwrap();
        let inv = d.map(|x| 1.0 / x);
        let brute = s
            .boxes()
            .iter()
            .filter_map(|b| b.ray_entry(&o, &d, &inv, 0.0, f64::INFINITY))
            .map(|e| e.t)
            .fold(f64::INFINITY, f64::min);
        assert!((h.t - brute).abs() < 1e-12);
    }
}

#[test]
fn signed_distance_known_points() {
    let b = Aabb::new([0.0, 0.0, 0.0], [2.0, 4.0, 6.0]);
    // Inside: distance to nearest face, negative.
    assert!((b.signed_distance(&Vec3::new(1.0, 2.0, 3.0)) + 1.0).abs() < 1e-12);
    assert!((b.signed_distance(&Vec3::new(0.5, 2.0, 3.0)) + 0.5).abs() < 1e-12);
    // Outside a face.
    assert!((b.signed_distance(&Vec3::new(1.0, 2.0, 7.5)) - 1.5).abs() < 1e-12);
    // Outside an edge.
    assert!((b.signed_distance(&Vec3::new(3.0, 5.0, 3.0)) - 2f64.sqrt()).abs() < 1e-12);
    // Outside a corner.
    assert!((b.signed_distance(&Vec3::new(-1.0, -2.0, -2.0)) - 3.0).abs() < 1e-12);
    // On the surface.
    assert!(b.signed_distance(&Vec3::new(2.0, 1.0, 1.0)).abs() < 1e-12);
    // Scene SDF = min over boxes; positive in the free room interior.
    let s = Scene::room(1);
    let d = s.signed_distance(&Vec3::new(3.0, 2.5, 2.5));
    assert!(d > 0.0 && d <= 0.5 + 1e-12);
    assert!(s.signed_distance(&Vec3::new(3.0, 2.5, -0.1)) < 0.0);
}

#[test]
fn analytic_gradient_matches_central_differences() {
    let b = Aabb::new([-1.0, 0.0, 0.5], [2.0, 1.5, 3.0]);
    let s = Scene::room(5);
    let h = 1e-6;
    let pts = [
        Vec3::new(0.3, 0.7, 1.1),   // inside
        Vec3::new(3.0, 0.7, 1.1),   // outside face
        Vec3::new(3.0, 2.5, 1.1),   // outside edge
        Vec3::new(-2.0, -1.0, 4.0), // outside corner
        Vec3::new(1.9, 0.7, 1.2),   // inside, near a face
    ];
    for p in pts {
        let (_, g) = b.signed_distance_gradient(&p);
        for a in 0..3 {
            let mut e = Vec3::zeros();
            e[a] = h;
            let fd = (b.signed_distance(&(p + e)) - b.signed_distance(&(p - e))) / (2.0 * h);
            assert!(
                (fd - g[a]).abs() < 1e-6,
                "p={p:?} axis={a} fd={fd} g={}",
                g[a]
            );
        }
        assert!((g.norm() - 1.0).abs() < 1e-12);
    }
    for k in 0..50 {
        let t = k as f64;
        let p = Vec3::new(
            3.0 + 2.5 * (0.7 * t).sin(),
            2.5 + 2.2 * (1.3 * t).cos(),
            1.5 + 1.3 * (0.4 * t).sin(),
        );
        let (_, g) = s.signed_distance_gradient(&p);
        for a in 0..3 {
            let mut e = Vec3::zeros();
            e[a] = h;
            let fd = (s.signed_distance(&(p + e)) - s.signed_distance(&(p - e))) / (2.0 * h);
            assert!(
                (fd - g[a]).abs() < 1e-5,
                "p={p:?} axis={a} fd={fd} g={}",
                g[a]
            );
        }
    }
}

#[test]
fn warehouse_is_deterministic_with_expected_extent() {
    let a = Scene::warehouse(42);
    let b = Scene::warehouse(42);
    let c = Scene::warehouse(43);
    assert_eq!(a.boxes(), b.boxes());
    assert_ne!(a.boxes(), c.boxes());
    let n = a.boxes().len();
    assert!((100..1500).contains(&n), "box count {n}");
    for i in 0..n * 6 {
        assert_eq!(
            a.texture(SurfaceId(i as u32)),
            b.texture(SurfaceId(i as u32))
        );
    }
    let bb = a.bounds().unwrap();
    assert_eq!(bb.min, [-0.3, -0.3, -0.3]);
    assert_eq!(bb.max, [50.3, 30.3, 9.3]);
    assert_eq!(
        a.interior().unwrap(),
        Aabb::new([0.0; 3], [50.0, 30.0, 9.0])
    );
    // Some plain wall segments exist, and most surfaces are rich.
    let kinds: Vec<_> = (0..n * 6)
        .map(|i| a.texture(SurfaceId(i as u32)).kind)
        .collect();
    let plain = kinds.iter().filter(|k| **k == TextureKind::Plain).count();
    assert!(plain > 0 && plain < n * 6 / 4);
    // All geometry lies inside the shell's bounds, and the open area has free space.
    assert!(a.signed_distance(&Vec3::new(25.0, 25.0, 4.0)) > 1.0);
}

fn luminance_patch(t: &Texture, u0: f64, v0: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(64 * 64);
    for j in 0..64 {
        for i in 0..64 {
            let c = t.albedo(u0 + i as f64 * 0.01, v0 + j as f64 * 0.01);
            out.push((0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]) as f64);
        }
    }
    out
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let mut sab = 0.0;
    let mut saa = 0.0;
    let mut sbb = 0.0;
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

#[test]
fn textures_are_deterministic_dense_and_not_periodic() {
    let t = Texture::rich(1234);
    assert_eq!(t, Texture::rich(1234));
    assert_eq!(t.albedo(0.123, 4.56), t.albedo(0.123, 4.56));
    let p = luminance_patch(&t, 0.3, 0.2);
    // Dense: substantial variance at 1 cm sampling, and neighbouring 1 cm samples differ.
    let mean = p.iter().sum::<f64>() / p.len() as f64;
    let var = p.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / p.len() as f64;
    assert!(var > 1e-3, "variance {var}");
    let diffs = p.windows(2).filter(|w| (w[0] - w[1]).abs() > 1e-3).count();
    assert!(diffs > p.len() / 2, "diffs {diffs}");
    // Not periodic: shifted patches decorrelate (including large power-of-two shifts).
    for (du, dv) in [
        (1.0, 0.0),
        (0.0, 1.0),
        (2.0, 0.0),
        (8.0, 0.0),
        (1024.0, 0.0),
        (0.5, 0.5),
    ] {
        let q = luminance_patch(&t, 0.3 + du, 0.2 + dv);
        let r = correlation(&p, &q);
        assert!(r.abs() < 0.3, "shift ({du},{dv}) corr {r}");
    }
    // Self-correlation sanity check.
    assert!((correlation(&p, &p) - 1.0).abs() < 1e-12);
    // Plain textures are nearly constant.
    let pl = luminance_patch(&Texture::plain(9), 0.0, 0.0);
    let (lo, hi) = pl
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo < 0.03);
    // Different seeds give different textures.
    assert!(correlation(&p, &luminance_patch(&Texture::rich(1235), 0.3, 0.2)).abs() < 0.3);
}

/// FNV-1a over bytes (the pins below).
fn fnv(h: &mut u64, bytes: &[u8]) {
    for &b in bytes {
        *h ^= b as u64;
        *h = h.wrapping_mul(0x0100_0000_01b3);
    }
}

/// A hash of every box and every face texture of a scene, and the albedo of each face at a few
/// surface points.
fn scene_hash(s: &Scene) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for (i, b) in s.boxes().iter().enumerate() {
        for c in b.min.iter().chain(b.max.iter()) {
            fnv(&mut h, &c.to_bits().to_le_bytes());
        }
        for f in 0..6 {
            let t = s.texture(SurfaceId((i * 6 + f) as u32));
            fnv(&mut h, &t.seed.to_le_bytes());
            fnv(&mut h, format!("{:?}", t.kind).as_bytes());
            for c in t.base.iter().chain(&t.accent).chain(&t.accent2) {
                fnv(&mut h, &c.to_bits().to_le_bytes());
            }
            for (u, v) in [(0.013, 0.021), (0.37, 0.11), (1.9, 0.73)] {
                for c in t.albedo(u, v) {
                    fnv(&mut h, &c.to_bits().to_le_bytes());
                }
            }
        }
    }
    h
}

/// The `dense` warehouse (today's `Scene::warehouse`) is pinned bit for bit: boxes, textures
/// and albedo. The hashes were computed before the paper-like condition was added; a change
/// here changes every committed dense-condition result.
#[test]
fn dense_warehouse_is_pinned_bit_for_bit() {
    let got: Vec<u64> = [0u64, 7]
        .iter()
        .map(|&s| scene_hash(&Scene::warehouse(s)))
        .collect();
    eprintln!("{got:#018x?}");
    assert_eq!(got, [0x9208_6368_534d_0ae3, 0x6222_5f6f_a59a_261c]);
}
