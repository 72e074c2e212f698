//! The bridge end to end on the small room: mapping from known poses, landmark accuracy against
//! the true surfaces, bit-for-bit identical remapping, registration of new views with each of
//! the three matchers, a clean failure on a plain wall, and the error rule: views rendered 1 m
//! or 15 deg off their claimed pose, and views of other scenes, fail.
//! Skipped (with the reason printed) only when no venv exists; `.ci/run` makes one.
#![allow(clippy::unwrap_used)]

use std::sync::OnceLock;

use fif_colmap::mapping::heading_pose;
use fif_colmap::{
    Bridge, ColmapError, LandmarkFilter, MappingConfig, Matcher, PythonEnv, Registration,
    RegistrationOptions, Rejection, SfmModel, exploration_poses, localize_views,
    map_from_known_poses, register_images, render_views,
};
use fif_core::{PinholeCamera, Pose, Vector3};
use fif_scene::Scene;

struct Mapped {
    bridge: Bridge,
    model: SfmModel,
    scene: Scene,
}

fn room_config() -> MappingConfig {
    let cfg = MappingConfig::room();
    assert_eq!(
        cfg.threads, 1,
        "the room is mapped with one thread (deterministic)"
    );
    cfg
}

fn map_room(bridge: &Bridge, scene: &Scene, dir: &std::path::Path) -> SfmModel {
    let cfg = room_config();
    let poses = exploration_poses(scene, &cfg).unwrap();
    assert!(poses.len() >= 24, "{} mapping views", poses.len());
    map_from_known_poses(
        bridge,
        scene,
        "room-5",
        &poses,
        &PinholeCamera::default(),
        &cfg,
        dir,
        &|_| {},
    )
    .unwrap()
}

fn mapped() -> Option<&'static Mapped> {
    static CELL: OnceLock<Option<Mapped>> = OnceLock::new();
    CELL.get_or_init(|| {
        let env = match PythonEnv::locate() {
            Ok(env) => env,
            Err(e @ ColmapError::NoVenv { .. }) => {
                eprintln!("skipped: {e}");
                return None;
            }
            Err(e) => panic!("{e}"),
        };
        let bridge = Bridge::open(env, 0, true).unwrap();
        let scene = Scene::room(5);
        let dir = fresh_dir("fif-colmap-room");
        let model = map_room(&bridge, &scene, &dir);
        Some(Mapped {
            bridge,
            model,
            scene,
        })
    })
    .as_ref()
}

/// An empty folder at a fixed place under Cargo's per-target scratch space: emptied before each
/// use, so every run maps afresh and at most one copy (about 45 MB for the model) is ever kept.
/// (Per-process folders in the system temp dir were never removed and piled up.)
fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn mapping_gives_hundreds_of_landmarks_on_the_true_surfaces() {
    let Some(m) = mapped() else { return };
    let n = m.model.landmarks.len();
    assert!(n >= 300, "only {n} landmarks");
    let mut d: Vec<f64> = m
        .model
        .landmarks
        .iter()
        .map(|l| m.scene.signed_distance(&l.position.coords).abs())
        .collect();
    d.sort_by(f64::total_cmp);
    let median = d[d.len() / 2];
    assert!(median < 0.01, "median distance to the surfaces {median} m");
    // View directions point from the landmark towards free space (the cameras).
    let towards_free = m
        .model
        .landmarks
        .iter()
        .filter(|l| {
            m.scene
                .signed_distance(&(l.position.coords + 0.2 * l.view_dir))
                > 0.05
        })
        .count();
    assert!(towards_free as f64 > 0.9 * n as f64);
    let r2 = LandmarkFilter::R2_A20.apply(&m.model.landmarks).len();
    assert!(r2 > 0 && r2 < n, "r2-a20 keeps {r2} of {n}");
}

/// Query poses inside the room that see textured surfaces.
fn good_queries() -> Vec<Pose> {
    vec![
        heading_pose(Vector3::new(2.0, 2.0, 1.5), 0.4, -0.1),
        heading_pose(Vector3::new(3.9, 3.1, 1.2), 2.5, -0.2),
        heading_pose(Vector3::new(2.6, 1.8, 1.6), 4.2, 0.0),
    ]
}

fn options(matcher: Matcher) -> RegistrationOptions {
    RegistrationOptions {
        matcher,
        ..RegistrationOptions::default()
    }
}

/// Renders `render_at` in `scene` and registers the images as if taken at `claimed`.
fn register_rendered(
    bridge: &Bridge,
    model: &SfmModel,
    scene: &Scene,
    render_at: &[Pose],
    claimed: &[Pose],
    opts: &RegistrationOptions,
    name: &str,
) -> Vec<Registration> {
    let dir = fresh_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    let camera = PinholeCamera::default();
    let names = render_views(scene, &camera, render_at, &dir, "q").unwrap();
    let paths: Vec<String> = names
        .iter()
        .map(|n| dir.join(n).display().to_string())
        .collect();
    register_images(bridge, model, &paths, claimed, &camera, opts, &|_, _| {}).unwrap()
}

#[test]
fn new_views_register_within_centimetres_with_every_matcher_and_a_plain_wall_fails() {
    let Some(m) = mapped() else { return };
    let mut queries = good_queries();
    // 0.5 m in front of the plain x = 6 wall, looking at it: nothing to match.
    queries.push(heading_pose(Vector3::new(5.5, 2.5, 1.5), 0.0, 0.0));
    let mut inliers = Vec::new();
    for matcher in Matcher::ALL {
        let opts = options(matcher);
        let dir = fresh_dir(&format!("fif-colmap-room-queries-{}", matcher.name()));
        let regs = localize_views(
            &m.bridge,
            &m.model,
            &m.scene,
            &queries,
            &PinholeCamera::default(),
            &opts,
            &dir,
            &|_, _| {},
        )
        .unwrap();
        let who = matcher.name();
        for (k, r) in regs[..3].iter().enumerate() {
            assert!(r.registered, "{who} view {k}: {r:?}");
            assert_eq!(r.rejected_by, Rejection::None, "{who} view {k}");
            assert!(r.num_inliers >= 100 && r.num_inliers <= r.num_matches);
            assert!((r.inlier_ratio - r.num_inliers as f64 / r.num_matches as f64).abs() < 1e-12);
            assert!(
                r.position_error_m < 0.05,
                "{who} view {k}: {} m",
                r.position_error_m
            );
            assert!(
                r.rotation_error_deg < 1.0,
                "{who} view {k}: {} deg",
                r.rotation_error_deg
            );
            assert!(!r.is_failure(0.5, 10.0));
            assert!(r.seconds > 0.0);
            if matcher == Matcher::Colmap {
                assert!(r.num_model_images > 0 && r.num_model_images <= opts.max_model_images);
                assert!(r.num_inlier_points > 0 && r.num_inlier_points <= r.num_inliers);
            } else {
                assert_eq!(r.num_model_images, 0);
                // One keypoint per point: every inlier is a distinct point.
                assert_eq!(r.num_inlier_points, r.num_inliers);
            }
        }
        let wall = &regs[3];
        assert!(!wall.registered, "{who}: plain wall registered: {wall:?}");
        assert_ne!(wall.rejected_by, Rejection::None);
        assert_eq!(
            wall.rejected_by,
            Rejection::classify(
                wall.estimate.is_some(),
                wall.num_inliers,
                wall.inlier_ratio,
                opts.min_inliers,
                opts.min_inlier_ratio
            )
        );
        assert!(wall.is_failure(0.5, 10.0));
        inliers.push(regs[..3].iter().map(|r| r.num_inliers).collect::<Vec<_>>());
    }
    // Every observation's descriptor finds at least the correspondences of the medoid bank.
    for k in 0..3 {
        assert!(
            inliers[1][k] >= inliers[0][k],
            "view {k}: tracks {} < medoid {} inliers",
            inliers[1][k],
            inliers[0][k]
        );
    }
}

/// The landmark filter restricts registration to the filtered SfM model: a filter that admits
/// every point changes nothing, one that admits none leaves nothing to match, and r1-a30
/// matches no more points than it holds, with every matcher.
#[test]
fn a_landmark_filter_registers_against_the_filtered_model_only() {
    let Some(m) = mapped() else { return };
    let views = &good_queries()[..2];
    let n_r1 = LandmarkFilter::R1_A30.apply(&m.model.landmarks).len();
    let everything = LandmarkFilter {
        max_reprojection_px: f64::MAX,
        min_angle_deg: -1.0,
    };
    let nothing = LandmarkFilter {
        max_reprojection_px: 0.0,
        min_angle_deg: 181.0,
    };
    for matcher in Matcher::ALL {
        let who = matcher.name();
        let with = |f: Option<LandmarkFilter>, name: &str| {
            let opts = RegistrationOptions {
                landmark_filter: f,
                ..options(matcher)
            };
            register_rendered(&m.bridge, &m.model, &m.scene, views, views, &opts, name)
        };
        let full = with(None, &format!("filter-none-{who}"));
        let all = with(Some(everything), &format!("filter-all-{who}"));
        let none = with(Some(nothing), &format!("filter-nothing-{who}"));
        let r1 = with(Some(LandmarkFilter::R1_A30), &format!("filter-r1-{who}"));
        for k in 0..views.len() {
            assert_eq!(all[k].num_matches, full[k].num_matches, "{who} view {k}");
            assert_eq!(all[k].num_inliers, full[k].num_inliers, "{who} view {k}");
            assert_eq!(all[k].estimate, full[k].estimate, "{who} view {k}");
            assert_eq!(none[k].num_matches, 0, "{who} view {k}");
            assert_eq!(none[k].rejected_by, Rejection::NoPose, "{who} view {k}");
            // (Fewer points can pass more ratio tests, so r1-a30 may match more than the full
            // model does; it cannot match more points than it has, one keypoint each.)
            assert!(
                r1[k].num_inlier_points <= n_r1,
                "{who} view {k}: {} inlier points, r1-a30 has {n_r1}",
                r1[k].num_inlier_points
            );
        }
    }
}

#[test]
fn views_rendered_1_m_or_15_deg_off_their_claimed_pose_fail_by_the_error_rule() {
    let Some(m) = mapped() else { return };
    let claimed = good_queries();
    // 1 m sideways (along the camera's x axis), and 15 deg of yaw about the world's z axis.
    let shifted: Vec<Pose> = claimed
        .iter()
        .map(|p| {
            let x = p.rotation.matrix().column(0).into_owned();
            p.with_translation(p.translation + x)
        })
        .collect();
    let turned: Vec<Pose> = claimed
        .iter()
        .map(|p| p.rotated_left(Vector3::new(0.0, 0.0, 15f64.to_radians())))
        .collect();
    for matcher in Matcher::ALL {
        let who = matcher.name();
        for (label, rendered, offset_m, offset_deg) in [
            ("shifted", &shifted, 1.0, 0.0),
            ("turned", &turned, 0.0, 15.0),
        ] {
            let regs = register_rendered(
                &m.bridge,
                &m.model,
                &m.scene,
                rendered,
                &claimed,
                &options(matcher),
                &format!("fif-colmap-room-offset-{who}-{label}"),
            );
            for (k, r) in regs.iter().enumerate() {
                assert!(r.is_failure(0.5, 10.0), "{who} {label} view {k}: {r:?}");
                // It is the error rule that rejects it: the registration itself is accepted
                // and finds where the view was really rendered.
                assert!(r.registered, "{who} {label} view {k}: {r:?}");
                let est = r.estimate.as_ref().unwrap();
                let (dt, dr) = fif_colmap::pose_error(&rendered[k], est);
                assert!(
                    dt < 0.05 && dr < 1.0,
                    "{who} {label} view {k}: {dt} m {dr} deg"
                );
                assert!((r.position_error_m - offset_m).abs() < 0.05, "{r:?}");
                assert!((r.rotation_error_deg - offset_deg).abs() < 1.0, "{r:?}");
            }
        }
    }
}

#[test]
fn views_of_another_scene_fail() {
    let Some(m) = mapped() else { return };
    let claimed = good_queries();
    // Another room (other boxes and textures), and the warehouse, seen from the same poses.
    for (label, scene) in [
        ("room-6", Scene::room(6)),
        ("warehouse", Scene::warehouse(0)),
    ] {
        for matcher in Matcher::ALL {
            let who = matcher.name();
            let regs = register_rendered(
                &m.bridge,
                &m.model,
                &scene,
                &claimed,
                &claimed,
                &options(matcher),
                &format!("fif-colmap-room-foreign-{label}-{who}"),
            );
            for (k, r) in regs.iter().enumerate() {
                assert!(!r.registered, "{who}: a {label} view {k} registered: {r:?}");
                assert!(r.is_failure(0.5, 10.0));
                assert!(r.num_inliers < 30, "{who} {label} {k}: {r:?}");
            }
        }
    }
}

#[test]
fn remapping_gives_the_same_model_bit_for_bit_and_an_old_model_gets_its_tracks() {
    let Some(m) = mapped() else { return };
    let dir = fresh_dir("fif-colmap-room-rerun");
    let again = map_room(&m.bridge, &m.scene, &dir);
    assert_ne!(
        again.dir, m.model.dir,
        "the rerun must not come from the cache"
    );
    assert_eq!(again.key, m.model.key);
    assert_eq!(again.num_verified_pairs, m.model.num_verified_pairs);
    assert_eq!(again.landmarks.len(), m.model.landmarks.len());
    let bits = |model: &SfmModel| -> Vec<u64> {
        model
            .landmarks
            .iter()
            .flat_map(|l| {
                [
                    l.position.x,
                    l.position.y,
                    l.position.z,
                    l.view_dir.x,
                    l.view_dir.y,
                    l.view_dir.z,
                    l.reprojection_error_px,
                    l.max_angle_deg,
                    l.track_length as f64,
                ]
            })
            .map(f64::to_bits)
            .collect()
    };
    assert!(bits(&again) == bits(&m.model), "the landmarks differ");
    for f in ["points3D.bin", "images.bin", "cameras.bin"] {
        let a = std::fs::read(m.model.dir.join("sparse").join(f)).unwrap();
        let b = std::fs::read(dir.join("sparse").join(f)).unwrap();
        assert!(a == b, "sparse/{f} differs");
    }
    // A model cached before `tracks.npz` existed gets it derived from its sparse model and
    // database, and the `tracks` matcher then gives the same result as with the mapped file.
    let views = &good_queries()[..1];
    let opts = options(Matcher::Tracks);
    let with_file = register_rendered(&m.bridge, &m.model, &m.scene, views, views, &opts, "q-file");
    std::fs::remove_file(dir.join("tracks.npz")).unwrap();
    let derived = register_rendered(
        &m.bridge,
        &again,
        &m.scene,
        views,
        views,
        &opts,
        "q-derived",
    );
    assert!(dir.join("tracks.npz").exists());
    assert!(derived[0].registered, "{:?}", derived[0]);
    assert_eq!(derived[0].num_matches, with_file[0].num_matches);
    assert_eq!(derived[0].num_inliers, with_file[0].num_inliers);
    assert_eq!(derived[0].estimate, with_file[0].estimate);
}

#[test]
fn a_missing_venv_is_one_clear_error() {
    let e = PythonEnv::at(std::path::Path::new("/nonexistent/venv")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("/nonexistent/venv") && msg.contains("just setup"),
        "{msg}"
    );
}

#[test]
fn cached_registrations_equal_fresh_ones_and_repeats_are_registered_once() {
    let Some(m) = mapped() else { return };
    let mut queries = good_queries();
    queries.push(queries[0]);
    let opts = options(Matcher::Tracks);
    let camera = PinholeCamera::default();
    let fresh = localize_views(
        &m.bridge,
        &m.model,
        &m.scene,
        &queries,
        &camera,
        &opts,
        &fresh_dir("fif-colmap-room-cache-fresh"),
        &|_, _| {},
    )
    .unwrap();
    let cache = fif_colmap::RegistrationCache::new(fresh_dir("fif-colmap-room-cache"));
    let dir = fresh_dir("fif-colmap-room-cache-views");
    let run = || {
        fif_colmap::localize_views_cached(
            &m.bridge, &m.model, &m.scene, "room-5", &queries, &camera, &opts, &dir, &cache,
        )
        .unwrap()
    };
    let (first, reused) = run();
    assert_eq!(reused, 1, "the repeated view is registered once");
    let (second, reused) = run();
    assert_eq!(reused, queries.len(), "every view from the cache");
    for (k, (a, b)) in fresh.iter().zip(&first).enumerate() {
        // The outcome is the fresh one, to the bit (the time is the call's own).
        assert_eq!(
            (
                a.num_features,
                a.num_matches,
                a.num_inliers,
                a.rejected_by,
                a.estimate
            ),
            (
                b.num_features,
                b.num_matches,
                b.num_inliers,
                b.rejected_by,
                b.estimate
            ),
            "view {k}"
        );
        assert_eq!(a.position_error_m.to_bits(), b.position_error_m.to_bits());
    }
    assert_eq!(format!("{first:?}"), format!("{second:?}"));
}
