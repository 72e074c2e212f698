//! The lattice of a field: points `min + k res`, both ends included, flat-indexed.

use serde::{Deserialize, Serialize};

use crate::Vector3;
use crate::error::{FifError, Result};

/// Relative tolerance for `(max - min) / res` to be a whole number, and for a query on the box
/// boundary to count as inside (times `res`).
pub const LATTICE_TOLERANCE: f64 = 1e-9;

/// The lattice of an axis-aligned box `[min, max]` at resolution `res`. A deserialised lattice
/// is rebuilt with [`Lattice::new`] and its `dims` must agree, so a file cannot carry an
/// inconsistent one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LatticeRepr")]
pub struct Lattice {
    /// Box minimum (the first lattice point).
    pub min: [f64; 3],
    /// Box maximum (the last lattice point).
    pub max: [f64; 3],
    /// Spacing (m).
    pub res: f64,
    /// Points per axis.
    pub dims: [usize; 3],
}

/// Trilinear interpolation data: 8 corner indices and weights (x fastest), with the weights'
/// derivatives with respect to the query position.
#[derive(Debug, Clone, Copy)]
pub struct TrilinearCell {
    /// Flat indices of the corners.
    pub index: [usize; 8],
    /// Interpolation weights (sum to 1).
    pub weight: [f64; 8],
    /// `d weight / d position`.
    pub d_weight: [Vector3; 8],
}

#[derive(Deserialize)]
struct LatticeRepr {
    min: [f64; 3],
    max: [f64; 3],
    res: f64,
    dims: [usize; 3],
}

impl TryFrom<LatticeRepr> for Lattice {
    type Error = FifError;
    fn try_from(r: LatticeRepr) -> Result<Self> {
        let l = Lattice::new(r.min, r.max, r.res)?;
        if l.dims != r.dims {
            return Err(FifError::InvalidParameter {
                what: "lattice dims".into(),
                value: format!("{:?}", r.dims),
                why: format!(
                    "the box {:?}..{:?} at resolution {} has {:?} points",
                    r.min, r.max, r.res, l.dims
                ),
            });
        }
        Ok(l)
    }
}

impl Lattice {
    /// A lattice over `[min, max]` with spacing `res`. The box must pass
    /// [`crate::limits::check_box`]; each extent must be a non-negative whole multiple of `res`
    /// (within [`LATTICE_TOLERANCE`]); each axis has at most
    /// [`crate::limits::MAX_POINTS_PER_AXIS`] points and the point count must fit a `usize`.
    /// (The memory a field over it needs is checked when it is built.)
    pub fn new(min: [f64; 3], max: [f64; 3], res: f64) -> Result<Self> {
        if !(res.is_finite() && res > 0.0) {
            return Err(FifError::InvalidParameter {
                what: "resolution".into(),
                value: res.to_string(),
                why: "must be finite and > 0".into(),
            });
        }
        crate::limits::check_box(min, max)?;
        let mut dims = [0usize; 3];
        for a in 0..3 {
            let (lo, hi) = (min[a], max[a]);
            let steps = (hi - lo) / res;
            // NaN cannot occur (finite box, res > 0); `>=` also refuses an infinite ratio.
            if steps >= crate::limits::MAX_POINTS_PER_AXIS as f64 {
                return Err(FifError::InvalidParameter {
                    what: format!("box axis {a} extent / resolution"),
                    value: format!("{} / {res}", hi - lo),
                    why: format!(
                        "at most {} points per axis",
                        crate::limits::MAX_POINTS_PER_AXIS
                    ),
                });
            }
            let whole = steps.round();
            if (steps - whole).abs() > 1e-6 * whole.max(1.0) {
                return Err(FifError::InvalidParameter {
                    what: format!("box axis {a} extent"),
                    value: format!("{}", hi - lo),
                    why: format!("must be a whole multiple of the resolution {res}"),
                });
            }
            dims[a] = whole as usize + 1;
        }
        dims[0]
            .checked_mul(dims[1])
            .and_then(|n| n.checked_mul(dims[2]))
            .ok_or_else(|| FifError::InvalidParameter {
                what: "lattice point count".into(),
                value: format!("{} x {} x {}", dims[0], dims[1], dims[2]),
                why: "overflows".into(),
            })?;
        Ok(Self {
            min,
            max,
            res,
            dims,
        })
    }

    /// Number of lattice points.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Never true (a lattice has at least one point).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Flat index of `(ix, iy, iz)`: `ix + nx (iy + ny iz)`.
    #[inline(always)]
    pub fn flat(&self, i: [usize; 3]) -> usize {
        i[0] + self.dims[0] * (i[1] + self.dims[1] * i[2])
    }

    /// Grid index of a flat index.
    pub fn unflat(&self, k: usize) -> [usize; 3] {
        let nx = self.dims[0];
        let ny = self.dims[1];
        [k % nx, (k / nx) % ny, k / (nx * ny)]
    }

    /// The position of lattice point `i`: `min + i res`.
    #[inline(always)]
    pub fn point(&self, i: [usize; 3]) -> Vector3 {
        Vector3::new(
            self.min[0] + i[0] as f64 * self.res,
            self.min[1] + i[1] as f64 * self.res,
            self.min[2] + i[2] as f64 * self.res,
        )
    }

    /// The position of the lattice point with flat index `k`.
    pub fn point_flat(&self, k: usize) -> Vector3 {
        self.point(self.unflat(k))
    }

    /// Errors unless `p` lies in the box (boundary included, within `LATTICE_TOLERANCE * res`).
    #[inline(always)]
    pub fn check_inside(&self, p: &Vector3) -> Result<()> {
        let tol = LATTICE_TOLERANCE * self.res;
        for a in 0..3 {
            // written so that NaN fails
            if !(p[a] >= self.min[a] - tol && p[a] <= self.max[a] + tol) {
                return Err(FifError::OutsideField {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                    min: self.min,
                    max: self.max,
                });
            }
        }
        Ok(())
    }

    /// The nearest lattice point: `floor((p - min)/res + 0.5)` per axis.
    #[inline(always)]
    pub fn nearest(&self, p: &Vector3) -> Result<[usize; 3]> {
        self.check_inside(p)?;
        let mut i = [0usize; 3];
        for a in 0..3 {
            // After the bounds check the argument is > 0, so truncation is floor (and avoids a
            // libm call on targets without SSE4.1); `as usize` saturates at 0.
            let k = ((p[a] - self.min[a]) / self.res + 0.5) as usize;
            i[a] = k.min(self.dims[a] - 1);
        }
        Ok(i)
    }

    /// Corner indices and weights of the trilinear cell (as [`Lattice::trilinear`], without the
    /// weight derivatives; the value queries' fast path).
    #[inline(always)]
    pub fn trilinear_weights(&self, p: &Vector3) -> Result<([usize; 8], [f64; 8])> {
        self.check_inside(p)?;
        let mut c = [0usize; 3];
        let mut step = [0usize; 3];
        let mut f = [0.0f64; 3];
        let strides = [1, self.dims[0], self.dims[0] * self.dims[1]];
        for a in 0..3 {
            let n = self.dims[a];
            if n > 1 {
                let x = (p[a] - self.min[a]) / self.res;
                let k = (x as usize).min(n - 2);
                c[a] = k;
                step[a] = strides[a];
                f[a] = x - k as f64;
            }
        }
        let base = self.flat(c);
        let (gx, gy, gz) = (1.0 - f[0], 1.0 - f[1], 1.0 - f[2]);
        let index = [
            base,
            base + step[0],
            base + step[1],
            base + step[0] + step[1],
            base + step[2],
            base + step[0] + step[2],
            base + step[1] + step[2],
            base + step[0] + step[1] + step[2],
        ];
        let weight = [
            gx * gy * gz,
            f[0] * gy * gz,
            gx * f[1] * gz,
            f[0] * f[1] * gz,
            gx * gy * f[2],
            f[0] * gy * f[2],
            gx * f[1] * f[2],
            f[0] * f[1] * f[2],
        ];
        Ok((index, weight))
    }

    /// The trilinear cell: per axis `c = clamp(floor((p - min)/res), 0, n - 2)` and fraction
    /// `f = (p - min)/res - c` (so a query on the max face is valid, with `f = 1`).
    #[inline(always)]
    pub fn trilinear(&self, p: &Vector3) -> Result<TrilinearCell> {
        self.check_inside(p)?;
        let mut c = [0usize; 3];
        let mut c1 = [0usize; 3];
        let mut f = [0.0f64; 3];
        for a in 0..3 {
            let x = (p[a] - self.min[a]) / self.res;
            let n = self.dims[a];
            if n == 1 {
                c[a] = 0;
                c1[a] = 0;
                f[a] = 0.0;
            } else {
                // x >= -tolerance here: truncation is floor, or 0 for the tiny negative slack.
                let k = (x as usize).min(n - 2);
                c[a] = k;
                c1[a] = k + 1;
                f[a] = x - k as f64;
            }
        }
        let mut cell = TrilinearCell {
            index: [0; 8],
            weight: [0.0; 8],
            d_weight: [Vector3::zeros(); 8],
        };
        let inv = 1.0 / self.res;
        for corner in 0..8 {
            let bits = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
            let mut idx = [0usize; 3];
            let mut w1 = [0.0; 3];
            let mut dw1 = [0.0; 3];
            for a in 0..3 {
                if bits[a] == 1 {
                    idx[a] = c1[a];
                    w1[a] = f[a];
                    dw1[a] = inv;
                } else {
                    idx[a] = c[a];
                    w1[a] = 1.0 - f[a];
                    dw1[a] = -inv;
                }
                if self.dims[a] == 1 {
                    dw1[a] = 0.0;
                }
            }
            cell.index[corner] = self.flat(idx);
            cell.weight[corner] = w1[0] * w1[1] * w1[2];
            cell.d_weight[corner] = Vector3::new(
                dw1[0] * w1[1] * w1[2],
                w1[0] * dw1[1] * w1[2],
                w1[0] * w1[1] * dw1[2],
            );
        }
        Ok(cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_box_has_19_19_9_points() {
        let l = Lattice::new([-4.5, -4.5, -2.0], [4.5, 4.5, 2.0], 0.5).unwrap();
        assert_eq!(l.dims, [19, 19, 9]);
        assert_eq!(l.len(), 3249);
        assert_eq!(l.point([18, 18, 8]), Vector3::new(4.5, 4.5, 2.0));
        assert_eq!(l.unflat(l.flat([3, 7, 2])), [3, 7, 2]);
    }

    #[test]
    fn extent_not_a_multiple_of_res_is_refused() {
        assert!(Lattice::new([0.0; 3], [1.0, 1.0, 0.7], 0.5).is_err());
    }

    #[test]
    fn max_face_query_is_valid_and_outside_is_an_error() {
        let l = Lattice::new([0.0; 3], [2.0, 1.0, 1.0], 0.5).unwrap();
        let cell = l.trilinear(&Vector3::new(2.0, 1.0, 1.0)).unwrap();
        let w: f64 = cell.weight.iter().sum();
        assert!((w - 1.0).abs() < 1e-15);
        assert_eq!(cell.index[7], l.len() - 1);
        assert!((cell.weight[7] - 1.0).abs() < 1e-15);
        assert!(l.trilinear(&Vector3::new(2.1, 0.5, 0.5)).is_err());
        assert!(l.nearest(&Vector3::new(f64::NAN, 0.5, 0.5)).is_err());
        assert_eq!(
            l.nearest(&Vector3::new(0.25, 0.74, 0.76)).unwrap(),
            [1, 1, 2]
        );
    }
}
