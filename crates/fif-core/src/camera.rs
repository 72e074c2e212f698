//! The pinhole camera used for the exact visibility (eq. `exact_vis_func`).

use serde::{Deserialize, Serialize};

use crate::error::{FifError, Result};

/// A pinhole camera `{fx, fy, cx, cy, width, height}` in pixels. A point with camera coordinates
/// `(x, y, z)` projects to `u = fx x/z + cx`, `v = fy y/z + cy`; it is inside the image when
/// `z > 0`, `0 <= u < width` and `0 <= v < height`.
/// Camera files are parsed with unknown fields refused (`k1`, `distortion`, ...): lens distortion
/// is not modelled, and a file that says otherwise is an error, not a silent approximation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinholeCamera {
    /// Focal length along x (px).
    pub fx: f64,
    /// Focal length along y (px).
    pub fy: f64,
    /// Principal point x (px).
    pub cx: f64,
    /// Principal point y (px).
    pub cy: f64,
    /// Image width (px).
    pub width: f64,
    /// Image height (px).
    pub height: f64,
}

/// Smallest accepted focal length (px).
pub const MIN_FOCAL_PX: f64 = 1.0;
/// Largest accepted focal length (px).
pub const MAX_FOCAL_PX: f64 = 1e7;
/// Largest accepted image width or height (px).
pub const MAX_IMAGE_PX: f64 = 100_000.0;

impl Default for PinholeCamera {
    /// The paper's camera: 320, 320, 320, 240, 640x480 (90 deg horizontal FoV).
    fn default() -> Self {
        Self {
            fx: 320.0,
            fy: 320.0,
            cx: 320.0,
            cy: 240.0,
            width: 640.0,
            height: 480.0,
        }
    }
}

impl PinholeCamera {
    /// Checks the camera is plausible: every field finite; focal lengths in
    /// [[`MIN_FOCAL_PX`], [`MAX_FOCAL_PX`]]; width and height whole numbers in
    /// 1..=[`MAX_IMAGE_PX`]; the principal point strictly inside the image.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, v: f64, why: String| FifError::InvalidParameter {
            what: format!("camera.{name}"),
            value: v.to_string(),
            why,
        };
        for (name, v) in [("fx", self.fx), ("fy", self.fy)] {
            if !(v.is_finite() && (MIN_FOCAL_PX..=MAX_FOCAL_PX).contains(&v)) {
                return Err(bad(
                    name,
                    v,
                    format!("focal length must be in [{MIN_FOCAL_PX}, {MAX_FOCAL_PX:e}] px"),
                ));
            }
        }
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if !(v.is_finite() && v.fract() == 0.0 && (1.0..=MAX_IMAGE_PX).contains(&v)) {
                return Err(bad(
                    name,
                    v,
                    format!("must be a whole number of pixels in 1..={MAX_IMAGE_PX}"),
                ));
            }
        }
        for (name, v, size) in [("cx", self.cx, self.width), ("cy", self.cy, self.height)] {
            if !(v.is_finite() && v > 0.0 && v < size) {
                return Err(bad(
                    name,
                    v,
                    format!("the principal point must lie inside the image (0, {size})"),
                ));
            }
        }
        Ok(())
    }

    /// Half of the horizontal field of view, `alpha = atan(cx / fx)` (the `alpha` of
    /// eq. `theta_vis_func`).
    pub fn half_hfov(&self) -> f64 {
        (self.cx / self.fx).atan()
    }

    /// Whether a point in camera coordinates projects inside the image (eq. `exact_vis_func`).
    #[inline(always)]
    pub fn sees(&self, x: f64, y: f64, z: f64) -> bool {
        if z <= 0.0 {
            return false;
        }
        let inv_z = 1.0 / z;
        let u = self.fx * x * inv_z + self.cx;
        let v = self.fy * y * inv_z + self.cy;
        u >= 0.0 && u < self.width && v >= 0.0 && v < self.height
    }
}
