//! Piecewise polynomial trajectories in the unconstrained formulation of Richter, Bry & Roy
//! (ISRR 2013 / 2016), as used for the initial guess and the parametrisation of the trajectory
//! optimisation of Sec. VI-B-2 of the paper.
//!
//! ## Conventions
//! - **Order** means the number of coefficients `N_c` (as in `mav_trajectory_generation`, which
//!   the original implementation used): position has order 10 (degree 9, minimum snap, `r = 4`),
//!   yaw has order 6 (degree 5, minimum acceleration, `r = 2`); see [`PolynomialSpec`].
//! - A segment `s` of duration `T_s` is stored in the **normalised time** `tau = (t - t_s) / T_s`
//!   in `[0, 1]`: `p(t) = sum_k c_k tau^k`, so `d^j p / dt^j = T_s^-j d^j p / d tau^j`. Keeping
//!   every segment on `[0, 1]` keeps `A` and `Q` well conditioned for any segment time.
//! - Each segment has `K = N_c / 2` **end derivatives** (orders `0 .. K-1`) at each of its two
//!   ends; `A_s` maps its coefficients to them, `d_s = A_s c_s`. Neighbouring segments share the
//!   end derivatives of their common vertex, so a trajectory is `C^(K-1)` at the joints
//!   (position: continuous up to snap; yaw: up to the yaw acceleration).
//! - The `(N+1) K` vertex derivatives are split into **fixed** `d_f` and **free** `d_p`, each in
//!   vertex-major, derivative-minor order. The selector `C` maps the segment end derivatives to
//!   `[d_f; d_p]` (`d_seg = C^T [d_f; d_p]`), and the cost
//!   `J = sum_s int_0^{T_s} (p^(r))^2 dt = c^T Q c = [d_f; d_p]^T R [d_f; d_p]` with
//!   `R = C A^-T Q A^-1 C^T`. Its unconstrained minimum over `d_p` is
//!   `d_p* = -R_pp^-1 R_fp^T d_f`.

use nalgebra::{DMatrix, DVector};

use crate::error::{PlanError, Result};

/// The order (number of coefficients) and the minimised derivative of one scalar dimension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PolynomialSpec {
    /// Number of coefficients `N_c` per segment (degree `N_c - 1`); must be even.
    pub n_coeffs: usize,
    /// The derivative `r` whose squared integral is minimised.
    pub derivative: usize,
}

impl PolynomialSpec {
    /// Position: order 10 (degree 9), minimum snap (`r = 4`), continuous up to snap.
    pub const POSITION: Self = Self {
        n_coeffs: 10,
        derivative: 4,
    };
    /// Yaw: order 6 (degree 5), minimum acceleration (`r = 2`), continuous up to acceleration.
    pub const YAW: Self = Self {
        n_coeffs: 6,
        derivative: 2,
    };

    /// `K = N_c / 2`: the end derivatives (orders `0 .. K-1`) shared at every vertex.
    pub fn n_end_derivatives(&self) -> usize {
        self.n_coeffs / 2
    }

    fn validate(&self) -> Result<()> {
        if self.n_coeffs < 2 || !self.n_coeffs.is_multiple_of(2) || self.n_coeffs > 20 {
            return Err(invalid(
                "polynomial order (coefficients)",
                self.n_coeffs,
                "must be even, in 2..=20",
            ));
        }
        if self.derivative == 0 || self.derivative >= self.n_coeffs {
            return Err(invalid(
                "minimised derivative r",
                self.derivative,
                "must be in 1..order",
            ));
        }
        Ok(())
    }
}

fn invalid(what: &str, value: impl ToString, why: &str) -> PlanError {
    PlanError::InvalidParameter {
        what: what.into(),
        value: value.to_string(),
        why: why.into(),
    }
}

/// `k! / (k - j)!` (0 for `j > k`).
fn falling(k: usize, j: usize) -> f64 {
    if j > k {
        return 0.0;
    }
    ((k - j + 1)..=k).fold(1.0, |a, v| a * v as f64)
}

/// The row `b` with `d^j/dtau^j sum_k c_k tau^k = b . c` at `tau`, for `n` coefficients.
pub fn basis(n: usize, tau: f64, j: usize) -> DVector<f64> {
    let mut b = DVector::zeros(n);
    for k in j..n {
        b[k] = falling(k, j) * tau.powi((k - j) as i32);
    }
    b
}

/// `A` of one segment in normalised time: rows `[d^j/dtau^j p(0), j < K; d^j/dtau^j p(1), j < K]`.
fn a_unit(n: usize) -> DMatrix<f64> {
    let k = n / 2;
    let mut a = DMatrix::zeros(n, n);
    for j in 0..k {
        a.row_mut(j).copy_from(&basis(n, 0.0, j).transpose());
        a.row_mut(k + j).copy_from(&basis(n, 1.0, j).transpose());
    }
    a
}

/// `Q` of one segment of duration `t`: `c^T Q c = int_0^t (d^r p / dt^r)^2 dt` for the
/// normalised-time coefficients `c`: `Q_il = t^(1-2r) i!/(i-r)! l!/(l-r)! / (i + l - 2r + 1)`.
pub fn cost_matrix(n: usize, r: usize, t: f64) -> DMatrix<f64> {
    let scale = t.powi(1 - 2 * r as i32);
    DMatrix::from_fn(n, n, |i, l| {
        if i < r || l < r {
            0.0
        } else {
            scale * falling(i, r) * falling(l, r) / (i + l - 2 * r + 1) as f64
        }
    })
}

/// One scalar dimension of a piecewise polynomial with some vertex derivatives fixed and the rest
/// free: the unconstrained QP of Richter et al. (see the module docs).
#[derive(Debug, Clone)]
pub struct UnconstrainedQp {
    spec: PolynomialSpec,
    times: Vec<f64>,
    /// For each vertex variable (vertex-major), its index in `[d_f; d_p]`.
    order: Vec<usize>,
    d_f: DVector<f64>,
    /// `L_f`, `L_p`: coefficients `c = L_f d_f + L_p d_p` (all segments stacked).
    l_f: DMatrix<f64>,
    l_p: DMatrix<f64>,
    r_fp: DMatrix<f64>,
    r_pp: DMatrix<f64>,
    r_ff: DMatrix<f64>,
    /// The selector `C` (rows `[d_f; d_p]`, columns segment end derivatives).
    c: DMatrix<f64>,
}

impl UnconstrainedQp {
    /// The QP for segments of durations `segment_times` (s, each > 0) and `N + 1` vertices, each
    /// a list of `K` derivatives (orders `0 .. K-1`), `Some(value)` fixed and `None` free.
    pub fn new(
        spec: PolynomialSpec,
        segment_times: &[f64],
        vertices: &[Vec<Option<f64>>],
    ) -> Result<Self> {
        spec.validate()?;
        let n_seg = segment_times.len();
        if n_seg == 0 {
            return Err(invalid("segments", 0, "need at least one"));
        }
        if let Some(t) = segment_times.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
            return Err(invalid("segment time", t, "must be finite and > 0"));
        }
        if vertices.len() != n_seg + 1 {
            return Err(invalid(
                "vertices",
                vertices.len(),
                "need one more than the segments",
            ));
        }
        let k = spec.n_end_derivatives();
        let n = spec.n_coeffs;
        if let Some(v) = vertices.iter().find(|v| v.len() != k) {
            return Err(invalid(
                "vertex derivatives",
                v.len(),
                "need N_c / 2 per vertex",
            ));
        }
        if vertices.iter().flatten().flatten().any(|x| !x.is_finite()) {
            return Err(invalid("fixed derivative", "non-finite", "must be finite"));
        }
        let n_vars = (n_seg + 1) * k;
        let fixed: Vec<usize> = (0..n_vars)
            .filter(|&i| vertices[i / k][i % k].is_some())
            .collect();
        let free: Vec<usize> = (0..n_vars)
            .filter(|&i| vertices[i / k][i % k].is_none())
            .collect();
        let n_f = fixed.len();
        let mut order = vec![0; n_vars];
        for (pos, &i) in fixed.iter().chain(&free).enumerate() {
            order[i] = pos;
        }
        let d_f = DVector::from_iterator(
            n_f,
            fixed.iter().map(|&i| vertices[i / k][i % k].unwrap_or(0.0)),
        );
        // C: [d_f; d_p] <- segment end derivatives (2K per segment).
        let mut c = DMatrix::zeros(n_vars, 2 * k * n_seg);
        for s in 0..n_seg {
            for e in 0..2 {
                for j in 0..k {
                    c[(order[(s + e) * k + j], s * 2 * k + e * k + j)] = 1.0;
                }
            }
        }
        // A^-1 (block diagonal) in physical derivatives: A_s = S_s A_unit, S_s = diag(T^-j).
        let a_inv_unit = a_unit(n)
            .try_inverse()
            .ok_or_else(|| invalid("polynomial order", n, "A is singular"))?;
        let mut a_inv = DMatrix::zeros(n * n_seg, 2 * k * n_seg);
        let mut q = DMatrix::zeros(n * n_seg, n * n_seg);
        for (s, &t) in segment_times.iter().enumerate() {
            let mut blk = a_inv_unit.clone();
            for col in 0..2 * k {
                let j = col % k;
                let f = t.powi(j as i32);
                blk.column_mut(col).scale_mut(f);
            }
            a_inv
                .view_mut((s * n, s * 2 * k), (n, 2 * k))
                .copy_from(&blk);
            q.view_mut((s * n, s * n), (n, n))
                .copy_from(&cost_matrix(n, spec.derivative, t));
        }
        // L = A^-1 C^T; R = L^T Q L = C A^-T Q A^-1 C^T.
        let l = &a_inv * c.transpose();
        let r = l.transpose() * &q * &l;
        let r = 0.5 * (&r + r.transpose());
        let n_p = free.len();
        Ok(Self {
            spec,
            times: segment_times.to_vec(),
            order,
            d_f,
            l_f: l.columns(0, n_f).into_owned(),
            l_p: l.columns(n_f, n_p).into_owned(),
            r_ff: r.view((0, 0), (n_f, n_f)).into_owned(),
            r_fp: r.view((0, n_f), (n_f, n_p)).into_owned(),
            r_pp: r.view((n_f, n_f), (n_p, n_p)).into_owned(),
            c,
        })
    }

    /// The dimension's spec.
    pub fn spec(&self) -> PolynomialSpec {
        self.spec
    }

    /// The segment durations (s).
    pub fn segment_times(&self) -> &[f64] {
        &self.times
    }

    /// Number of free derivatives `|d_p|`.
    pub fn n_free(&self) -> usize {
        self.l_p.ncols()
    }

    /// The fixed derivatives `d_f`.
    pub fn fixed(&self) -> &DVector<f64> {
        &self.d_f
    }

    /// The selector `C` (rows `[d_f; d_p]`, columns the segment end derivatives, `2K` per
    /// segment: start derivatives then end derivatives).
    pub fn selector(&self) -> &DMatrix<f64> {
        &self.c
    }

    /// The blocks `(R_ff, R_fp, R_pp)` of `R = C A^-T Q A^-1 C^T`.
    pub fn r_blocks(&self) -> (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>) {
        (&self.r_ff, &self.r_fp, &self.r_pp)
    }

    /// `L_p` (coefficients per unit free derivative, all segments stacked, `N_c` rows each) and
    /// the coefficients `c_0 = L_f d_f` of the fixed part: `c = c_0 + L_p d_p`.
    pub fn coefficient_map(&self) -> (DVector<f64>, &DMatrix<f64>) {
        (&self.l_f * &self.d_f, &self.l_p)
    }

    /// The closed-form optimum `d_p* = -R_pp^-1 R_fp^T d_f` (Cholesky); an error when `R_pp` is
    /// not positive definite (the free derivatives do not determine the cost).
    pub fn optimum_free(&self) -> Result<DVector<f64>> {
        if self.n_free() == 0 {
            return Ok(DVector::zeros(0));
        }
        let chol = self.r_pp.clone().cholesky().ok_or_else(|| {
            invalid(
                "free derivatives",
                self.n_free(),
                "R_pp is not positive definite",
            )
        })?;
        Ok(-chol.solve(&(self.r_fp.transpose() * &self.d_f)))
    }

    /// The stacked normalised-time coefficients `c = L_f d_f + L_p d_p`.
    pub fn coefficients(&self, d_p: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_len(d_p)?;
        Ok(&self.l_f * &self.d_f + &self.l_p * d_p)
    }

    /// The cost `J = [d_f; d_p]^T R [d_f; d_p]` (the integral of the squared `r`-th derivative).
    pub fn cost(&self, d_p: &DVector<f64>) -> Result<f64> {
        self.check_len(d_p)?;
        let rp = &self.r_pp * d_p;
        Ok(self.d_f.dot(&(&self.r_ff * &self.d_f))
            + 2.0 * self.d_f.dot(&(&self.r_fp * d_p))
            + d_p.dot(&rp))
    }

    /// `dJ / d d_p = 2 (R_fp^T d_f + R_pp d_p)`.
    pub fn cost_gradient(&self, d_p: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_len(d_p)?;
        Ok(2.0 * (self.r_fp.transpose() * &self.d_f + &self.r_pp * d_p))
    }

    /// All vertex derivatives (`[vertex][order]`) for the free derivatives `d_p`.
    pub fn vertex_values(&self, d_p: &DVector<f64>) -> Result<Vec<Vec<f64>>> {
        self.check_len(d_p)?;
        let k = self.spec.n_end_derivatives();
        let n_f = self.d_f.len();
        let all: Vec<f64> = self
            .order
            .iter()
            .map(|&o| if o < n_f { self.d_f[o] } else { d_p[o - n_f] })
            .collect();
        Ok(all.chunks(k).map(<[f64]>::to_vec).collect())
    }

    /// The free derivatives `d_p` read off full vertex values (`[vertex][order]`); the fixed
    /// entries of `values` are ignored.
    pub fn free_from_vertices(&self, values: &[Vec<f64>]) -> Result<DVector<f64>> {
        let k = self.spec.n_end_derivatives();
        if values.len() != self.times.len() + 1 || values.iter().any(|v| v.len() != k) {
            return Err(invalid(
                "vertex values",
                values.len(),
                "need N + 1 vertices of N_c / 2 derivatives",
            ));
        }
        let n_f = self.d_f.len();
        let mut d_p = DVector::zeros(self.n_free());
        for (i, &o) in self.order.iter().enumerate() {
            if o >= n_f {
                d_p[o - n_f] = values[i / k][i % k];
            }
        }
        Ok(d_p)
    }

    /// The piecewise polynomial for the free derivatives `d_p`.
    pub fn polynomial(&self, d_p: &DVector<f64>) -> Result<PiecewisePolynomial> {
        PiecewisePolynomial::new(
            self.times.clone(),
            self.spec.n_coeffs,
            self.coefficients(d_p)?,
        )
    }

    fn check_len(&self, d_p: &DVector<f64>) -> Result<()> {
        if d_p.len() != self.n_free() {
            return Err(invalid(
                "free derivatives",
                d_p.len(),
                &format!("expected {}", self.n_free()),
            ));
        }
        Ok(())
    }
}

/// A scalar piecewise polynomial in normalised time per segment (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewisePolynomial {
    times: Vec<f64>,
    starts: Vec<f64>,
    n_coeffs: usize,
    coeffs: DVector<f64>,
}

impl PiecewisePolynomial {
    /// From segment durations and stacked normalised-time coefficients (`N_c` per segment).
    pub fn new(times: Vec<f64>, n_coeffs: usize, coeffs: DVector<f64>) -> Result<Self> {
        if times.is_empty() || times.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(invalid(
                "segment times",
                format!("{times:?}"),
                "need >= 1, each finite and > 0",
            ));
        }
        if n_coeffs == 0 || coeffs.len() != n_coeffs * times.len() {
            return Err(invalid(
                "coefficients",
                coeffs.len(),
                "need N_c per segment",
            ));
        }
        let mut starts = Vec::with_capacity(times.len());
        let mut acc = 0.0;
        for t in &times {
            starts.push(acc);
            acc += t;
        }
        Ok(Self {
            times,
            starts,
            n_coeffs,
            coeffs,
        })
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.starts[self.starts.len() - 1] + self.times[self.times.len() - 1]
    }

    /// The segment durations.
    pub fn segment_times(&self) -> &[f64] {
        &self.times
    }

    /// The segment containing `t` (clamped to `[0, duration]`; a joint belongs to the later
    /// segment) and the normalised time in it.
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let t = t.clamp(0.0, self.duration());
        let s = self
            .starts
            .iter()
            .rposition(|&s0| s0 <= t)
            .unwrap_or(0)
            .min(self.times.len() - 1);
        (s, ((t - self.starts[s]) / self.times[s]).clamp(0.0, 1.0))
    }

    /// The `j`-th time derivative of segment `s` at normalised time `tau`.
    pub fn eval_segment(&self, s: usize, tau: f64, j: usize) -> f64 {
        let c = self.coeffs.rows(s * self.n_coeffs, self.n_coeffs);
        basis(self.n_coeffs, tau, j).dot(&c) * self.times[s].powi(-(j as i32))
    }

    /// The `j`-th time derivative at `t` (clamped to `[0, duration]`).
    pub fn eval(&self, t: f64, j: usize) -> f64 {
        let (s, tau) = self.locate(t);
        self.eval_segment(s, tau, j)
    }
}
