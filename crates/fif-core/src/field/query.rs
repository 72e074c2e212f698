//! Queries of a built field: nearest lattice point or trilinear interpolation of the factors over
//! the 8 surrounding points (equal to interpolating the FIMs, the query being linear in the
//! factors), recovering `I = V_I(R) C_I(t)` (eqs. `fim_separation`, `general_info_query`) or
//! `Tr(I) = V_Tr(R) C_Tr(t)` (eq. `fim_trace_separation`), with analytic gradients.

use super::{FactorScalar, Field};
use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::information_map::{FimWithGradient, InformationMap, MetricValue, with_buffers};
use crate::pose::Pose;
use crate::rotational::RotationalTerms;
use crate::sym6::{SYM6_INDEX, SYM6_LEN, Sym6, unpack};
use crate::visibility::VisibilityApprox;
use crate::{Matrix6, Vector3};

/// How a field is queried between lattice points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QueryAt {
    /// The lattice point `floor((p - min)/res + 0.5)`: piecewise constant in position (its
    /// position gradient is zero).
    Nearest,
    /// Trilinear interpolation over the cell `clamp(floor((p - min)/res), 0, n - 2)`.
    Trilinear,
}

/// A field seen through one query mode; implements [`InformationMap`].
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

    /// `acc += scale * sum_k r_k C_k` over the information factor of point `idx`.
    #[inline(always)]
    fn contract_info(&self, idx: usize, r: &[f64], scale: f64, acc: &mut Sym6) {
        let stride = r.len() * SYM6_LEN;
        let c = &self.data[idx * stride..(idx + 1) * stride];
        for (k, row) in c.chunks_exact(SYM6_LEN).enumerate() {
            let s = scale * r[k];
            for j in 0..SYM6_LEN {
                acc[j] += s * row[j].to_f64();
            }
        }
    }

    /// `scale * sum_k r_k Tr(C_k)` from the diagonal of the information factor of point `idx`.
    #[inline(always)]
    fn contract_info_trace(&self, idx: usize, r: &[f64], scale: f64) -> f64 {
        let stride = r.len() * SYM6_LEN;
        let c = &self.data[idx * stride..(idx + 1) * stride];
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

    /// `scale * sum_k r_k C_k` over the trace factor of point `idx`.
    #[inline(always)]
    fn contract_trace(&self, idx: usize, r: &[f64], scale: f64) -> f64 {
        let n = r.len();
        let c = &self.data[idx * n..(idx + 1) * n];
        scale * crate::scalar::dot(c, r)
    }

    fn trace_contraction(&self, idx: usize, r: &[f64], scale: f64) -> f64 {
        match self.kind {
            FactorKind::Information => self.contract_info_trace(idx, r, scale),
            FactorKind::Trace => self.contract_trace(idx, r, scale),
        }
    }
}

impl<S: FactorScalar> FieldQuery<'_, S> {
    fn info_packed(&self, pose: &Pose) -> Result<Sym6> {
        let f = self.field;
        let t = pose.translation;
        let z = pose.optical_axis();
        with_buffers(f.model.len(), |r| {
            f.model.rotational(&z, r);
            let mut acc = [0.0; SYM6_LEN];
            match self.at {
                QueryAt::Nearest => {
                    let i = f.lattice.nearest(&t)?;
                    f.contract_info(f.lattice.flat(i), r, 1.0, &mut acc);
                }
                QueryAt::Trilinear => {
                    let (index, weight) = f.lattice.trilinear_weights(&t)?;
                    for c in 0..8 {
                        if weight[c] != 0.0 {
                            f.contract_info(index[c], r, weight[c], &mut acc);
                        }
                    }
                }
            }
            Ok(acc)
        })
    }

    fn require_information(&self) -> Result<()> {
        match self.field.kind {
            FactorKind::Information => Ok(()),
            FactorKind::Trace => Err(FifError::Unsupported(
                "a trace field (eq. general_trace_pif) stores only the trace; it has no full FIM, det or smallest eigenvalue".into(),
            )),
        }
    }
}

impl<S: FactorScalar> InformationMap for FieldQuery<'_, S> {
    fn provides_fim(&self) -> bool {
        self.field.kind == FactorKind::Information
    }

    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        self.require_information()?;
        Ok(unpack(&self.info_packed(pose)?))
    }

    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        self.require_information()?;
        let f = self.field;
        let t = pose.translation;
        let RotationalTerms {
            rotational: r,
            dtheta_rotational: rt,
        } = RotationalTerms::new(&f.model, &pose.optical_axis());
        let mut fim = [0.0; SYM6_LEN];
        let mut dp = [[0.0; SYM6_LEN]; 3];
        let mut dr = [[0.0; SYM6_LEN]; 3];
        let mut add_point = |idx: usize, w: f64, dw: Vector3| {
            let mut base = [0.0; SYM6_LEN];
            f.contract_info(idx, &r, 1.0, &mut base);
            for k in 0..SYM6_LEN {
                fim[k] += w * base[k];
                for j in 0..3 {
                    dp[j][k] += dw[j] * base[k];
                }
            }
            for j in 0..3 {
                f.contract_info(idx, &rt[j], w, &mut dr[j]);
            }
        };
        match self.at {
            QueryAt::Nearest => add_point(
                f.lattice.flat(f.lattice.nearest(&t)?),
                1.0,
                Vector3::zeros(),
            ),
            QueryAt::Trilinear => {
                let cell = f.lattice.trilinear(&t)?;
                for c in 0..8 {
                    add_point(cell.index[c], cell.weight[c], cell.d_weight[c]);
                }
            }
        }
        Ok(FimWithGradient {
            fim: unpack(&fim),
            d_position: [unpack(&dp[0]), unpack(&dp[1]), unpack(&dp[2])],
            d_rotation: [unpack(&dr[0]), unpack(&dr[1]), unpack(&dr[2])],
        })
    }

    fn trace(&self, pose: &Pose) -> Result<f64> {
        let f = self.field;
        let t = pose.translation;
        let z = pose.optical_axis();
        with_buffers(f.model.len(), |r| {
            f.model.rotational(&z, r);
            match self.at {
                QueryAt::Nearest => {
                    let i = f.lattice.nearest(&t)?;
                    Ok(f.trace_contraction(f.lattice.flat(i), r, 1.0))
                }
                QueryAt::Trilinear => {
                    let (index, weight) = f.lattice.trilinear_weights(&t)?;
                    let mut acc = 0.0;
                    for c in 0..8 {
                        if weight[c] != 0.0 {
                            acc += f.trace_contraction(index[c], r, weight[c]);
                        }
                    }
                    Ok(acc)
                }
            }
        })
    }

    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let f = self.field;
        let t = pose.translation;
        let RotationalTerms {
            rotational: r,
            dtheta_rotational: rt,
        } = RotationalTerms::new(&f.model, &pose.optical_axis());
        let mut out = MetricValue {
            value: 0.0,
            d_position: Vector3::zeros(),
            d_rotation: Vector3::zeros(),
        };
        let mut add_point = |idx: usize, w: f64, dw: Vector3| {
            let base = f.trace_contraction(idx, &r, 1.0);
            out.value += w * base;
            out.d_position += dw * base;
            for j in 0..3 {
                out.d_rotation[j] += f.trace_contraction(idx, &rt[j], w);
            }
        };
        match self.at {
            QueryAt::Nearest => add_point(
                f.lattice.flat(f.lattice.nearest(&t)?),
                1.0,
                Vector3::zeros(),
            ),
            QueryAt::Trilinear => {
                let cell = f.lattice.trilinear(&t)?;
                for c in 0..8 {
                    add_point(cell.index[c], cell.weight[c], cell.d_weight[c]);
                }
            }
        }
        Ok(out)
    }
}
