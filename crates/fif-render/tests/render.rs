//! Integration tests for fif-render.
#![allow(clippy::unwrap_used)]

use fif_render::{
    Image, PinholeCamera, Pose, RenderOptions, depth_to_mm, look_at, render, write_depth_png,
    write_png,
};
use fif_scene::{Aabb, Scene, SceneBuilder, Vec3};

/// Wall (front face at x = 5) plus a small box left of the view axis (front face at x = 3)
/// and one above it (front face at x = 4). Camera at the origin looks along +x, z up.
fn wall_scene() -> (Scene, Pose) {
    let mut b = SceneBuilder::new();
    b.add_textured_box(Aabb::new([5.0, -50.0, -50.0], [6.0, 50.0, 50.0]), 1, false);
    b.add_textured_box(Aabb::new([3.0, 0.5, -0.5], [3.2, 1.5, 0.5]), 2, false);
    b.add_textured_box(Aabb::new([4.0, -0.5, 1.0], [4.2, 0.5, 2.0]), 3, false);
    let pose = look_at(Vec3::zeros(), Vec3::new(1.0, 0.0, 0.0), Vec3::z());
    (b.build(), pose)
}

#[test]
fn depth_equals_perpendicular_distance() {
    let (scene, pose) = wall_scene();
    let cam = PinholeCamera::default();
    let img = render(&scene, &cam, &pose, &RenderOptions::default()).unwrap();
    assert_eq!(img.rgb.len(), 640 * 480 * 3);
    assert_eq!(img.depth.len(), 640 * 480);
    // Centre pixel and far corners see the wall: depth along z is the perpendicular distance.
    for (u, v) in [(320, 240), (319, 239), (0, 0), (639, 479), (600, 240)] {
        assert_eq!(img.depth_at(u, v), 5.0, "pixel ({u},{v})");
    }
}

#[test]
fn camera_convention_x_right_y_down() {
    let (scene, pose) = wall_scene();
    let cam = PinholeCamera::default();
    let img = render(&scene, &cam, &pose, &RenderOptions::default()).unwrap();
    // World +y is camera -x (left): the box at y in [0.5, 1.5] appears left of centre.
    let left = (320.0 * (-1.0 / 3.0) + 320.0) as u32; // projection of (3, 1, 0)
    assert!((img.depth_at(left, 240) - 3.0).abs() < 1e-6);
    assert_eq!(img.depth_at(640 - left, 240), 5.0);
    // Back-project the left pixel: negative camera x, and it maps to the box's front face.
    let d = img.depth_at(left, 240) as f64;
    let p_c = Vec3::new(
        (left as f64 + 0.5 - cam.cx) / cam.fx,
        (240.5 - cam.cy) / cam.fy,
        1.0,
    ) * d;
    assert!(p_c.x < 0.0);
    let p_w = pose.rotation * p_c + pose.translation;
    assert!((p_w.x - 3.0).abs() < 1e-6 && p_w.y > 0.5 && p_w.y < 1.5);
    // World +z is camera -y (up): the box at z in [1, 2] appears above centre (smaller v).
    let up = (320.0 * (-1.5 / 4.0) + 240.0) as u32; // projection of (4, 0, 1.5)
    assert!((img.depth_at(320, up) - 4.0).abs() < 1e-6);
    assert_eq!(img.depth_at(320, 480 - up), 5.0);
    // Projection is consistent with the pose.
    let q = pose.rotation.inverse() * (Vec3::new(3.0, 1.0, 0.0) - pose.translation);
    let (pu, pv) = (cam.fx * q.x / q.z + cam.cx, cam.fy * q.y / q.z + cam.cy);
    assert!((pu - 320.0 * (-1.0 / 3.0) - 320.0).abs() < 1e-9 && (pv - 240.0).abs() < 1e-9);
}

#[test]
fn no_hit_is_infinite_depth() {
    let (scene, _) = wall_scene();
    let pose = look_at(Vec3::zeros(), Vec3::new(-1.0, 0.0, 0.0), Vec3::z());
    let cam = PinholeCamera {
        width: 32.0,
        height: 24.0,
        cx: 16.0,
        cy: 12.0,
        fx: 16.0,
        fy: 16.0,
    };
    let img = render(&scene, &cam, &pose, &RenderOptions::default()).unwrap();
    assert!(img.depth.iter().all(|d| d.is_infinite()));
    assert!(img.rgb.iter().all(|&c| c == 0));
}

#[test]
fn rendering_is_deterministic_and_supersampling_works() {
    let scene = Scene::room(11);
    let pose = look_at(
        Vec3::new(0.5, 0.5, 1.6),
        Vec3::new(5.0, 4.0, 0.8),
        Vec3::z(),
    );
    let cam = PinholeCamera {
        width: 160.0,
        height: 120.0,
        cx: 80.0,
        cy: 60.0,
        fx: 80.0,
        fy: 80.0,
    };
    let opts = RenderOptions::default();
    let a = render(&scene, &cam, &pose, &opts).unwrap();
    let b = render(&scene, &cam, &pose, &opts).unwrap();
    assert_eq!(a, b);
    assert!(
        a.depth.iter().all(|d| d.is_finite()),
        "closed room: every ray hits"
    );
    let ss = RenderOptions {
        supersample: 3,
        ..opts
    };
    let c = render(&scene, &cam, &pose, &ss).unwrap();
    assert_eq!(c, render(&scene, &cam, &pose, &ss).unwrap());
    assert_eq!(c.depth, a.depth);
    assert_ne!(c.rgb, a.rgb);
    // Textured image has real contrast.
    let (lo, hi) = a
        .rgb
        .iter()
        .fold((255u8, 0u8), |(l, h), &x| (l.min(x), h.max(x)));
    assert!(hi - lo > 100);
}

fn tmp_path(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("fif-render-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn png_round_trip() {
    let scene = Scene::room(2);
    let pose = look_at(
        Vec3::new(3.0, 2.5, 1.5),
        Vec3::new(6.0, 2.5, 1.0),
        Vec3::z(),
    );
    let cam = PinholeCamera {
        width: 64.0,
        height: 48.0,
        cx: 32.0,
        cy: 24.0,
        fx: 32.0,
        fy: 32.0,
    };
    let mut img: Image = render(&scene, &cam, &pose, &RenderOptions::default()).unwrap();
    img.depth[0] = f32::INFINITY;
    let p = tmp_path("rgb.png");
    write_png(&p, &img).unwrap();
    let back = image::open(&p).unwrap().to_rgb8();
    assert_eq!(back.dimensions(), (64, 48));
    assert_eq!(back.get_pixel(10, 20).0, img.pixel(10, 20));
    assert_eq!(back.as_raw(), &img.rgb);

    let pd = tmp_path("depth.png");
    write_depth_png(&pd, &img, 10.0).unwrap();
    let dback = image::open(&pd).unwrap();
    assert!(matches!(dback.color(), image::ColorType::L16));
    let dback = dback.to_luma16();
    assert_eq!(dback.dimensions(), (64, 48));
    assert_eq!(dback.get_pixel(0, 0).0[0], 0);
    assert_eq!(
        dback.get_pixel(32, 24).0[0],
        depth_to_mm(img.depth_at(32, 24), 10.0)
    );
    assert!(dback.get_pixel(32, 24).0[0] > 0);
    // No temporary files are left behind.
    let left: Vec<_> = std::fs::read_dir(p.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    std::fs::remove_dir_all(p.parent().unwrap()).unwrap();
}

#[test]
fn warehouse_render_timing() {
    let scene = Scene::warehouse(7);
    let pose = look_at(
        Vec3::new(2.0, 2.0, 1.6),
        Vec3::new(30.0, 12.0, 2.0),
        Vec3::z(),
    );
    let cam = PinholeCamera::default();
    let opts = RenderOptions::default();
    let _ = render(&scene, &cam, &pose, &opts).unwrap(); // warm-up (thread pool)
    let t = std::time::Instant::now();
    let img = render(&scene, &cam, &pose, &opts).unwrap();
    let dt = t.elapsed();
    eprintln!(
        "warehouse 640x480 render: {:.1} ms ({} boxes, {} threads)",
        dt.as_secs_f64() * 1e3,
        scene.boxes().len(),
        rayon::current_num_threads()
    );
    assert!(img.depth.iter().all(|d| d.is_finite()));
}

/// The `dense` warehouse renders exactly as before the paper-like condition was added: FNV-1a
/// of the RGB and depth bytes of three views of `Scene::warehouse(0)` (160x120), computed before
/// that change.
#[test]
fn dense_warehouse_render_is_pinned() {
    let scene = Scene::warehouse(0);
    let cam = PinholeCamera {
        fx: 80.0,
        fy: 80.0,
        cx: 80.0,
        cy: 60.0,
        width: 160.0,
        height: 120.0,
    };
    let views = [
        (Vec3::new(2.0, 2.0, 2.0), Vec3::new(30.0, 2.0, 1.5)),
        (Vec3::new(20.0, 6.5, 2.0), Vec3::new(20.0, 4.0, 2.5)),
        (Vec3::new(25.0, 25.0, 2.0), Vec3::new(40.0, 20.0, 0.5)),
    ];
    let mut got = Vec::new();
    for (eye, target) in views {
        let img = render(
            &scene,
            &cam,
            &look_at(eye, target, Vec3::z()),
            &RenderOptions::default(),
        )
        .unwrap();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in img
            .rgb
            .iter()
            .copied()
            .chain(img.depth.iter().flat_map(|d| d.to_le_bytes()))
        {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        got.push(h);
    }
    eprintln!("{got:#018x?}");
    assert_eq!(
        got,
        [
            3_595_583_565_012_192_802,
            11_157_819_547_118_282_659,
            11_401_103_565_380_165_902
        ]
    );
}

/// Local contrast of a rendered view: the RMS (0-255 grey levels) of luminance minus the mean
/// of its 5x5 neighbourhood, i.e. the detail a feature detector sees (smooth shading
/// gradients across a plain wall do not count).
fn local_contrast(img: &fif_render::Image) -> f64 {
    let (w, h) = (img.width as usize, img.height as usize);
    let l: Vec<f64> = img
        .rgb
        .chunks(3)
        .map(|c| 0.3 * c[0] as f64 + 0.59 * c[1] as f64 + 0.11 * c[2] as f64)
        .collect();
    let (mut sum, mut n) = (0.0, 0usize);
    for y in 2..h - 2 {
        for x in 2..w - 2 {
            let mut m = 0.0;
            for dy in 0..5 {
                for dx in 0..5 {
                    m += l[(y + dy - 2) * w + x + dx - 2];
                }
            }
            let d = l[y * w + x] - m / 25.0;
            sum += d * d;
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

/// In the paper-like warehouse the big surfaces really are plain: a view filled by the plain
/// x = 50 end wall, and one filled by the concrete floor, have a local contrast of a fraction of
/// a grey level and about 2 levels (measured 0.16 and 1.9), while the dense floor is
/// high-contrast noise (16.5); a view of the shelves' cargo
/// keeps texture.
#[test]
fn paper_like_plain_surfaces_render_low_contrast() {
    use fif_scene::Condition;
    let cam = PinholeCamera {
        fx: 160.0,
        fy: 160.0,
        cx: 160.0,
        cy: 120.0,
        width: 320.0,
        height: 240.0,
    };
    let opts = RenderOptions::default();
    let wall = look_at(
        Vec3::new(47.0, 24.0, 4.0),
        Vec3::new(50.0, 24.0, 4.0),
        Vec3::z(),
    );
    let floor = look_at(
        Vec3::new(30.0, 24.0, 1.5),
        Vec3::new(30.5, 24.2, 0.0),
        Vec3::z(),
    );
    let shelf = look_at(
        Vec3::new(15.0, 9.0, 1.5),
        Vec3::new(15.0, 11.5, 1.5),
        Vec3::z(),
    );
    let contrast_of = |c: Condition, pose: &fif_render::Pose| {
        let s = Scene::warehouse_with(0, c);
        let img = render(&s, &cam, pose, &opts).unwrap();
        assert!(img.depth.iter().all(|d| d.is_finite()));
        local_contrast(&img)
    };
    let (pw, pf, ps) = (
        contrast_of(Condition::PaperLike, &wall),
        contrast_of(Condition::PaperLike, &floor),
        contrast_of(Condition::PaperLike, &shelf),
    );
    let (dw, df) = (
        contrast_of(Condition::Dense, &wall),
        contrast_of(Condition::Dense, &floor),
    );
    eprintln!(
        "local contrast: paper-like wall {pw:.2} floor {pf:.2} shelf {ps:.2}; dense wall {dw:.2} floor {df:.2}"
    );
    assert!(pw < 0.5, "plain wall local contrast {pw}");
    assert!(pf < 3.0, "concrete floor local contrast {pf}");
    assert!(
        df > 10.0 && ps > 8.0,
        "dense floor {df}, paper-like shelf {ps}"
    );
    // The dense x = 50 wall is plain there too (the only plain wall of the dense warehouse).
    assert!(dw < 0.5, "dense end wall local contrast {dw}");
}
