//! GP regression of the sigmoid visibility over the sphere of optical axes (eq. `gp_vis_approx`).
//!
//! `v_gp(z) = K_z (K^s)^{-1} v^s`, with `K_z(g) = k(z, z_g)`, `K^s(i, j) = k(z_i, z_j) + noise
//! delta_ij`, the squared-exponential kernel on unit vectors
//! `k(a, b) = sigma_f^2 exp(-|a - b|^2 / (2 l^2))`, and `v^s_g = v_sig(z_g^T u)` (eq.
//! `sigmoid_vis_func`). So `v_r = K_z` and `v_p = (K^s)^{-1} v^s`: the positional samples are
//! `v^s` and the positional map is `(K^s)^{-1}`, applied through a Cholesky factorisation (never an
//! explicit inverse).

use nalgebra::{Cholesky, DMatrix, DMatrixViewMut, Dyn};
use serde::{Deserialize, Serialize};

use super::VisibilityApprox;
use super::sigmoid::sigmoid_visibility;
use crate::Vector3;
use crate::error::{FifError, Result};

/// Hyperparameters of the GP visibility, as in the JSON parameter file
/// `{"n_samples", "length_scale", "variance", "noise", "k_s", "hfov_deg"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GpParams {
    /// `N_s`, the number of golden-spiral sample axes.
    pub n_samples: usize,
    /// Kernel length scale `l`.
    pub length_scale: f64,
    /// Kernel variance `sigma_f^2`.
    pub variance: f64,
    /// Noise variance on the diagonal of `K^s` (the paper fixes 1e-10).
    pub noise: f64,
    /// Sigmoid steepness `k_s` (eq. `sigmoid_vis_func`; the paper uses 15).
    pub k_s: f64,
    /// `alpha` in degrees: HALF of the horizontal field of view (45 for the paper's camera).
    pub hfov_deg: f64,
    /// Where the numbers came from (free text; not used in computation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

const PROVISIONAL: [(usize, &str); 6] = [
    (30, include_str!("../../data/gp/gp_30.json")),
    (50, include_str!("../../data/gp/gp_50.json")),
    (70, include_str!("../../data/gp/gp_70.json")),
    (100, include_str!("../../data/gp/gp_100.json")),
    (120, include_str!("../../data/gp/gp_120.json")),
    (150, include_str!("../../data/gp/gp_150.json")),
];

impl GpParams {
    /// The shipped parameters for `N_s` in {30, 50, 70, 100, 120, 150} (files
    /// `crates/fif-core/data/gp/gp_N.json`; their `source` field says where they came from).
    pub fn shipped(n_samples: usize) -> Result<Self> {
        let text = PROVISIONAL
            .iter()
            .find(|(n, _)| *n == n_samples)
            .map(|(_, t)| *t)
            .ok_or_else(|| FifError::InvalidParameter {
                what: "GP n_samples".into(),
                value: n_samples.to_string(),
                why: "no shipped parameters; pass a parameter file (--gp-params). Shipped: 30, 50, 70, 100, 120, 150".into(),
            })?;
        Self::from_json(text, "shipped GP parameters")
    }

    /// Parses and validates the JSON parameter file text; `origin` names it in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<Self> {
        let p: Self = serde_json::from_str(text).map_err(|e| FifError::InvalidParameter {
            what: format!("GP parameter file {origin}"),
            value: String::new(),
            why: e.to_string(),
        })?;
        p.validate(origin)?;
        Ok(p)
    }

    /// Checks ranges: `n_samples >= 1`, positive finite `length_scale`, `variance`, `k_s`,
    /// non-negative `noise`, `hfov_deg` in (0, 180).
    pub fn validate(&self, origin: &str) -> Result<()> {
        let bad = |field: &str, v: String, why: &str| FifError::InvalidParameter {
            what: format!("{origin}: field {field}"),
            value: v,
            why: why.into(),
        };
        if !(1..=crate::limits::MAX_GP_SAMPLES).contains(&self.n_samples) {
            return Err(bad(
                "n_samples",
                self.n_samples.to_string(),
                &format!("must be in 1..={}", crate::limits::MAX_GP_SAMPLES),
            ));
        }
        for (f, v) in [
            ("length_scale", self.length_scale),
            ("variance", self.variance),
            ("k_s", self.k_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(f, v.to_string(), "must be finite and > 0"));
            }
        }
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return Err(bad(
                "noise",
                self.noise.to_string(),
                "must be finite and >= 0",
            ));
        }
        if !(self.hfov_deg > 0.0 && self.hfov_deg < 180.0) {
            return Err(bad(
                "hfov_deg",
                self.hfov_deg.to_string(),
                "half FoV must be in (0, 180) deg",
            ));
        }
        Ok(())
    }
}

/// The `N_s` golden-spiral unit vectors: for `g = 0..N_s-1`, `j = g + 1/2`, polar angle
/// `acos(1 - 2 j / N_s)` from +z and azimuth `pi (1 + sqrt 5) j`.
pub fn golden_spiral_axes(n: usize) -> Vec<Vector3> {
    let golden = std::f64::consts::PI * (1.0 + 5f64.sqrt());
    (0..n)
        .map(|g| {
            let j = g as f64 + 0.5;
            let polar = (1.0 - 2.0 * j / n as f64).acos();
            let az = golden * j;
            Vector3::new(az.cos() * polar.sin(), az.sin() * polar.sin(), polar.cos())
        })
        .collect()
}

/// The squared-exponential kernel on unit vectors.
#[inline(always)]
fn se_kernel(a: &Vector3, b: &Vector3, variance: f64, inv_2l2: f64) -> f64 {
    variance * crate::fastexp::exp(-(a - b).norm_squared() * inv_2l2)
}

/// GP visibility (eq. `gp_vis_approx`) with its factorised sample covariance.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(into = "GpParams", try_from = "GpParams")]
pub struct GpVisibility {
    params: GpParams,
    axes: Vec<Vector3>,
    /// The axes' coordinates, one array each (structure of arrays, for vectorised loops).
    soa: [Vec<f64>; 3],
    chol: Cholesky<f64, Dyn>,
    /// The Cholesky factor `L` (`K = L L^T`), row-major, for the row-oriented substitution of
    /// [`GpVisibility::solve_rows`].
    l_rows: Vec<f64>,
    /// `L^T`, row-major (row `i` holds column `i` of `L`), for the backward substitution.
    lt_rows: Vec<f64>,
    /// `1 / L_ii`.
    inv_diag: Vec<f64>,
    /// Whether the samples' sigmoids take their reciprocal by Newton's iteration (decided once,
    /// for the CPU it runs on: [`crate::simd::division_is_cheap`]).
    newton: bool,
    cos_alpha: f64,
    inv_2l2: f64,
}

impl From<GpVisibility> for GpParams {
    fn from(g: GpVisibility) -> Self {
        g.params
    }
}

impl TryFrom<GpParams> for GpVisibility {
    type Error = FifError;
    fn try_from(p: GpParams) -> Result<Self> {
        Self::new(p)
    }
}

/// The samples of one axis for the bearings `u` (eq. `sigmoid_vis_func`), into `col`; inlined
/// into the caller's dispatched (vectorised) code.
#[inline(always)]
fn sigmoid_column<const NEWTON: bool>(
    col: &mut [f64],
    [ax, ay, az]: [f64; 3],
    [ux, uy, uz]: [&[f64]; 3],
    cos_alpha: f64,
    k_s: f64,
    fma: bool,
) {
    let l = col.len();
    let (ux, uy, uz) = (&ux[..l], &uy[..l], &uz[..l]);
    for i in 0..l {
        col[i] = super::sigmoid::sigmoid_visibility_fused(
            ax * ux[i] + ay * uy[i] + az * uz[i],
            cos_alpha,
            k_s,
            fma,
            NEWTON,
        );
    }
}

impl GpVisibility {
    /// Builds the model: sample axes, `K^s` and its Cholesky factor. Fails when `K^s` is not
    /// positive definite (raise `noise` or `length_scale` is then the remedy; no silent jitter).
    pub fn new(params: GpParams) -> Result<Self> {
        params.validate("GP parameters")?;
        let axes = golden_spiral_axes(params.n_samples);
        let inv_2l2 = 1.0 / (2.0 * params.length_scale * params.length_scale);
        let n = axes.len();
        let k = DMatrix::from_fn(n, n, |i, j| {
            se_kernel(&axes[i], &axes[j], params.variance, inv_2l2)
                + if i == j { params.noise } else { 0.0 }
        });
        let chol = Cholesky::new(k).ok_or(FifError::GpNotPositiveDefinite {
            n_samples: params.n_samples,
            length_scale: params.length_scale,
            variance: params.variance,
            noise: params.noise,
        })?;
        let soa = [0, 1, 2].map(|c| axes.iter().map(|a| a[c]).collect::<Vec<f64>>());
        let lm = chol.l();
        let l_rows = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| lm[(i, j)])
            .collect();
        let lt_rows = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| lm[(j, i)])
            .collect();
        let inv_diag = (0..n).map(|i| 1.0 / lm[(i, i)]).collect();
        Ok(Self {
            cos_alpha: params.hfov_deg.to_radians().cos(),
            params,
            axes,
            soa,
            chol,
            l_rows,
            lt_rows,
            inv_diag,
            newton: !crate::simd::division_is_cheap(),
            inv_2l2,
        })
    }

    /// The shipped parameters for `n_samples` (see [`GpParams::shipped`]).
    pub fn shipped(n_samples: usize) -> Result<Self> {
        Self::new(GpParams::shipped(n_samples)?)
    }

    /// The hyperparameters.
    pub fn params(&self) -> &GpParams {
        &self.params
    }

    /// The sample axes `z_g`.
    pub fn axes(&self) -> &[Vector3] {
        &self.axes
    }

    /// Solves `K X = M` in place for a row-major `N_s x w` matrix `m` by forward and backward
    /// substitution with the Cholesky factor (`L Y = M`, then `L^T X = Y`); each step is a
    /// `w`-wide row operation, vectorised. The widths of the factors (21 for information, 1 for
    /// trace factors) run kernels of that fixed width with fused multiply-adds (the same
    /// substitution; round-off apart, the same result).
    pub fn solve_rows(&self, m: &mut [f64], w: usize) {
        match w {
            crate::sym6::SYM6_LEN => self.solve_rows_fixed::<{ crate::sym6::SYM6_LEN }>(m),
            1 => self.solve_rows_one(m),
            _ => self.solve_rows_any(m, w),
        }
    }

    /// [`GpVisibility::solve_rows`] for rows of `W` numbers: each row is held in `W` accumulators
    /// (registers) while the earlier rows are subtracted from it.
    fn solve_rows_fixed<const W: usize>(&self, m: &mut [f64]) {
        let n = self.axes.len();
        let (l, lt, inv) = (&self.l_rows, &self.lt_rows, &self.inv_diag);
        crate::simd::dispatch_fma(
            #[inline(always)]
            |fma| {
                let sub = |acc: f64, a: f64, b: f64| {
                    if fma {
                        (-a).mul_add(b, acc)
                    } else {
                        acc - a * b
                    }
                };
                for i in 0..n {
                    let (done, rest) = m.split_at_mut(i * W);
                    let row = &mut rest[..W];
                    let mut acc = [0.0; W];
                    acc.copy_from_slice(row);
                    for (j, &lij) in l[i * n..i * n + i].iter().enumerate() {
                        let src = &done[j * W..(j + 1) * W];
                        for c in 0..W {
                            acc[c] = sub(acc[c], lij, src[c]);
                        }
                    }
                    for c in 0..W {
                        row[c] = acc[c] * inv[i];
                    }
                }
                for i in (0..n).rev() {
                    let (head, tail) = m.split_at_mut((i + 1) * W);
                    let row = &mut head[i * W..];
                    let mut acc = [0.0; W];
                    acc.copy_from_slice(row);
                    for (k, &lji) in lt[i * n + i + 1..(i + 1) * n].iter().enumerate() {
                        let src = &tail[k * W..(k + 1) * W];
                        for c in 0..W {
                            acc[c] = sub(acc[c], lji, src[c]);
                        }
                    }
                    for c in 0..W {
                        row[c] = acc[c] * inv[i];
                    }
                }
            },
        )
    }

    /// [`GpVisibility::solve_rows`] for one column: each step is a dot product of a row of `L`
    /// (or of `L^T`) with the solved part.
    fn solve_rows_one(&self, m: &mut [f64]) {
        let n = self.axes.len();
        let (l, lt, inv) = (&self.l_rows, &self.lt_rows, &self.inv_diag);
        crate::simd::dispatch(
            #[inline(always)]
            || {
                for i in 0..n {
                    let d = crate::scalar::dot(&l[i * n..i * n + i], &m[..i]);
                    m[i] = (m[i] - d) * inv[i];
                }
                for i in (0..n).rev() {
                    let d = crate::scalar::dot(&lt[i * n + i + 1..(i + 1) * n], &m[i + 1..n]);
                    m[i] = (m[i] - d) * inv[i];
                }
            },
        )
    }

    /// [`GpVisibility::solve_rows`] for any width.
    fn solve_rows_any(&self, m: &mut [f64], w: usize) {
        let n = self.axes.len();
        let l = &self.l_rows;
        crate::simd::dispatch(
            #[inline(always)]
            || {
                for i in 0..n {
                    let (done, rest) = m.split_at_mut(i * w);
                    let row = &mut rest[..w];
                    for j in 0..i {
                        let lij = l[i * n + j];
                        let src = &done[j * w..(j + 1) * w];
                        for c in 0..w {
                            row[c] -= lij * src[c];
                        }
                    }
                    let inv = 1.0 / l[i * n + i];
                    for v in row.iter_mut() {
                        *v *= inv;
                    }
                }
                for i in (0..n).rev() {
                    let (head, tail) = m.split_at_mut((i + 1) * w);
                    let row = &mut head[i * w..];
                    for j in i + 1..n {
                        let lji = l[j * n + i];
                        let src = &tail[(j - i - 1) * w..(j - i) * w];
                        for c in 0..w {
                            row[c] -= lji * src[c];
                        }
                    }
                    let inv = 1.0 / l[i * n + i];
                    for v in row.iter_mut() {
                        *v *= inv;
                    }
                }
            },
        )
    }

    /// The sigmoid target `v_sig` for a bearing-axis cosine.
    pub fn target(&self, cos_theta: f64) -> f64 {
        sigmoid_visibility(cos_theta, self.cos_alpha, self.params.k_s)
    }
}

impl VisibilityApprox for GpVisibility {
    fn len(&self) -> usize {
        self.axes.len()
    }
    fn rotational(&self, z: &Vector3, out: &mut [f64]) {
        let n = self.axes.len();
        let (ax, ay, az) = (&self.soa[0][..n], &self.soa[1][..n], &self.soa[2][..n]);
        let out = &mut out[..n];
        let (var, s) = (self.params.variance, self.inv_2l2);
        crate::simd::dispatch_fma(
            #[inline(always)]
            |fma| {
                for g in 0..n {
                    let (dx, dy, dz) = (z.x - ax[g], z.y - ay[g], z.z - az[g]);
                    out[g] =
                        var * crate::fastexp::exp_fused(-(dx * dx + dy * dy + dz * dz) * s, fma);
                }
            },
        )
    }
    fn rotational_jacobian(&self, z: &Vector3, out: &mut [Vector3]) {
        for (o, a) in out.iter_mut().zip(&self.axes) {
            let k = se_kernel(z, a, self.params.variance, self.inv_2l2);
            *o = (z - a) * (-2.0 * self.inv_2l2 * k);
        }
    }
    fn positional_samples(&self, u: &Vector3, out: &mut [f64]) {
        let n = self.axes.len();
        let (ax, ay, az) = (&self.soa[0][..n], &self.soa[1][..n], &self.soa[2][..n]);
        let out = &mut out[..n];
        let (k_s, ca) = (self.params.k_s, self.cos_alpha);
        crate::simd::dispatch(
            #[inline(always)]
            || {
                for g in 0..n {
                    out[g] = sigmoid_visibility(ax[g] * u.x + ay[g] * u.y + az[g] * u.z, ca, k_s);
                }
            },
        )
    }
    fn positional_samples_batch(
        &self,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        out: &mut [f64],
        ld: usize,
    ) {
        let l = ux.len();
        let (uy, uz) = (&uy[..l], &uz[..l]);
        let (k_s, ca) = (self.params.k_s, self.cos_alpha);
        let newton = self.newton;
        crate::simd::dispatch_fma(
            #[inline(always)]
            |fma| {
                for g in 0..self.axes.len() {
                    let axis = [self.soa[0][g], self.soa[1][g], self.soa[2][g]];
                    let col = &mut out[g * ld..g * ld + l];
                    let u = [ux, uy, uz];
                    // The reciprocal's method is a constant in each copy of the loop.
                    if newton {
                        sigmoid_column::<true>(col, axis, u, ca, k_s, fma);
                    } else {
                        sigmoid_column::<false>(col, axis, u, ca, k_s, fma);
                    }
                }
            },
        )
    }
    fn positional_samples_jacobian(&self, u: &Vector3, out: &mut [Vector3]) {
        let (k_s, ca) = (self.params.k_s, self.cos_alpha);
        for (o, a) in out.iter_mut().zip(&self.axes) {
            let s = sigmoid_visibility(a.dot(u), ca, k_s);
            *o = a * (k_s * s * (1.0 - s));
        }
    }
    fn apply_positional_map_rows(&self, data: &mut [f64], width: usize) {
        self.solve_rows(data, width);
    }
    fn apply_positional_map(&self, data: &mut [f64], cols: usize) {
        let n = self.axes.len();
        let mut view = DMatrixViewMut::from_slice(data, n, cols);
        self.chol.solve_mut(&mut view);
    }
    fn name(&self) -> String {
        format!("gp:{}", self.params.n_samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_spiral_is_unit_and_spread() {
        let axes = golden_spiral_axes(70);
        assert!(axes.iter().all(|a| (a.norm() - 1.0).abs() < 1e-14));
        let mean: Vector3 = axes.iter().sum::<Vector3>() / 70.0;
        assert!(mean.norm() < 0.05, "{mean}");
    }

    #[test]
    fn gp_interpolates_its_own_samples() {
        for n in [30, 70, 150] {
            let gp = GpVisibility::shipped(n).unwrap();
            let u = Vector3::new(0.2, -0.3, 0.9).normalize();
            let mut s = vec![0.0; n];
            gp.positional_samples(&u, &mut s);
            for (g, z) in gp.axes().iter().enumerate() {
                let v = gp.visibility(z, &u);
                assert!((v - s[g]).abs() < 1e-6, "N_s={n} g={g}: {v} vs {}", s[g]);
            }
        }
    }

    #[test]
    fn row_solve_equals_cholesky_solve() {
        for w in [21, 1, 3] {
            row_solve_of_width(w);
        }
    }

    #[test]
    fn the_fixed_width_solves_equal_the_general_one_to_round_off() {
        for n in [30, 70, 150] {
            let gp = GpVisibility::shipped(n).unwrap();
            for w in [21, 1] {
                let m: Vec<f64> = (0..n * w)
                    .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
                    .collect();
                let (mut fast, mut slow) = (m.clone(), m.clone());
                gp.solve_rows(&mut fast, w);
                gp.solve_rows_any(&mut slow, w);
                let scale = slow.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let worst = fast
                    .iter()
                    .zip(&slow)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                assert!(
                    worst <= 1e-12 * scale,
                    "N_s={n} w={w}: {worst:e} of {scale:e}"
                );
            }
        }
    }

    fn row_solve_of_width(w: usize) {
        let gp = GpVisibility::shipped(50).unwrap();
        let m: Vec<f64> = (0..50 * w)
            .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
            .collect();
        let mut rows = m.clone();
        gp.solve_rows(&mut rows, w);
        // column-major copy through the nalgebra path
        let mut cols: Vec<f64> = (0..w)
            .flat_map(|c| (0..50).map(move |r| (r, c)))
            .map(|(r, c)| m[r * w + c])
            .collect();
        gp.apply_positional_map(&mut cols, w);
        for r in 0..50 {
            for c in 0..w {
                let (a, b) = (rows[r * w + c], cols[c * 50 + r]);
                assert!(
                    (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                    "{r} {c}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn gp_rotational_jacobian_matches_finite_differences() {
        let gp = GpVisibility::shipped(30).unwrap();
        let z = Vector3::new(0.1, 0.7, -0.4);
        let mut j = vec![Vector3::zeros(); 30];
        gp.rotational_jacobian(&z, &mut j);
        let h = 1e-6;
        for i in 0..3 {
            let mut e = Vector3::zeros();
            e[i] = h;
            let (mut a, mut b) = (vec![0.0; 30], vec![0.0; 30]);
            gp.rotational(&(z + e), &mut a);
            gp.rotational(&(z - e), &mut b);
            for g in 0..30 {
                assert!(((a[g] - b[g]) / (2.0 * h) - j[g][i]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn bad_parameter_file_names_the_field() {
        let e = GpParams::from_json(
            r#"{"n_samples":30,"length_scale":-1,"variance":0.1,"noise":1e-10,"k_s":15,"hfov_deg":45}"#,
            "gp.json",
        )
        .unwrap_err();
        assert!(e.to_string().contains("length_scale"), "{e}");
    }
}
