//! The paper-like warehouse condition and its survey: the dense condition is today's scene,
//! the paper-like one is seeded, admits the paper's 2 m robot radius in its aisles, keeps its
//! texture on the cargo, and the survey flies collision-free, looking along its motion.
#![allow(clippy::unwrap_used)]

use fif_scene::{
    Condition, PaperLikeParams, Scene, SurfaceId, SurveyConfig, TextureKind, Vec3, survey,
};

fn same_scene(a: &Scene, b: &Scene) -> bool {
    a.boxes() == b.boxes()
        && (0..a.boxes().len() * 6)
            .all(|i| a.texture(SurfaceId(i as u32)) == b.texture(SurfaceId(i as u32)))
}

#[test]
fn conditions_are_named_and_dense_is_todays_warehouse() {
    for c in Condition::ALL {
        assert_eq!(Condition::parse(c.name()), Some(c));
    }
    assert_eq!(Condition::parse("paper-like"), Some(Condition::PaperLike));
    assert_eq!(Condition::parse("sparse"), None);
    assert!(same_scene(
        &Scene::warehouse_with(3, Condition::Dense),
        &Scene::warehouse(3)
    ));
    assert!(same_scene(
        &Scene::warehouse_with(3, Condition::PaperLike),
        &Scene::warehouse_paper_like(3, &PaperLikeParams::default())
    ));
}

#[test]
fn paper_like_is_seeded() {
    let p = PaperLikeParams::default();
    let a = Scene::warehouse_paper_like(0, &p);
    assert!(same_scene(&a, &Scene::warehouse_paper_like(0, &p)));
    assert!(!same_scene(&a, &Scene::warehouse_paper_like(1, &p)));
    assert_eq!(
        a.interior().unwrap(),
        Scene::warehouse(0).interior().unwrap()
    );
}

#[test]
fn paper_like_aisles_admit_the_papers_2m_robot_radius() {
    let p = PaperLikeParams::default();
    assert!(p.max_aisle_radius() >= 2.5, "{}", p.max_aisle_radius());
    for seed in 0..3 {
        let s = Scene::warehouse_paper_like(seed, &p);
        // Along every lane, between the end passages, at 2.5 m: 2 m of clearance or more.
        for &y in &p.lanes() {
            let mut x = 2.5;
            while x <= 47.5 {
                let d = s.signed_distance(&Vec3::new(x, y, 2.5));
                // Pallets (at most 0.15 + 3 * 0.6 m high) stand in the open area's lanes.
                if y < 19.0 {
                    assert!(d >= 2.0, "seed {seed}: clearance {d} at ({x}, {y}, 2.5)");
                }
                x += 0.5;
            }
        }
        // The cross aisle and both end passages join all lanes with 2 m of clearance.
        for x in [0.5 * (p.cross_aisle[0] + p.cross_aisle[1]), 3.0, 47.0] {
            let mut y = 2.5;
            // Up to the open area (whose pallets are obstacles of their own).
            while y <= 18.5 {
                let d = s.signed_distance(&Vec3::new(x, y, 2.5));
                assert!(d >= 2.0, "seed {seed}: clearance {d} at ({x}, {y}, 2.5)");
                y += 0.25;
            }
        }
        // But the shelving itself is solid geometry.
        let y_mid_row = p.shelf_rows[0] + 0.5 * p.shelf_depth;
        let blocked = (0..60)
            .map(|i| 6.5 + 0.25 * i as f64)
            .filter(|&x| s.signed_distance(&Vec3::new(x, y_mid_row, 2.5)) < 0.6)
            .count();
        assert!(blocked > 50, "{blocked}");
    }
}

#[test]
fn paper_like_texture_sits_on_cargo_not_on_the_big_surfaces() {
    let s = Scene::warehouse_paper_like(0, &PaperLikeParams::default());
    let mut area_poor = 0.0;
    let mut area_all = 0.0;
    let (mut cargo, mut printed) = (0, 0);
    for (i, b) in s.boxes().iter().enumerate() {
        let e = [
            b.max[0] - b.min[0],
            b.max[1] - b.min[1],
            b.max[2] - b.min[2],
        ];
        for f in 0..6 {
            let axis = f / 2;
            let area = e[(axis + 1) % 3] * e[(axis + 2) % 3];
            let t = s.texture(SurfaceId((i * 6 + f) as u32));
            area_all += area;
            if t.is_feature_poor() {
                area_poor += area;
            }
            match t.kind {
                TextureKind::Cargo => cargo += 1,
                TextureKind::Rich => printed += 1,
                _ => {}
            }
        }
    }
    // Floor, ceiling, most walls and the racks are feature-poor: most of the surface area.
    assert!(area_poor / area_all > 0.75, "{}", area_poor / area_all);
    assert!(
        // Cargo of both kinds: labelled cardboard / shrink-wrap and printed boxes.
        cargo > 100 && printed > 600,
        "{cargo} {printed}"
    );
}

#[test]
fn the_survey_flies_collision_free_and_looks_along_its_motion() {
    let p = PaperLikeParams::default();
    let s = Scene::warehouse_paper_like(0, &p);
    let cfg = SurveyConfig::paper_like();
    let views = survey(&s, &cfg);
    assert!((200..=600).contains(&views.len()), "{} views", views.len());
    assert_eq!(views, survey(&s, &cfg), "deterministic");
    let other = survey(
        &s,
        &SurveyConfig {
            seed: 1,
            ..cfg.clone()
        },
    );
    assert_ne!(views, other);
    for v in &views {
        let c = v.pose.translation;
        assert!(s.signed_distance(&c) >= cfg.min_clearance);
        let a = v.pose.optical_axis();
        let h = Vec3::new(a.x, a.y, 0.0).normalize();
        let off = h.dot(&v.direction).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(
            off <= cfg.yaw_wobble_deg + 1e-9,
            "{off} deg off the motion at {c:?}"
        );
        // Nearly level, slightly down.
        assert!(a.z < 0.0 && a.z > -0.25, "{a:?}");
    }
    // Every lane is flown in both directions.
    for &y in &cfg.lanes {
        for sgn in [1.0, -1.0] {
            let n = views
                .iter()
                .filter(|v| (v.pose.translation.y - y).abs() < 0.5 && v.direction.x * sgn > 0.9)
                .count();
            assert!(n >= 20, "lane {y} direction {sgn}: {n} views");
        }
    }
}

fn luminance(c: [f32; 3]) -> f64 {
    (0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]) as f64
}

#[test]
fn concrete_is_faint_and_cargo_carries_sharp_labels() {
    use fif_scene::Texture;
    // Concrete at contrast 0.1: a 2 x 2 m patch at 1 cm (off the joints) varies by a few %.
    let c = Texture::concrete(1, [0.5; 3], 0.1);
    let l: Vec<f64> = (0..200 * 200)
        .map(|i| luminance(c.albedo(0.1 + (i % 200) as f64 * 0.01, 0.1 + (i / 200) as f64 * 0.01)))
        .collect();
    let m = l.iter().sum::<f64>() / l.len() as f64;
    let sd = (l.iter().map(|x| (x - m).powi(2)).sum::<f64>() / l.len() as f64).sqrt();
    assert!((m - 0.5).abs() < 0.03 && sd / m < 0.05, "mean {m} sd {sd}");
    // Cargo with a label in every cell: label paper and ink both occur; without labels the
    // cardboard varies by about its contrast only.
    let labelled = Texture::cargo(2, 0.18, 1.0);
    let bare = Texture::cargo(2, 0.18, 0.0);
    let sample = |t: &Texture| -> Vec<f64> {
        (0..140 * 140)
            .map(|i| luminance(t.albedo((i % 140) as f64 * 0.005, (i / 140) as f64 * 0.005)))
            .collect()
    };
    let a = sample(&labelled);
    assert!(a.iter().any(|&x| x > 0.85) && a.iter().any(|&x| x < 0.12));
    let b = sample(&bare);
    let (lo, hi) = b.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
        (lo.min(x), hi.max(x))
    });
    assert!(hi / lo < 1.6, "bare cardboard {lo}..{hi}");
    assert_eq!(
        labelled.albedo(0.3, 0.2),
        Texture::cargo(2, 0.18, 1.0).albedo(0.3, 0.2)
    );
}
