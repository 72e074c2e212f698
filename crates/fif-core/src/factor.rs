//! Positional factors: the information factor `C_I = sum_i diag_6(v_p,i) I_i`
//! (eq. `general_info_pif`) and the trace factor `C_Tr = sum_i v_p,i Tr(I_i)`
//! (eq. `general_trace_pif`), computed at one position as matrix products.
//!
//! With the positional samples `S` (`L x N_v`, one row per admitted landmark), the packed
//! landmark FIMs `U` (`L x 21`) and the positional map `A` (identity, or `K^{-1}` for the GP),
//! `C_I = A (S^T U)` (`N_v x 21`) and `C_Tr = A (S^T tr)`: one GEMM per position, with `A` applied
//! once after the sum. Only the 21 unique entries of each symmetric 6x6 block are kept. The
//! samples and FIMs are computed in batches over landmarks (vectorised across landmarks).

use nalgebra::{DMatrix, DMatrixView};
use serde::{Deserialize, Serialize};

use crate::fim::{landmark_fim_traces_batch, landmark_fims_batch};
use crate::predicate::LandmarkSelector;
use crate::sym6::SYM6_LEN;
use crate::visibility::{VisibilityApprox, VisibilityModel};
use crate::{Point3, Vector3};

/// Below this many admitted landmarks the information factor is accumulated as outer products
/// whatever `N_v` (a GEMM with so few inner columns gains nothing).
///
/// It also keeps us off a memory-safety bug: nalgebra 0.35's `gemm` hands any product with a
/// dimension of 5 or less to a GEMV fallback whose `axcpy` loops over the *memory span* of a
/// strided column instead of its length (dimforge/nalgebra#1616), reading and writing past the
/// buffer. Our `S^T` view is strided, so such a product corrupted the heap (a SIGSEGV on the
/// warehouse's sparse lattice points). On the GEMM path every dimension is above 5.
pub const GEMM_MIN_LANDMARKS: usize = 8;

/// nalgebra's `SMALL_DIM`: products with a dimension at or below it take the faulty fallback.
const NALGEBRA_SMALL_DIM: usize = 5;
const _: () = assert!(
    GEMM_MIN_LANDMARKS >= NALGEBRA_SMALL_DIM
        && OUTER_PRODUCT_MAX_COMPONENTS >= NALGEBRA_SMALL_DIM
        && SYM6_LEN > NALGEBRA_SMALL_DIM
);

/// Which positional factor a field stores.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FactorKind {
    /// `PositionalInfoFactor`: eq. `general_info_pif`, `N_v x 21` numbers per position; recovers
    /// the full FIM.
    Information,
    /// `TraceFactor`: eq. `general_trace_pif`, `N_v` numbers per position; recovers only the trace.
    Trace,
}

impl FactorKind {
    /// Numbers per visibility component: 21 (packed 6x6) or 1.
    pub fn width(self) -> usize {
        match self {
            Self::Information => SYM6_LEN,
            Self::Trace => 1,
        }
    }
}

/// Up to this many visibility components, the information factor is accumulated landmark by
/// landmark as outer products `C += s_i (x) I_i` (vectorised, `C` stays in L1); above it, one
/// GEMM per position (packing the operands costs as much as multiplying them for small `N_v`).
pub const OUTER_PRODUCT_MAX_COMPONENTS: usize = 24;

/// Most landmarks a [`FactorScratch`] holds at once. A position that admits more is processed in
/// chunks of this many (in landmark order), so the scratch per worker thread is bounded
/// (`FACTOR_CHUNK * (N_v + 28) * 8` bytes: 13 MB for G-I-70) whatever the landmark count. Up to
/// this many admitted landmarks the result is bit-identical to a single pass; beyond it, the GEMM
/// path sums chunk products (equal within rounding).
pub const FACTOR_CHUNK: usize = 1 << 14;

/// The precision of the build's GEMM `S^T U` (the information factor above
/// [`OUTER_PRODUCT_MAX_COMPONENTS`] components; the outer-product and trace paths stay f64).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GemmPrecision {
    /// f64 throughout (the default).
    #[default]
    F64,
    /// The samples and landmark FIMs are rounded to f32 and multiplied in f32 (twice the
    /// numbers per vector register); each chunk's product is added into an f64 sum, and the
    /// positional map (the GP's `K^{-1}`) is applied in f64.
    F32,
}

/// The f32 operands and product of a [`GemmPrecision::F32`] GEMM.
#[derive(Debug, Clone)]
struct GemmF32 {
    samples: Vec<f32>,
    fims: Vec<f32>,
    product: DMatrix<f32>,
}

/// Reusable buffers for [`positional_factor`] (one per worker thread).
#[derive(Debug, Clone)]
pub struct FactorScratch {
    ld: usize,
    p: [Vec<f64>; 3],
    u: [Vec<f64>; 3],
    samples: Vec<f64>,
    fims: Vec<f64>,
    traces: Vec<f64>,
    product: DMatrix<f64>,
    f32_gemm: Option<GemmF32>,
}

impl FactorScratch {
    /// Buffers for `max_landmarks` landmarks (at most [`FACTOR_CHUNK`]) with `model`.
    pub fn new(model: &VisibilityModel, max_landmarks: usize) -> Self {
        Self::with_capacity(model, max_landmarks.min(FACTOR_CHUNK))
    }

    /// Landmarks per chunk.
    pub fn capacity(&self) -> usize {
        self.ld
    }

    /// Buffers for exactly `capacity` landmarks per chunk (tests use small chunks).
    pub fn with_capacity(model: &VisibilityModel, capacity: usize) -> Self {
        let n = model.len();
        let ld = capacity.max(1);
        Self {
            ld,
            p: std::array::from_fn(|_| vec![0.0; ld]),
            u: std::array::from_fn(|_| vec![0.0; ld]),
            samples: vec![0.0; ld * n],
            fims: vec![0.0; ld * SYM6_LEN],
            traces: vec![0.0; ld],
            product: DMatrix::zeros(n, SYM6_LEN),
            f32_gemm: None,
        }
    }

    /// These buffers with the GEMM in `precision`.
    pub fn with_gemm(mut self, precision: GemmPrecision) -> Self {
        let n = self.product.nrows();
        self.f32_gemm = match precision {
            GemmPrecision::F64 => None,
            GemmPrecision::F32 => Some(GemmF32 {
                samples: vec![0.0; self.ld * n],
                fims: vec![0.0; self.ld * SYM6_LEN],
                product: DMatrix::zeros(n, SYM6_LEN),
            }),
        };
        self
    }

    /// The precision of this scratch's GEMM.
    pub fn gemm(&self) -> GemmPrecision {
        match self.f32_gemm {
            None => GemmPrecision::F64,
            Some(_) => GemmPrecision::F32,
        }
    }
}

/// The positional factor of `kind` at `position` over the admitted `landmarks`, written row-major
/// (`N_v` rows of `kind.width()` numbers) into `out`. `inv_sigma2 = 1/sigma^2`. Landmarks closer
/// than [`crate::limits::MIN_LANDMARK_DISTANCE`] to `position` contribute nothing. The admitted
/// landmarks are processed in chunks of the scratch's capacity (see [`FACTOR_CHUNK`]).
pub fn positional_factor<P: LandmarkSelector + ?Sized>(
    model: &VisibilityModel,
    kind: FactorKind,
    position: &Vector3,
    landmarks: &[Point3],
    selector: &P,
    inv_sigma2: f64,
    scratch: &mut FactorScratch,
    out: &mut [f64],
) {
    positional_factor_clocked(
        model,
        kind,
        position,
        landmarks,
        selector,
        inv_sigma2,
        scratch,
        out,
        &mut NoClock,
    );
}

/// The phases of [`positional_factor`], in the order it runs them (what [`PhaseClock`] is told).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The landmark selection and the bearings of the admitted landmarks.
    Select,
    /// The positional samples `S` (the GP's sigmoids, one `exp` each; eq. `sigmoid_vis_func`).
    Samples,
    /// The landmark FIMs `U` (or their traces).
    Fims,
    /// The product `S^T U` (or `S^T tr`, or the outer products).
    Product,
    /// The positional map `A` (the GP's `K^{-1}`, two triangular solves).
    Map,
}

impl Phase {
    /// Every phase, in order.
    pub const ALL: [Phase; 5] = [
        Phase::Select,
        Phase::Samples,
        Phase::Fims,
        Phase::Product,
        Phase::Map,
    ];

    /// `select`, `samples`, `fims`, `product`, `map`.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Select => "select",
            Phase::Samples => "samples",
            Phase::Fims => "fims",
            Phase::Product => "product",
            Phase::Map => "map",
        }
    }
}

/// Told when a phase of [`positional_factor_clocked`] ends (the time since the previous call
/// belongs to it).
pub trait PhaseClock {
    /// The phase that just ended.
    fn lap(&mut self, phase: Phase);
}

/// A clock that keeps nothing (what [`positional_factor`] runs with).
pub struct NoClock;

impl PhaseClock for NoClock {
    #[inline(always)]
    fn lap(&mut self, _: Phase) {}
}

/// [`positional_factor`] telling `clock` where each phase ends (the same result, bit for bit).
pub fn positional_factor_clocked<P: LandmarkSelector + ?Sized, C: PhaseClock>(
    model: &VisibilityModel,
    kind: FactorKind,
    position: &Vector3,
    landmarks: &[Point3],
    selector: &P,
    inv_sigma2: f64,
    scratch: &mut FactorScratch,
    out: &mut [f64],
    clock: &mut C,
) {
    let n = model.len();
    debug_assert_eq!(out.len(), n * kind.width());
    if scratch.product.nrows() != n {
        let gemm = scratch.gemm();
        *scratch = FactorScratch::with_capacity(model, scratch.ld).with_gemm(gemm);
    }
    out.fill(0.0);
    let mut acc = ChunkSums::default();
    let mut l = 0;
    for (i, p) in landmarks.iter().enumerate() {
        if !selector.admits(position, i, p) {
            continue;
        }
        let d = p.coords - position;
        if !crate::limits::far_enough(d.norm_squared()) {
            continue;
        }
        for a in 0..3 {
            scratch.p[a][l] = p[a];
        }
        l += 1;
        if l == scratch.ld {
            clock.lap(Phase::Select);
            add_chunk(
                model, kind, position, inv_sigma2, scratch, l, out, &mut acc, clock,
            );
            l = 0;
        }
    }
    clock.lap(Phase::Select);
    if l > 0 {
        add_chunk(
            model, kind, position, inv_sigma2, scratch, l, out, &mut acc, clock,
        );
    }
    if acc.gemm {
        let dst = |k: usize, j: usize| k * SYM6_LEN + j;
        for k in 0..n {
            for j in 0..SYM6_LEN {
                let v = scratch.product[(k, j)];
                // A lone GEMM is copied (bit-identical to a single pass, signed zeros included).
                out[dst(k, j)] = if acc.outer { out[dst(k, j)] + v } else { v };
            }
        }
        clock.lap(Phase::Product);
    }
    if acc.gemm || acc.outer || acc.trace {
        model.apply_positional_map_rows(out, kind.width());
    }
    clock.lap(Phase::Map);
}

/// Which accumulators a position's chunks used.
#[derive(Default)]
struct ChunkSums {
    /// Outer products were added into `out`.
    outer: bool,
    /// `scratch.product` holds a GEMM sum.
    gemm: bool,
    /// Trace dot products were added into `out`.
    trace: bool,
}

/// The unit bearings `u = (p - t) / |p - t|` of the first `l` gathered landmarks, vectorised
/// across landmarks.
fn bearings(t: &Vector3, p: &[Vec<f64>; 3], u: &mut [Vec<f64>; 3], l: usize) {
    let [px, py, pz] = p;
    let [ux, uy, uz] = u;
    let (px, py, pz) = (&px[..l], &py[..l], &pz[..l]);
    let (ux, uy, uz) = (&mut ux[..l], &mut uy[..l], &mut uz[..l]);
    crate::simd::dispatch(
        #[inline(always)]
        || {
            for i in 0..l {
                let (dx, dy, dz) = (px[i] - t.x, py[i] - t.y, pz[i] - t.z);
                let norm = (dx * dx + dy * dy + dz * dz).sqrt();
                ux[i] = dx / norm;
                uy[i] = dy / norm;
                uz[i] = dz / norm;
            }
        },
    );
}

/// Adds the (unmapped) factor of the `l` gathered landmarks in `scratch` to the accumulators.
fn add_chunk<C: PhaseClock>(
    model: &VisibilityModel,
    kind: FactorKind,
    position: &Vector3,
    inv_sigma2: f64,
    scratch: &mut FactorScratch,
    l: usize,
    out: &mut [f64],
    acc: &mut ChunkSums,
    clock: &mut C,
) {
    let n = model.len();
    let ld = scratch.ld;
    bearings(position, &scratch.p, &mut scratch.u, l);
    clock.lap(Phase::Select);
    let [px, py, pz] = &scratch.p;
    let [ux, uy, uz] = &scratch.u;
    model.positional_samples_batch(&ux[..l], &uy[..l], &uz[..l], &mut scratch.samples, ld);
    clock.lap(Phase::Samples);
    match kind {
        // Few admitted landmarks: the outer products too (see `GEMM_MIN_LANDMARKS` for the
        // nalgebra bug this also avoids, and tests/regression_few_admitted_landmarks.rs).
        FactorKind::Information if n <= OUTER_PRODUCT_MAX_COMPONENTS || l <= GEMM_MIN_LANDMARKS => {
            let samples = &scratch.samples;
            crate::simd::dispatch(
                #[inline(always)]
                || {
                    for i in 0..l {
                        let p = Point3::new(px[i], py[i], pz[i]);
                        let f = crate::fim::landmark_fim_packed(position, &p, inv_sigma2);
                        for k in 0..n {
                            let s = samples[k * ld + i];
                            let row = &mut out[k * SYM6_LEN..(k + 1) * SYM6_LEN];
                            for j in 0..SYM6_LEN {
                                row[j] += s * f[j];
                            }
                        }
                    }
                },
            );
            clock.lap(Phase::Product);
            acc.outer = true;
        }
        FactorKind::Information => {
            landmark_fims_batch(
                position,
                &px[..l],
                &py[..l],
                &pz[..l],
                inv_sigma2,
                &mut scratch.fims,
                ld,
            );
            clock.lap(Phase::Fims);
            match &mut scratch.f32_gemm {
                None => {
                    // S^T as an N_v x l view of the l x N_v column-major samples; U as l x 21.
                    let st = DMatrixView::from_slice_with_strides(&scratch.samples, n, l, ld, 1);
                    let u = DMatrixView::from_slice_with_strides(&scratch.fims, l, SYM6_LEN, 1, ld);
                    let beta = if acc.gemm { 1.0 } else { 0.0 };
                    scratch.product.gemm(1.0, &st, &u, beta);
                }
                Some(g) => {
                    for (d, v) in g.samples.iter_mut().zip(&scratch.samples) {
                        *d = *v as f32;
                    }
                    for (d, v) in g.fims.iter_mut().zip(&scratch.fims) {
                        *d = *v as f32;
                    }
                    let st = DMatrixView::from_slice_with_strides(&g.samples, n, l, ld, 1);
                    let u = DMatrixView::from_slice_with_strides(&g.fims, l, SYM6_LEN, 1, ld);
                    g.product.gemm(1.0, &st, &u, 0.0);
                    // The chunks are summed in f64.
                    for (d, v) in scratch.product.iter_mut().zip(g.product.iter()) {
                        *d = if acc.gemm {
                            *d + f64::from(*v)
                        } else {
                            f64::from(*v)
                        };
                    }
                }
            }
            clock.lap(Phase::Product);
            acc.gemm = true;
        }
        FactorKind::Trace => {
            landmark_fim_traces_batch(
                position,
                &px[..l],
                &py[..l],
                &pz[..l],
                inv_sigma2,
                &mut scratch.traces,
            );
            clock.lap(Phase::Fims);
            let t = &scratch.traces[..l];
            for (g, o) in out.iter_mut().enumerate() {
                *o += crate::scalar::dot(&scratch.samples[g * ld..g * ld + l], t);
            }
            clock.lap(Phase::Product);
            acc.trace = true;
        }
    }
}
