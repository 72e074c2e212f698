//! A voxel Euclidean signed distance field (ESDF), the collision map of the paper's planning
//! experiments (Voxblox, Oleynikova et al. 2017; Sec. VI-B, Table `tb:plan_sim_spec`), here
//! sampled from a scene's analytic signed distance instead of fused depth.
//!
//! The grid covers the box `[min, min + dims * resolution]`; voxel `(i, j, k)` stores the
//! distance at its centre `min + (i + 1/2, j + 1/2, k + 1/2) * resolution` as `f32` in one flat
//! `Vec` (x fastest). Lookups are trilinear between voxel centres; within half a voxel of the
//! box faces the query is clamped onto the hull of the centres (constant extrapolation along
//! that axis). Memory is `4 * nx * ny * nz` bytes plus a constant header ([`Esdf::memory_bytes`]),
//! which is what Table `tb:plan_sim_spec` compares with the field's memory.
//!
//! For a 1-Lipschitz distance the trilinear value differs from the exact one by at most about
//! `sqrt(3)/2 * resolution` near edges and corners of obstacles (exact on faces' planar regions),
//! so a clearance check `distance > r` on the ESDF is conservative only with that margin.

use fif_scene::Scene;
use nalgebra::Vector3;

use crate::{PlanError, Result};

/// A voxel signed distance field with trilinear lookup.
#[derive(Debug, Clone, PartialEq)]
pub struct Esdf {
    min: [f64; 3],
    resolution: f64,
    dims: [usize; 3],
    data: Vec<f32>,
}

fn bad(what: &str, value: impl std::fmt::Debug, why: &str) -> PlanError {
    PlanError::InvalidParameter {
        what: what.into(),
        value: format!("{value:?}"),
        why: why.into(),
    }
}

/// The voxel counts per axis for the box `[min, max]` at `resolution` (`ceil` of the extents, at
/// least 1), or an error for a degenerate box or resolution.
pub fn grid_dims(min: [f64; 3], max: [f64; 3], resolution: f64) -> Result<[usize; 3]> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(bad("esdf resolution", resolution, "must be finite and > 0"));
    }
    let mut dims = [0usize; 3];
    for k in 0..3 {
        if !(min[k].is_finite() && max[k].is_finite() && max[k] > min[k]) {
            return Err(bad(
                "esdf box",
                (min, max),
                "need finite min < max per axis",
            ));
        }
        let n = ((max[k] - min[k]) / resolution - 1e-9).ceil().max(1.0);
        if n > 1.0e5 {
            return Err(bad(
                "esdf box",
                (min, max),
                "more than 1e5 voxels along an axis",
            ));
        }
        dims[k] = n as usize;
    }
    dims[0]
        .checked_mul(dims[1])
        .and_then(|v| v.checked_mul(dims[2]))
        .filter(|&v| v <= 1 << 31)
        .ok_or_else(|| bad("esdf box", (min, max), "more than 2^31 voxels"))?;
    Ok(dims)
}

impl Esdf {
    /// Samples `distance` at every voxel centre of the box `[min, max]` (rounded up to whole
    /// voxels) at `resolution` (m).
    pub fn from_fn(
        min: [f64; 3],
        max: [f64; 3],
        resolution: f64,
        distance: impl Fn(&Vector3<f64>) -> f64,
    ) -> Result<Self> {
        let dims = grid_dims(min, max, resolution)?;
        let mut data = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let c = Vector3::new(
                        min[0] + (i as f64 + 0.5) * resolution,
                        min[1] + (j as f64 + 0.5) * resolution,
                        min[2] + (k as f64 + 0.5) * resolution,
                    );
                    data.push(distance(&c) as f32);
                }
            }
        }
        Ok(Self {
            min,
            resolution,
            dims,
            data,
        })
    }

    /// The ESDF of `scene`'s analytic signed distance over `[min, max]` at `resolution` (m),
    /// truncated at `truncation` (m; Voxblox likewise stores distances up to a maximum): every
    /// voxel holds `min(signed distance, truncation)`. A finite truncation lets each box update
    /// only the voxels within `truncation` of it (fast: the warehouse band takes well under a
    /// second instead of one SDF over all boxes per voxel); `f64::INFINITY` evaluates the exact
    /// distance at every voxel.
    pub fn from_scene(
        scene: &Scene,
        min: [f64; 3],
        max: [f64; 3],
        resolution: f64,
        truncation: f64,
    ) -> Result<Self> {
        if truncation.is_nan() || truncation <= 0.0 {
            return Err(bad("esdf truncation", truncation, "must be > 0"));
        }
        if truncation.is_infinite() {
            return Self::from_fn(min, max, resolution, |p| scene.signed_distance(p));
        }
        let dims = grid_dims(min, max, resolution)?;
        let mut data = vec![truncation as f32; dims[0] * dims[1] * dims[2]];
        // Voxel index range whose centres lie within [lo, hi] along axis k.
        let range = |k: usize, lo: f64, hi: f64| -> Option<(usize, usize)> {
            let a = ((lo - min[k]) / resolution - 0.5).ceil().max(0.0);
            let b = ((hi - min[k]) / resolution - 0.5).floor();
            if b < 0.0 || a > b || a >= dims[k] as f64 {
                return None;
            }
            Some((a as usize, (b as usize).min(dims[k] - 1)))
        };
        for b in scene.boxes() {
            let (Some((i0, i1)), Some((j0, j1)), Some((k0, k1))) = (
                range(0, b.min[0] - truncation, b.max[0] + truncation),
                range(1, b.min[1] - truncation, b.max[1] + truncation),
                range(2, b.min[2] - truncation, b.max[2] + truncation),
            ) else {
                continue;
            };
            for k in k0..=k1 {
                for j in j0..=j1 {
                    let row = (k * dims[1] + j) * dims[0];
                    for i in i0..=i1 {
                        let c = Vector3::new(
                            min[0] + (i as f64 + 0.5) * resolution,
                            min[1] + (j as f64 + 0.5) * resolution,
                            min[2] + (k as f64 + 0.5) * resolution,
                        );
                        let d = b.signed_distance(&c) as f32;
                        if d < data[row + i] {
                            data[row + i] = d;
                        }
                    }
                }
            }
        }
        Ok(Self {
            min,
            resolution,
            dims,
            data,
        })
    }

    /// The memory (bytes) an ESDF over `[min, max]` at `resolution` takes, without building it
    /// (for Table `tb:plan_sim_spec`: 4 bytes per voxel plus the header).
    pub fn memory_bytes_for(min: [f64; 3], max: [f64; 3], resolution: f64) -> Result<usize> {
        let d = grid_dims(min, max, resolution)?;
        Ok(d[0] * d[1] * d[2] * std::mem::size_of::<f32>() + std::mem::size_of::<Self>())
    }

    /// Memory in bytes: the voxel data plus the header.
    pub fn memory_bytes(&self) -> usize {
        self.data.len() * std::mem::size_of::<f32>() + std::mem::size_of::<Self>()
    }

    /// Voxels per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Voxel edge length (m).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The centre of voxel `(i, j, k)`.
    pub fn voxel_centre(&self, i: usize, j: usize, k: usize) -> Vector3<f64> {
        Vector3::new(
            self.min[0] + (i as f64 + 0.5) * self.resolution,
            self.min[1] + (j as f64 + 0.5) * self.resolution,
            self.min[2] + (k as f64 + 0.5) * self.resolution,
        )
    }

    /// The stored value of voxel `(i, j, k)` (`None` outside the grid).
    pub fn voxel(&self, i: usize, j: usize, k: usize) -> Option<f32> {
        if i < self.dims[0] && j < self.dims[1] && k < self.dims[2] {
            Some(self.data[(k * self.dims[1] + j) * self.dims[0] + i])
        } else {
            None
        }
    }

    /// Whether `p` is inside the grid's box.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|k| {
            p[k] >= self.min[k] && p[k] <= self.min[k] + self.dims[k] as f64 * self.resolution
        })
    }

    /// The trilinear distance at `p` (`None` outside the box or for a non-finite `p`).
    pub fn distance(&self, p: &Vector3<f64>) -> Option<f64> {
        self.distance_gradient(p).map(|(d, _)| d)
    }

    /// The trilinear distance at `p` and its gradient (the exact derivative of the trilinear
    /// interpolant; zero along an axis where the query is clamped). `None` outside the box.
    pub fn distance_gradient(&self, p: &Vector3<f64>) -> Option<(f64, Vector3<f64>)> {
        if !self.contains(p) {
            return None;
        }
        let mut base = [0usize; 3];
        let mut frac = [0.0f64; 3];
        let mut live = [true; 3];
        for k in 0..3 {
            // Continuous index in voxel-centre units.
            let u = (p[k] - self.min[k]) / self.resolution - 0.5;
            let n = self.dims[k];
            if n == 1 {
                base[k] = 0;
                frac[k] = 0.0;
                live[k] = false;
                continue;
            }
            let hi = (n - 1) as f64;
            if u <= 0.0 || u >= hi {
                live[k] = false;
            }
            let u = u.clamp(0.0, hi);
            let b = (u.floor() as usize).min(n - 2);
            base[k] = b;
            frac[k] = u - b as f64;
        }
        let step = |k: usize| if self.dims[k] > 1 { 1 } else { 0 };
        let (sx, sy, sz) = (step(0), step(1), step(2));
        let at = |di: usize, dj: usize, dk: usize| -> f64 {
            let i = base[0] + di * sx;
            let j = base[1] + dj * sy;
            let k = base[2] + dk * sz;
            self.data[(k * self.dims[1] + j) * self.dims[0] + i] as f64
        };
        let [fx, fy, fz] = frac;
        let c = [
            [[at(0, 0, 0), at(0, 0, 1)], [at(0, 1, 0), at(0, 1, 1)]],
            [[at(1, 0, 0), at(1, 0, 1)], [at(1, 1, 0), at(1, 1, 1)]],
        ];
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        // Along x first.
        let c00 = lerp(c[0][0][0], c[1][0][0], fx);
        let c01 = lerp(c[0][0][1], c[1][0][1], fx);
        let c10 = lerp(c[0][1][0], c[1][1][0], fx);
        let c11 = lerp(c[0][1][1], c[1][1][1], fx);
        let c0 = lerp(c00, c10, fy);
        let c1 = lerp(c01, c11, fy);
        let d = lerp(c0, c1, fz);
        // Derivatives of the interpolant (per metre).
        let h = self.resolution;
        let dz = (c1 - c0) / h;
        let dy = lerp(c10 - c00, c11 - c01, fz) / h;
        let dx_y0 = lerp(c[1][0][0] - c[0][0][0], c[1][0][1] - c[0][0][1], fz);
        let dx_y1 = lerp(c[1][1][0] - c[0][1][0], c[1][1][1] - c[0][1][1], fz);
        let dx = lerp(dx_y0, dx_y1, fy) / h;
        let g = Vector3::new(
            if live[0] { dx } else { 0.0 },
            if live[1] { dy } else { 0.0 },
            if live[2] { dz } else { 0.0 },
        );
        Some((d, g))
    }
}
