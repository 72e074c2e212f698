//! Registrations kept on disk, keyed by everything one view's outcome depends on: the model (its
//! cache key), the scene it is rendered in, the camera, the registration options, the pose to the
//! bit and the pycolmap version. The bridge reseeds COLMAP before every view, so a view's outcome
//! does not depend on the other views of its call; a view seen again (identical plans, inert
//! runs, a map's twin of No Info) is read back instead of rendered and registered again.
//!
//! One JSON file per view, its numbers stored as their bits (a NaN error stays a NaN, an
//! estimate comes back to the last bit), written atomically; a file that does not parse is
//! recomputed, not trusted.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fif_core::{PinholeCamera, Pose, Vector3};
use fif_scene::Scene;
use nalgebra::{Matrix3, Rotation3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, io_err};
use crate::mapping::SfmModel;
use crate::python::Bridge;
use crate::register::{Registration, RegistrationOptions, Rejection, localize_views};

/// Changes whenever a cached registration would differ for the same inputs (part of the key).
const CACHE_VERSION: &str = "fif-colmap-registration-1";

/// A folder of cached registrations.
#[derive(Debug, Clone)]
pub struct RegistrationCache {
    dir: PathBuf,
}

/// A registration as stored: every float as its bits.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Stored {
    key: String,
    registered: bool,
    rejected_by: Rejection,
    num_features: usize,
    num_matches: usize,
    num_inliers: usize,
    inlier_ratio: u64,
    num_inlier_points: usize,
    num_model_images: usize,
    /// `R_wc` row-major, then `t_wc`.
    estimate: Option<[u64; 12]>,
    position_error_m: u64,
    rotation_error_deg: u64,
    seconds: u64,
}

impl Stored {
    fn of(key: &str, r: &Registration) -> Self {
        let estimate = r.estimate.map(|p| {
            let m = p.rotation.matrix();
            let mut v = [0u64; 12];
            for i in 0..3 {
                for j in 0..3 {
                    v[3 * i + j] = m[(i, j)].to_bits();
                }
                v[9 + i] = p.translation[i].to_bits();
            }
            v
        });
        Self {
            key: key.into(),
            registered: r.registered,
            rejected_by: r.rejected_by,
            num_features: r.num_features,
            num_matches: r.num_matches,
            num_inliers: r.num_inliers,
            inlier_ratio: r.inlier_ratio.to_bits(),
            num_inlier_points: r.num_inlier_points,
            num_model_images: r.num_model_images,
            estimate,
            position_error_m: r.position_error_m.to_bits(),
            rotation_error_deg: r.rotation_error_deg.to_bits(),
            seconds: r.seconds.to_bits(),
        }
    }

    fn registration(&self) -> Registration {
        let f = f64::from_bits;
        let estimate = self.estimate.map(|v| {
            let m = Matrix3::from_fn(|i, j| f(v[3 * i + j]));
            Pose::new(
                Rotation3::from_matrix_unchecked(m),
                Vector3::new(f(v[9]), f(v[10]), f(v[11])),
            )
        });
        Registration {
            registered: self.registered,
            rejected_by: self.rejected_by,
            num_features: self.num_features,
            num_matches: self.num_matches,
            num_inliers: self.num_inliers,
            inlier_ratio: f(self.inlier_ratio),
            num_inlier_points: self.num_inlier_points,
            num_model_images: self.num_model_images,
            estimate,
            position_error_m: f(self.position_error_m),
            rotation_error_deg: f(self.rotation_error_deg),
            seconds: f(self.seconds),
        }
    }
}

impl RegistrationCache {
    /// The cache in `dir` (created on the first store).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The key of one view: the model, the scene (`scene_label` names it; the caller keeps it
    /// unique per scene), the camera, the options (but their `threads` and `batch`, which do not
    /// change a view's outcome), the pose's bits and the pycolmap version.
    pub fn key(
        model: &SfmModel,
        scene_label: &str,
        camera: &PinholeCamera,
        opts: &RegistrationOptions,
        pose: &Pose,
        pycolmap: &str,
    ) -> String {
        let outcome_opts = RegistrationOptions {
            threads: 0,
            batch: 0,
            ..opts.clone()
        };
        let opts_json = serde_json::to_string(&outcome_opts).unwrap_or_default();
        let mut bits = Vec::with_capacity(12 * 8);
        for v in pose.rotation.matrix().iter().chain(pose.translation.iter()) {
            bits.extend_from_slice(&v.to_bits().to_le_bytes());
        }
        crate::content_key(&[
            CACHE_VERSION.as_bytes(),
            model.key.as_bytes(),
            scene_label.as_bytes(),
            format!("{camera:?}").as_bytes(),
            opts_json.as_bytes(),
            &bits,
            pycolmap.as_bytes(),
        ])
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir
            .join(&key[..2.min(key.len())])
            .join(format!("{key}.json"))
    }

    /// The registration stored under `key`, if a readable one is.
    pub fn load(&self, key: &str) -> Option<Registration> {
        let text = std::fs::read_to_string(self.path(key)).ok()?;
        let s: Stored = serde_json::from_str(&text).ok()?;
        (s.key == key).then(|| s.registration())
    }

    /// Stores `r` under `key` (atomically).
    pub fn store(&self, key: &str, r: &Registration) -> Result<()> {
        let path = self.path(key);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        }
        let json = serde_json::to_string(&Stored::of(key, r)).map_err(|e| io_err(&path, e))?;
        fif_core::io::write_atomic_own(&path, json.as_bytes()).map_err(|e| io_err(&path, e))
    }
}

/// [`localize_views`] through `cache`: views already stored (or repeated within `poses`) are not
/// rendered and registered again. Returns the registrations in the order of `poses` and how many
/// came from the cache or a repeat.
pub fn localize_views_cached(
    bridge: &Bridge,
    model: &SfmModel,
    scene: &Scene,
    scene_label: &str,
    poses: &[Pose],
    camera: &PinholeCamera,
    opts: &RegistrationOptions,
    dir: &Path,
    cache: &RegistrationCache,
) -> Result<(Vec<Registration>, usize)> {
    let keys: Vec<String> = poses
        .iter()
        .map(|p| {
            RegistrationCache::key(
                model,
                scene_label,
                camera,
                opts,
                p,
                bridge.pycolmap_version(),
            )
        })
        .collect();
    let mut known: HashMap<&str, Registration> = HashMap::new();
    // The first view of each key neither stored nor seen is computed; its repeats copy it.
    let mut todo: Vec<usize> = Vec::new();
    for (i, k) in keys.iter().enumerate() {
        if known.contains_key(k.as_str()) || todo.iter().any(|&j| keys[j] == *k) {
            continue;
        }
        match cache.load(k) {
            Some(r) => {
                known.insert(k, r);
            }
            None => todo.push(i),
        }
    }
    if !todo.is_empty() {
        let p: Vec<Pose> = todo.iter().map(|&i| poses[i]).collect();
        let fresh = localize_views(bridge, model, scene, &p, camera, opts, dir, &|_, _| {})?;
        for (&i, r) in todo.iter().zip(fresh) {
            cache.store(&keys[i], &r)?;
            known.insert(&keys[i], r);
        }
    }
    let computed = todo.len();
    let regs = keys
        .iter()
        .map(|k| known.get(k.as_str()).cloned())
        .collect::<Option<Vec<Registration>>>()
        .ok_or_else(|| io_err(dir, "a view was neither cached nor registered"))?;
    Ok((regs, poses.len() - computed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn registration(estimate: Option<Pose>) -> Registration {
        Registration {
            registered: estimate.is_some(),
            rejected_by: if estimate.is_some() {
                Rejection::None
            } else {
                Rejection::NoPose
            },
            num_features: 812,
            num_matches: 140,
            num_inliers: 97,
            inlier_ratio: 97.0 / 140.0,
            num_inlier_points: 97,
            num_model_images: 0,
            estimate,
            position_error_m: if estimate.is_some() { 0.0123 } else { f64::NAN },
            rotation_error_deg: if estimate.is_some() { 0.31 } else { f64::NAN },
            seconds: 0.4312,
        }
    }

    #[test]
    fn a_stored_registration_comes_back_to_the_bit_and_a_bad_file_is_not_trusted() {
        let dir = std::env::temp_dir().join(format!("fif-reg-cache-{}", std::process::id()));
        let cache = RegistrationCache::new(&dir);
        let q = [0.9, 0.1, -0.3, 0.2f64];
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        let pose = Pose::from_quaternion([1.0, 2.0, 0.5], q.map(|v| v / n)).expect("valid");
        for (key, r) in [
            ("0a1b2c3d4e5f6071", registration(Some(pose))),
            ("ffee000011112222", registration(None)),
        ] {
            assert!(cache.load(key).is_none());
            cache.store(key, &r).expect("stores");
            let back = cache.load(key).expect("loads");
            // NaN != NaN: compare the bits of every float and the rest as values.
            assert_eq!(format!("{back:?}"), format!("{r:?}"));
            assert_eq!(
                back.position_error_m.to_bits(),
                r.position_error_m.to_bits()
            );
            assert_eq!(back.estimate, r.estimate);
            // A cut file or another key's file is recomputed, not read.
            let path = cache.path(key);
            let text = std::fs::read_to_string(&path).expect("written");
            std::fs::write(&path, &text[..text.len() / 2]).expect("cuts");
            assert!(cache.load(key).is_none());
            std::fs::write(&path, text.replace(key, "0000000000000000")).expect("edits");
            assert!(cache.load(key).is_none());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_key_follows_every_input_to_the_bit() {
        let model = SfmModel {
            dir: PathBuf::from("m"),
            key: "k1".into(),
            num_images: 1,
            num_pairs: 0,
            num_verified_pairs: 0,
            landmarks: Vec::new(),
            render_seconds: 0.0,
            colmap_seconds: 0.0,
        };
        let cam = PinholeCamera::default();
        let opts = RegistrationOptions::default();
        let pose = Pose::from_translation(Vector3::new(1.0, 2.0, 3.0));
        let key = |m: &SfmModel, s: &str, o: &RegistrationOptions, p: &Pose, v: &str| {
            RegistrationCache::key(m, s, &cam, o, p, v)
        };
        let base = key(&model, "warehouse-dense-0", &opts, &pose, "4.2.1");
        assert_eq!(
            base,
            key(&model, "warehouse-dense-0", &opts, &pose, "4.2.1")
        );
        let nudged =
            Pose::from_translation(Vector3::new(1.0, 2.0, f64::from_bits(3f64.to_bits() + 1)));
        let other_model = SfmModel {
            key: "k2".into(),
            ..model.clone()
        };
        let other_opts = RegistrationOptions {
            min_inliers: opts.min_inliers + 1,
            ..opts.clone()
        };
        // Threads and batch size do not change an outcome, so they do not change the key.
        let batched = RegistrationOptions {
            threads: opts.threads + 3,
            batch: opts.batch + 7,
            ..opts.clone()
        };
        assert_eq!(
            base,
            key(&model, "warehouse-dense-0", &batched, &pose, "4.2.1")
        );
        for k in [
            key(&model, "warehouse-dense-0", &opts, &nudged, "4.2.1"),
            key(&other_model, "warehouse-dense-0", &opts, &pose, "4.2.1"),
            key(&model, "warehouse-paper-like-0", &opts, &pose, "4.2.1"),
            key(&model, "warehouse-dense-0", &other_opts, &pose, "4.2.1"),
            key(&model, "warehouse-dense-0", &opts, &pose, "4.3.0"),
        ] {
            assert_ne!(k, base);
        }
    }
}
