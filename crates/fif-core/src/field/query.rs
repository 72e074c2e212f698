//! Queries of a built field: nearest lattice point or trilinear interpolation of the factors over
//! the 8 surrounding points (equal to interpolating the FIMs, the query being linear in the
//! factors), recovering `I = V_I(R) C_I(t)` (eqs. `fim_separation`, `general_info_query`) or
//! `Tr(I) = V_Tr(R) C_Tr(t)` (eq. `fim_trace_separation`), with analytic gradients.
//!
//! The arithmetic is written once, over a [`FactorSource`]: where the factors of the query's
//! lattice points are. A dense box ([`Field`]) and a block-sparse field
//! ([`super::BlockField`]) are two sources behind the same queries.

use super::{FactorScalar, Field};
use crate::Vector3;
use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::information_map::{FimWithGradient, MetricValue, with_buffers};
use crate::pose::Pose;
use crate::rotational::RotationalTerms;
use crate::sym6::{SYM6_INDEX, SYM6_LEN, Sym6, unpack};
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// How a field is queried between lattice points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QueryAt {
    /// The lattice point `floor((p - min)/res + 0.5)`: piecewise constant in position (its
    /// position gradient is zero).
    Nearest,
    /// Trilinear interpolation over the cell `clamp(floor((p - min)/res), 0, n - 2)`.
    Trilinear,
}

/// The 8 corners of a trilinear cell: their factors, weights and weight derivatives (x fastest).
pub type CornerFactors<'a, S> = ([&'a [S]; 8], [f64; 8], [Vector3; 8]);

/// Where the factors of a query's lattice points are.
pub trait FactorSource<S: FactorScalar> {
    /// The visibility model.
    fn model(&self) -> &VisibilityModel;
    /// Information or trace factors.
    fn kind(&self) -> FactorKind;
    /// The factors of the lattice point nearest to `p`.
    fn nearest_factors(&self, p: &Vector3) -> Result<&[S]>;
    /// The factors and weights of the 8 corners of the trilinear cell of `p`.
    fn trilinear_factors(&self, p: &Vector3) -> Result<([&[S]; 8], [f64; 8])>;
    /// As [`FactorSource::trilinear_factors`], with the weights' position derivatives.
    fn trilinear_factors_with_gradient(&self, p: &Vector3) -> Result<CornerFactors<'_, S>>;
}

impl<S: FactorScalar> FactorSource<S> for Field<S> {
    fn model(&self) -> &VisibilityModel {
        &self.model
    }
    fn kind(&self) -> FactorKind {
        self.kind
    }
    #[inline(always)]
    fn nearest_factors(&self, p: &Vector3) -> Result<&[S]> {
        let i = self.lattice.nearest(p)?;
        Ok(self.factors_at(self.lattice.flat(i)))
    }
    #[inline(always)]
    fn trilinear_factors(&self, p: &Vector3) -> Result<([&[S]; 8], [f64; 8])> {
        let (index, weight) = self.lattice.trilinear_weights(p)?;
        Ok((index.map(|k| self.factors_at(k)), weight))
    }
    fn trilinear_factors_with_gradient(&self, p: &Vector3) -> Result<CornerFactors<'_, S>> {
        let cell = self.lattice.trilinear(p)?;
        Ok((
            cell.index.map(|k| self.factors_at(k)),
            cell.weight,
            cell.d_weight,
        ))
    }
}

/// `acc += scale * sum_k r_k C_k` over an information factor `c`.
#[inline(always)]
fn contract_info<S: FactorScalar>(c: &[S], r: &[f64], scale: f64, acc: &mut Sym6) {
    for (k, row) in c.chunks_exact(SYM6_LEN).enumerate() {
        let s = scale * r[k];
        for j in 0..SYM6_LEN {
            acc[j] += s * row[j].to_f64();
        }
    }
}

/// `scale * sum_k r_k Tr(C_k)` from the diagonal of an information factor `c`.
#[inline(always)]
fn contract_info_trace<S: FactorScalar>(c: &[S], r: &[f64], scale: f64) -> f64 {
    let mut acc = [0.0; 4];
    for (k, row) in c.chunks_exact(SYM6_LEN).enumerate() {
        let mut t = 0.0;
        for d in 0..6 {
            t += row[SYM6_INDEX[d][d]].to_f64();
        }
        acc[k % 4] += r[k] * t;
    }
    scale * ((acc[0] + acc[1]) + (acc[2] + acc[3]))
}

/// `scale * Tr(sum_k r_k C_k)` of a factor `c` of either kind.
#[inline(always)]
fn trace_contraction<S: FactorScalar>(kind: FactorKind, c: &[S], r: &[f64], scale: f64) -> f64 {
    match kind {
        FactorKind::Information => contract_info_trace(c, r, scale),
        FactorKind::Trace => scale * crate::scalar::dot(c, r),
    }
}

pub(crate) fn require_information(kind: FactorKind) -> Result<()> {
    match kind {
        FactorKind::Information => Ok(()),
        FactorKind::Trace => Err(FifError::Unsupported(
            "a trace field (eq. general_trace_pif) stores only the trace; it has no full FIM, det or smallest eigenvalue".into(),
        )),
    }
}

/// The packed FIM at `pose` from `src` (eq. `general_info_query`).
pub(crate) fn info_packed<S: FactorScalar, F: FactorSource<S> + ?Sized>(
    src: &F,
    at: QueryAt,
    pose: &Pose,
) -> Result<Sym6> {
    let t = pose.translation;
    let z = pose.optical_axis();
    with_buffers(src.model().len(), |r| {
        src.model().rotational(&z, r);
        let mut acc = [0.0; SYM6_LEN];
        match at {
            QueryAt::Nearest => contract_info(src.nearest_factors(&t)?, r, 1.0, &mut acc),
            QueryAt::Trilinear => {
                let (corners, weight) = src.trilinear_factors(&t)?;
                for c in 0..8 {
                    if weight[c] != 0.0 {
                        contract_info(corners[c], r, weight[c], &mut acc);
                    }
                }
            }
        }
        Ok(acc)
    })
}

fn corners<'a, S: FactorScalar, F: FactorSource<S> + ?Sized>(
    src: &'a F,
    at: QueryAt,
    t: &Vector3,
) -> Result<(usize, CornerFactors<'a, S>)> {
    match at {
        QueryAt::Nearest => {
            let c = src.nearest_factors(t)?;
            Ok((1, ([c; 8], [1.0; 8], [Vector3::zeros(); 8])))
        }
        QueryAt::Trilinear => Ok((8, src.trilinear_factors_with_gradient(t)?)),
    }
}

/// The FIM and its gradients at `pose` from `src`.
pub(crate) fn fim_with_gradient<S: FactorScalar, F: FactorSource<S> + ?Sized>(
    src: &F,
    at: QueryAt,
    pose: &Pose,
) -> Result<FimWithGradient> {
    require_information(src.kind())?;
    let t = pose.translation;
    let RotationalTerms {
        rotational: r,
        dtheta_rotational: rt,
    } = RotationalTerms::new(src.model(), &pose.optical_axis());
    let mut fim = [0.0; SYM6_LEN];
    let mut dp = [[0.0; SYM6_LEN]; 3];
    let mut dr = [[0.0; SYM6_LEN]; 3];
    let (n, (c, w, dw)) = corners(src, at, &t)?;
    for k in 0..n {
        let mut base = [0.0; SYM6_LEN];
        contract_info(c[k], &r, 1.0, &mut base);
        for i in 0..SYM6_LEN {
            fim[i] += w[k] * base[i];
            for j in 0..3 {
                dp[j][i] += dw[k][j] * base[i];
            }
        }
        for j in 0..3 {
            contract_info(c[k], &rt[j], w[k], &mut dr[j]);
        }
    }
    Ok(FimWithGradient {
        fim: unpack(&fim),
        dt_wc: [unpack(&dp[0]), unpack(&dp[1]), unpack(&dp[2])],
        dtheta: [unpack(&dr[0]), unpack(&dr[1]), unpack(&dr[2])],
    })
}

/// `Tr(I)` at `pose` from `src` (eq. `fim_trace_separation`).
pub(crate) fn trace<S: FactorScalar, F: FactorSource<S> + ?Sized>(
    src: &F,
    at: QueryAt,
    pose: &Pose,
) -> Result<f64> {
    let t = pose.translation;
    let z = pose.optical_axis();
    let kind = src.kind();
    with_buffers(src.model().len(), |r| {
        src.model().rotational(&z, r);
        match at {
            QueryAt::Nearest => Ok(trace_contraction(kind, src.nearest_factors(&t)?, r, 1.0)),
            QueryAt::Trilinear => {
                let (corners, weight) = src.trilinear_factors(&t)?;
                let mut acc = 0.0;
                for c in 0..8 {
                    if weight[c] != 0.0 {
                        acc += trace_contraction(kind, corners[c], r, weight[c]);
                    }
                }
                Ok(acc)
            }
        }
    })
}

/// `Tr(I)` and its gradients at `pose` from `src`.
pub(crate) fn trace_with_gradient<S: FactorScalar, F: FactorSource<S> + ?Sized>(
    src: &F,
    at: QueryAt,
    pose: &Pose,
) -> Result<MetricValue> {
    let t = pose.translation;
    let kind = src.kind();
    let RotationalTerms {
        rotational: r,
        dtheta_rotational: rt,
    } = RotationalTerms::new(src.model(), &pose.optical_axis());
    let mut out = MetricValue {
        value: 0.0,
        dt_wc: Vector3::zeros(),
        dtheta: Vector3::zeros(),
    };
    let (n, (c, w, dw)) = corners(src, at, &t)?;
    for k in 0..n {
        let base = trace_contraction(kind, c[k], &r, 1.0);
        out.value += w[k] * base;
        out.dt_wc += dw[k] * base;
        for j in 0..3 {
            out.dtheta[j] += trace_contraction(kind, c[k], &rt[j], w[k]);
        }
    }
    Ok(out)
}

/// A field seen through one query mode; implements [`crate::InformationMap`].
#[derive(Debug, Clone, Copy)]
pub struct FieldQuery<'a, S: FactorScalar> {
    /// The field.
    pub field: &'a Field<S>,
    /// The query mode.
    pub at: QueryAt,
}

impl<S: FactorScalar> Field<S> {
    /// This field queried `at` nearest or trilinear.
    pub fn at(&self, at: QueryAt) -> FieldQuery<'_, S> {
        FieldQuery { field: self, at }
    }
}

/// Implements [`InformationMap`] for a query type with fields `field` (a [`FactorSource`]) and
/// `at`.
macro_rules! impl_information_map {
    ($ty:ident) => {
        impl<S: $crate::field::FactorScalar> $crate::InformationMap for $ty<'_, S> {
            fn provides_fim(&self) -> bool {
                $crate::field::FactorSource::kind(self.field) == $crate::FactorKind::Information
            }
            fn fim(&self, pose: &$crate::Pose) -> $crate::error::Result<$crate::Matrix6> {
                use $crate::field::query;
                query::require_information($crate::field::FactorSource::kind(self.field))?;
                Ok($crate::sym6::unpack(&query::info_packed(
                    self.field, self.at, pose,
                )?))
            }
            fn fim_with_gradient(
                &self,
                pose: &$crate::Pose,
            ) -> $crate::error::Result<$crate::FimWithGradient> {
                $crate::field::query::fim_with_gradient(self.field, self.at, pose)
            }
            fn trace(&self, pose: &$crate::Pose) -> $crate::error::Result<f64> {
                $crate::field::query::trace(self.field, self.at, pose)
            }
            fn trace_with_gradient(
                &self,
                pose: &$crate::Pose,
            ) -> $crate::error::Result<$crate::MetricValue> {
                $crate::field::query::trace_with_gradient(self.field, self.at, pose)
            }
        }
    };
}
pub(crate) use impl_information_map;

impl_information_map!(FieldQuery);
