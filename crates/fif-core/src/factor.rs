//! Positional factors: the information factor `C_I = sum_i diag_6(v_p,i) I_i`
//! (eq. `general_info_pif`) and the trace factor `C_Tr = sum_i v_p,i Tr(I_i)`
//! (eq. `general_trace_pif`), computed at one position as matrix products.
//!
//! With the positional samples `S` (`N_v x L`, one column per admitted landmark), the packed
//! landmark FIMs `U` (`L x 21`) and the positional map `A` (identity, or `K^{-1}` for the GP),
//! `C_I = A (S U)` (`N_v x 21`) and `C_Tr = A (S tr)`: one GEMM per position, with `A` applied
//! once after the sum. Only the 21 unique entries of each symmetric 6x6 block are kept.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::fim::landmark_fim_packed;
use crate::predicate::LandmarkSelector;
use crate::sym6::{SYM6_LEN, trace};
use crate::visibility::{VisibilityApprox, VisibilityModel};
use crate::{Point3, Vector3};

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

/// Reusable buffers for [`positional_factor`] (one per worker thread).
#[derive(Debug, Clone)]
pub struct FactorScratch {
    samples: DMatrix<f64>,
    fims: DMatrix<f64>,
    traces: DVector<f64>,
    product: DMatrix<f64>,
}

impl FactorScratch {
    /// Buffers for up to `max_landmarks` landmarks with `model`.
    pub fn new(model: &VisibilityModel, max_landmarks: usize) -> Self {
        let n = model.len();
        let l = max_landmarks.max(1);
        Self {
            samples: DMatrix::zeros(n, l),
            fims: DMatrix::zeros(l, SYM6_LEN),
            traces: DVector::zeros(l),
            product: DMatrix::zeros(n, SYM6_LEN),
        }
    }
}

/// The positional factor of `kind` at `position` over the admitted `landmarks`, written row-major
/// (`N_v` rows of `kind.width()` numbers) into `out`. `inv_sigma2 = 1/sigma^2`.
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
    let n = model.len();
    debug_assert_eq!(out.len(), n * kind.width());
    if scratch.samples.ncols() < landmarks.len() {
        *scratch = FactorScratch::new(model, landmarks.len());
    }
    let mut l = 0;
    for (i, p) in landmarks.iter().enumerate() {
        if !selector.admits(position, i, p) {
            continue;
        }
        let d = p.coords - position;
        let norm = d.norm();
        if norm <= 0.0 {
            continue;
        }
        let u = d / norm;
        model.positional_samples(&u, scratch.samples.column_mut(l).as_mut_slice());
        let fim = landmark_fim_packed(position, p, inv_sigma2);
        match kind {
            FactorKind::Information => {
                for (j, v) in fim.iter().enumerate() {
                    scratch.fims[(l, j)] = *v;
                }
            }
            FactorKind::Trace => scratch.traces[l] = trace(&fim),
        }
        l += 1;
    }
    if l == 0 {
        out.fill(0.0);
        return;
    }
    let s = scratch.samples.columns(0, l);
    match kind {
        FactorKind::Information => {
            let u = scratch.fims.rows(0, l);
            scratch.product.gemm(1.0, &s, &u, 0.0);
            model.apply_positional_map(scratch.product.as_mut_slice(), SYM6_LEN);
            // column-major N_v x 21 -> row-major.
            for k in 0..n {
                for j in 0..SYM6_LEN {
                    out[k * SYM6_LEN + j] = scratch.product[(k, j)];
                }
            }
        }
        FactorKind::Trace => {
            let t = scratch.traces.rows(0, l);
            let mut o = DVector::zeros(n);
            o.gemv(1.0, &s, &t, 0.0);
            model.apply_positional_map(o.as_mut_slice(), 1);
            out.copy_from_slice(o.as_slice());
        }
    }
}
