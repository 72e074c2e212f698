//! Deterministic CPU ray-cast renderer for [`fif_scene::Scene`]s.
//!
//! Produces an RGB8 image and a depth map (metres along the optical axis). Conventions:
//! camera frame x right, y down, z along the optical axis; the pose is `T_wc`
//! (camera-to-world), `p_w = R_wc * p_c + t_wc`; pixel `(u, v)` has its centre at
//! `(u + 0.5, v + 0.5)`.

use std::path::Path;

use fif_scene::{Scene, Vec3};
use nalgebra::{Matrix3, Rotation3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The camera and pose types are the core's (`fif_core::PinholeCamera`, `fif_core::Pose`,
/// `T_wc` with the core's conventions), so a pose that queries a field renders the same view.
pub use fif_core::{PinholeCamera, Pose};

/// The camera at `eye` looking at `target`, with image "up" (`-y_c`) as close as possible to
/// `up` (world); when `target - eye` is parallel to `up`, another up is used.
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Pose {
    let z = (target - eye).normalize();
    let mut x = z.cross(&up);
    if x.norm() < 1e-9 {
        x = z.cross(&Vec3::x());
        if x.norm() < 1e-9 {
            x = z.cross(&Vec3::y());
        }
    }
    let x = x.normalize();
    let y = z.cross(&x);
    Pose::new(
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])),
        eye,
    )
}

/// Camera-frame ray direction (with `z = 1`) through image point `(x, y)` (pixels, continuous
/// coordinates: pixel `(u, v)` has its centre at `(u + 0.5, v + 0.5)`).
#[inline]
fn ray_dir(camera: &PinholeCamera, x: f64, y: f64) -> Vec3 {
    Vec3::new(
        (x - camera.cx) / camera.fx,
        (y - camera.cy) / camera.fy,
        1.0,
    )
}

/// The image size of `camera` in whole pixels, or an error naming the field.
pub fn image_size(camera: &PinholeCamera) -> Result<(u32, u32), RenderError> {
    camera
        .validate()
        .map_err(|e| RenderError::Camera(e.to_string()))?;
    let whole = |name: &str, v: f64| {
        if v.fract() == 0.0 && (1.0..=65535.0).contains(&v) {
            Ok(v as u32)
        } else {
            Err(RenderError::Camera(format!(
                "camera.{name} = {v}: must be a whole number of pixels in 1..=65535"
            )))
        }
    };
    Ok((
        whole("width", camera.width)?,
        whole("height", camera.height)?,
    ))
}

/// Rendering options.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderOptions {
    /// Supersampling factor `n`: `n x n` stratified samples per pixel, colours averaged
    /// (depth always comes from the pixel-centre ray). `0` is treated as `1`.
    pub supersample: u32,
    /// Direction towards the light (world, need not be normalised).
    pub light_dir: [f64; 3],
    /// Rays are cut at this depth (metres along the optical axis).
    pub max_depth: f64,
    /// Colour of pixels with no hit (RGB8).
    pub background: [u8; 3],
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            supersample: 1,
            light_dir: [0.3, 0.5, 0.8],
            max_depth: 1.0e3,
            background: [0, 0, 0],
        }
    }
}

/// A rendered view.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// Row-major RGB8, `width * height * 3` bytes.
    pub rgb: Vec<u8>,
    /// Row-major depth, metres along the optical axis (camera z), `f32::INFINITY` for no hit.
    pub depth: Vec<f32>,
}

impl Image {
    /// RGB of pixel `(u, v)`.
    pub fn pixel(&self, u: u32, v: u32) -> [u8; 3] {
        let i = 3 * (v as usize * self.width as usize + u as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Depth of pixel `(u, v)`.
    pub fn depth_at(&self, u: u32, v: u32) -> f32 {
        self.depth[v as usize * self.width as usize + u as usize]
    }
}

/// Errors from writing images.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// File system error.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// Encoder error.
    #[error("image encoding error: {0}")]
    Image(#[from] image::ImageError),
    /// The camera cannot be rendered (not whole pixels, or invalid).
    #[error("{0}")]
    Camera(String),
    /// The path has no file name.
    #[error("invalid output path: {0}")]
    InvalidPath(String),
}

/// Shade factor: `0.35 + 0.65 * (0.6 |n . l| + 0.4 |n . v|)` for unit normal `n`, unit light
/// direction `l` and unit direction to the camera `v` (the "camera-facing" term).
#[inline]
fn shade(n: &Vec3, l: &Vec3, view: &Vec3) -> f32 {
    (0.35 + 0.65 * (0.6 * n.dot(l).abs() + 0.4 * n.dot(view).abs())) as f32
}

/// Render `scene` from `pose` with `camera` (an error when the camera's size is not whole
/// pixels). Rows are rendered in parallel (rayon); the
/// result is deterministic (independent of thread count).
pub fn render(
    scene: &Scene,
    camera: &PinholeCamera,
    pose: &Pose,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    let (width, height) = image_size(camera)?;
    let (w, h) = (width as usize, height as usize);
    let mut rgb = vec![0u8; w * h * 3];
    let mut depth = vec![f32::INFINITY; w * h];
    let n = options.supersample.max(1) as usize;
    let light = Vec3::from(options.light_dir).normalize();
    let r = pose.rotation.matrix();
    let o = pose.translation;
    let max_t = options.max_depth;
    // Traces a camera-frame direction with z = 1, so the hit parameter t is the depth.
    let trace = |dc: Vec3| -> Option<(f64, [f32; 3])> {
        let d = r * dc;
        let hit = scene.cast_ray(&o, &d, 0.0, max_t)?;
        let a = scene.albedo(hit.surface, hit.u, hit.v);
        let s = shade(&hit.normal, &light, &(-d.normalize()));
        Some((hit.t, [a[0] * s, a[1] * s, a[2] * s]))
    };
    let bg = options.background.map(|c| c as f32 / 255.0);
    rgb.par_chunks_mut(w * 3)
        .zip(depth.par_chunks_mut(w))
        .enumerate()
        .for_each(|(v, (row, drow))| {
            for u in 0..w {
                let centre = trace(ray_dir(camera, u as f64 + 0.5, v as f64 + 0.5));
                drow[u] = centre.map_or(f32::INFINITY, |c| c.0 as f32);
                let col = if n == 1 {
                    centre.map_or(bg, |c| c.1)
                } else {
                    let mut acc = [0f32; 3];
                    for j in 0..n {
                        for i in 0..n {
                            let x = u as f64 + (i as f64 + 0.5) / n as f64;
                            let y = v as f64 + (j as f64 + 0.5) / n as f64;
                            let c = trace(ray_dir(camera, x, y)).map_or(bg, |c| c.1);
                            for k in 0..3 {
                                acc[k] += c[k];
                            }
                        }
                    }
                    acc.map(|a| a / (n * n) as f32)
                };
                for k in 0..3 {
                    row[3 * u + k] = (col[k].clamp(0.0, 1.0) * 255.0).round() as u8;
                }
            }
        });
    Ok(Image {
        width,
        height,
        rgb,
        depth,
    })
}

/// Encodes with `f` into memory, then writes `path` through the workspace's one atomic writer
/// ([`fif_core::io::write_atomic_own`]: temp file, fsync, rename), so an interrupted run never
/// leaves a half-written image. Image names are made up by the tools (`fif render`'s
/// `000001.png`, the mapping views): a symlink planted at one is replaced, not written through.
fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut std::io::Cursor<Vec<u8>>) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    if path.file_name().is_none() {
        return Err(RenderError::InvalidPath(path.display().to_string()));
    }
    let mut buf = std::io::Cursor::new(Vec::new());
    f(&mut buf)?;
    fif_core::io::write_atomic_own(path, buf.get_ref())
        .map_err(|e| RenderError::Io(std::io::Error::other(e.to_string())))
}

/// Write the RGB image as an 8-bit RGB PNG (atomically).
pub fn write_png(path: impl AsRef<Path>, img: &Image) -> Result<(), RenderError> {
    write_atomic(path.as_ref(), |out| {
        image::write_buffer_with_format(
            out,
            &img.rgb,
            img.width,
            img.height,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )?;
        Ok(())
    })
}

/// Depth in millimetres as written by [`write_depth_png`]: `0` for no hit or depth beyond
/// `max_depth` (metres), otherwise `round(1000 * depth)` clamped to `1..=65535`.
pub fn depth_to_mm(depth: f32, max_depth: f32) -> u16 {
    if !depth.is_finite() || depth > max_depth || depth <= 0.0 {
        0
    } else {
        (depth * 1000.0).round().clamp(1.0, 65535.0) as u16
    }
}

/// Write the depth map as a 16-bit grayscale PNG in millimetres (0 = no hit / beyond
/// `max_depth` metres), atomically.
pub fn write_depth_png(
    path: impl AsRef<Path>,
    img: &Image,
    max_depth: f32,
) -> Result<(), RenderError> {
    let buf: image::ImageBuffer<image::Luma<u16>, Vec<u16>> =
        image::ImageBuffer::from_fn(img.width, img.height, |u, v| {
            image::Luma([depth_to_mm(img.depth_at(u, v), max_depth)])
        });
    write_atomic(path.as_ref(), |out| {
        buf.write_to(out, image::ImageFormat::Png)?;
        Ok(())
    })
}
