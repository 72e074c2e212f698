//! The pinhole camera used for the exact visibility (eq. `exact_vis_func`).

use serde::{Deserialize, Serialize};

use crate::error::{FifError, Result};

/// A pinhole camera `{fx, fy, cx, cy, width, height}` in pixels. A point with camera coordinates
/// `(x, y, z)` projects to `u = fx x/z + cx`, `v = fy y/z + cy`; it is inside the image when
/// `z > 0`, `0 <= u < width` and `0 <= v < height`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
    /// Checks every field is finite and positive where it must be.
    pub fn validate(&self) -> Result<()> {
        let fields = [
            ("fx", self.fx),
            ("fy", self.fy),
            ("cx", self.cx),
            ("cy", self.cy),
            ("width", self.width),
            ("height", self.height),
        ];
        for (name, v) in fields {
            if !v.is_finite() || (v <= 0.0 && name != "cx" && name != "cy") {
                return Err(FifError::InvalidParameter {
                    what: format!("camera.{name}"),
                    value: v.to_string(),
                    why: "must be finite and positive".into(),
                });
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
