//! The bridge end to end on the small room: mapping from known poses, landmark accuracy against
//! the true surfaces, registration of new views, and a clean failure on a plain wall.
//! Skipped (with the reason printed) only when no venv exists; `.ci/run` makes one.
#![allow(clippy::unwrap_used)]

use std::sync::OnceLock;

use fif_colmap::mapping::heading_pose;
use fif_colmap::{
    Bridge, ColmapError, LandmarkFilter, MappingConfig, PythonEnv, RegistrationOptions, SfmModel,
    exploration_poses, localize_views, map_from_known_poses,
};
use fif_core::{PinholeCamera, Vector3};
use fif_scene::Scene;

struct Mapped {
    bridge: Bridge,
    model: SfmModel,
    scene: Scene,
}

fn room_config() -> MappingConfig {
    MappingConfig::room()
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
        let cfg = room_config();
        let poses = exploration_poses(&scene, &cfg).unwrap();
        assert!(poses.len() >= 24, "{} mapping views", poses.len());
        let dir = fresh_dir("fif-colmap-room");
        let model = map_from_known_poses(
            &bridge,
            &scene,
            "room-5",
            &poses,
            &PinholeCamera::default(),
            &cfg,
            &dir,
            &|_| {},
        )
        .unwrap();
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

#[test]
fn new_views_register_within_centimetres_and_a_plain_wall_fails() {
    let Some(m) = mapped() else { return };
    let queries = vec![
        heading_pose(Vector3::new(2.0, 2.0, 1.5), 0.4, -0.1),
        heading_pose(Vector3::new(3.9, 3.1, 1.2), 2.5, -0.2),
        heading_pose(Vector3::new(2.6, 1.8, 1.6), 4.2, 0.0),
        // 0.5 m in front of the plain x = 6 wall, looking at it: nothing to match.
        heading_pose(Vector3::new(5.5, 2.5, 1.5), 0.0, 0.0),
    ];
    let dir = fresh_dir("fif-colmap-room-queries");
    let regs = localize_views(
        &m.bridge,
        &m.model,
        &m.scene,
        &queries,
        &PinholeCamera::default(),
        &RegistrationOptions::default(),
        &dir,
        &|_, _| {},
    )
    .unwrap();
    for (k, r) in regs[..3].iter().enumerate() {
        assert!(r.registered, "view {k}: {r:?}");
        assert!(
            r.position_error_m < 0.05,
            "view {k}: {} m",
            r.position_error_m
        );
        assert!(
            r.rotation_error_deg < 1.0,
            "view {k}: {} deg",
            r.rotation_error_deg
        );
        assert!(!r.is_failure(0.5, 10.0));
    }
    let wall = &regs[3];
    assert!(!wall.registered, "plain wall registered: {wall:?}");
    assert!(wall.is_failure(0.5, 10.0));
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
