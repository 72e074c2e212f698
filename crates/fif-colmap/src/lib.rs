//! The bridge to COLMAP (pycolmap 4.x, CPU) through an embedded Python (pyo3): mapping rendered
//! views from known poses into sparse landmarks, the paper's landmark filters, and localization
//! of rendered query views with their pose errors (Sec. VI-B). The only crate that links Python.
//!
//! Poses cross into COLMAP as `cam_from_world` (`x_c = R_cw x_w + t_cw`), the inverse of the
//! core's `T_wc`; nothing else of COLMAP's conventions leaks out of this crate.
//!
//! Set-up: `just setup` makes `.venv` with `pycolmap==4.2.1`; see [`python::PythonEnv`] for how
//! it is found. A missing venv or pycolmap is one [`ColmapError`] line, never a panic.
//!
//! Registration protocol ([`register`]): the 2D-3D matcher is a field of
//! [`RegistrationOptions`] ([`Matcher::Tracks`], the default: every observation's descriptor
//! with a point-aware ratio test; [`Matcher::Colmap`]: COLMAP's matching and two-view
//! verification against the mapping images; [`Matcher::Medoid`]: the former one-descriptor-
//! per-point bank); every [`Registration`] reports its matches, inliers, inlier ratio and the
//! rule that rejected it ([`Rejection`]). The acceptance floor 30 inliers / ratio 0.25 is COLMAP's
//! incremental mapper's, where it comes with a 12 px RANSAC threshold (`abs_pose_max_error =
//! 12.0`), not the 4 px of the authors' evaluation that we keep; see [`register`] and the
//! comparison in `examples/registration_protocol.rs` (`results/registration/`).
//!
//! Determinism: mapping reseeds COLMAP and runs every stage on [`MappingConfig::threads`]
//! threads (default 1, which makes a rerun identical bit for bit; tested on the room).

pub mod error;
pub mod landmarks;
pub mod mapping;
pub mod matchability;
pub mod python;
pub mod register;
pub mod register_cache;

use std::path::Path;

use fif_core::{PinholeCamera, Pose, Vector3};
use fif_scene::Scene;

pub use error::{ColmapError, Result};
pub use landmarks::{
    ColmapLandmark, LandmarkFilter, read_tracks_csv, write_landmarks_csv, write_tracks_csv,
};
pub use mapping::{MappingConfig, SfmModel, exploration_poses, map_from_known_poses};
pub use matchability::{FitGrid, Matchability, MatchabilityFit, TrackCones, TrackFeatures, learn};
pub use python::{Bridge, PythonEnv};
pub use register::{
    Matcher, Registration, RegistrationOptions, Rejection, localize_views, pose_error,
    register_images,
};
pub use register_cache::{RegistrationCache, localize_views_cached};

/// Opens the bridge with the located venv (seeded; COLMAP's log silenced).
pub fn open(seed: u64) -> Result<Bridge> {
    Bridge::open(PythonEnv::locate()?, seed, true)
}

/// The camera as the Python bridge takes it: `[fx, fy, cx, cy, width, height]` (a COLMAP
/// PINHOLE camera; see `_pycolmap_camera` in `python/fif_colmap_bridge.py`).
pub(crate) fn bridge_camera(camera: &PinholeCamera) -> [f64; 6] {
    [
        camera.fx,
        camera.fy,
        camera.cx,
        camera.cy,
        camera.width,
        camera.height,
    ]
}

/// The row-major 3x4 `[R_cw | t_cw]` of a `T_wc` pose.
pub fn cam_from_world_rows(pose: &Pose) -> Vec<f64> {
    let r = pose.rotation.inverse();
    let t = -(r * pose.translation);
    let m = r.matrix();
    (0..3)
        .flat_map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)], t[i]])
        .collect()
}

/// The `T_wc` pose of a row-major 3x4 `cam_from_world` (re-orthonormalised); None when not 12
/// finite numbers.
pub fn pose_from_cam_from_world(m: &[f64]) -> Option<Pose> {
    if m.len() != 12 || m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let r = nalgebra::Matrix3::new(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
    let t = Vector3::new(m[3], m[7], m[11]);
    let r_cw = nalgebra::Rotation3::from_matrix_eps(
        &r,
        1e-15,
        100,
        nalgebra::Rotation3::from_matrix_unchecked(r),
    );
    let r_wc = r_cw.inverse();
    Some(Pose::new(r_wc, -(r_wc * t)))
}

/// FNV-1a over the parts, as 16 hex digits (cache keys).
pub fn content_key(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in *p {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Renders `poses` into `dir` as `<prefix>_<k>.png` (atomically); returns the file names.
pub fn render_views(
    scene: &Scene,
    camera: &PinholeCamera,
    poses: &[Pose],
    dir: &Path,
    prefix: &str,
) -> Result<Vec<String>> {
    let options = fif_render::RenderOptions::default();
    let mut names = Vec::with_capacity(poses.len());
    for (k, pose) in poses.iter().enumerate() {
        let name = format!("{prefix}_{k:05}.png");
        let path = dir.join(&name);
        let err = |e: fif_render::RenderError| ColmapError::Render {
            path: path.display().to_string(),
            why: e.to_string(),
        };
        let img = fif_render::render(scene, camera, pose, &options).map_err(err)?;
        fif_render::write_png(&path, &img).map_err(err)?;
        names.push(name);
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cam_from_world_round_trips_and_maps_the_centre_to_the_origin() {
        let pose = Pose::from_translation(Vector3::new(1.0, -2.0, 0.5))
            .rotated_left(Vector3::new(0.3, -0.2, 1.1));
        let m = cam_from_world_rows(&pose);
        // x_c = R_cw x_w + t_cw is zero at the camera centre.
        let c = pose.translation;
        for i in 0..3 {
            let v = m[4 * i] * c.x + m[4 * i + 1] * c.y + m[4 * i + 2] * c.z + m[4 * i + 3];
            assert!(v.abs() < 1e-12);
        }
        let back = pose_from_cam_from_world(&m).unwrap();
        assert!((back.translation - pose.translation).norm() < 1e-12);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
        assert!(pose_from_cam_from_world(&m[..11]).is_none());
    }
}
