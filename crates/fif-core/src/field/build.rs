//! Building and incrementally updating a field (Sec. V-A, "Offline processing vs. online update").

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use super::{FactorScalar, Field, FieldProvenance, Lattice};
use crate::Point3;
use crate::error::{FifError, Result};
use crate::factor::{FactorKind, FactorScratch, GemmPrecision, positional_factor};
use crate::limits::{check_bytes, check_landmarks, check_sigma, try_vec};
use crate::predicate::LandmarkSelector;
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// Options of a build.
#[derive(Default)]
pub struct BuildOptions<'a> {
    /// Bearing noise sigma (default 1 when `None`).
    pub sigma: Option<f64>,
    /// Called now and then with `(points done, points total)`, from worker threads.
    pub progress: Option<&'a (dyn Fn(usize, usize) + Sync)>,
    /// Largest factor storage (bytes) the build may allocate; `None`: no limit beyond what the
    /// allocator grants (an allocation failure is still an error, not an abort).
    pub memory_budget: Option<usize>,
    /// Precision of the per-point GEMM (default f64; see [`GemmPrecision`]).
    pub gemm: GemmPrecision,
    /// Set from another thread to stop the build: the lattice points not yet started are
    /// skipped and the build returns [`FifError::Cancelled`] (no field is returned).
    pub cancel: Option<&'a AtomicBool>,
}

/// The first non-finite factor of `data`, as an error naming its lattice point.
fn check_finite<S: FactorScalar>(lattice: &Lattice, stride: usize, data: &[S]) -> Result<()> {
    match data.iter().position(|v| !v.to_f64().is_finite()) {
        None => Ok(()),
        Some(i) => {
            let k = i / stride.max(1);
            let t = lattice.point_flat(k);
            Err(FifError::NotFinite {
                what: format!(
                    "factor {} of lattice point {k} at ({}, {}, {}) (landmarks or sigma outside the range where the factor is representable)",
                    i % stride.max(1),
                    t.x,
                    t.y,
                    t.z
                ),
                value: data[i].to_f64(),
            })
        }
    }
}

/// Computes `sign * factor` of every lattice point in parallel and adds it (or writes it, when
/// `overwrite`) into `data`.
fn accumulate<S: FactorScalar, P: LandmarkSelector + ?Sized>(
    lattice: &Lattice,
    model: &VisibilityModel,
    kind: FactorKind,
    sigma: f64,
    landmarks: &[Point3],
    selector: &P,
    data: &mut [S],
    sign: f64,
    overwrite: bool,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
    gemm: GemmPrecision,
    cancel: Option<&AtomicBool>,
) {
    let stride = model.len() * kind.width();
    let inv_sigma2 = 1.0 / (sigma * sigma);
    let total = lattice.len();
    let done = AtomicUsize::new(0);
    let report_every = (total / 100).max(1);
    data.par_chunks_mut(stride).enumerate().for_each_init(
        || {
            (
                FactorScratch::new(model, landmarks.len()).with_gemm(gemm),
                vec![0.0; stride],
            )
        },
        |(scratch, buf), (k, out)| {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return;
            }
            let t = lattice.point_flat(k);
            positional_factor(
                model, kind, &t, landmarks, selector, inv_sigma2, scratch, buf,
            );
            if overwrite {
                for (o, v) in out.iter_mut().zip(buf.iter()) {
                    *o = S::from_f64(*v);
                }
            } else {
                for (o, v) in out.iter_mut().zip(buf.iter()) {
                    *o = S::from_f64(o.to_f64() + sign * v);
                }
            }
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(cb) = progress
                && (d.is_multiple_of(report_every) || d == total)
            {
                cb(d, total);
            }
        },
    );
}

impl<S: FactorScalar> Field<S> {
    /// Builds the field: at every lattice point, the positional factor of `kind` over the
    /// landmarks that `selector` admits there (eqs. `general_info_pif`, `general_trace_pif`),
    /// in parallel over lattice points, one GEMM per point.
    pub fn build<P: LandmarkSelector + ?Sized>(
        model: VisibilityModel,
        kind: FactorKind,
        lattice: Lattice,
        landmarks: &[Point3],
        selector: &P,
        options: BuildOptions<'_>,
    ) -> Result<Self> {
        check_landmarks(landmarks)?;
        let sigma = check_sigma(options.sigma.unwrap_or(1.0))?;
        let stride = model.len() * kind.width();
        let n = lattice
            .len()
            .checked_mul(stride)
            .ok_or_else(|| FifError::MemoryBudget {
                what: "the field's factors".into(),
                bytes: format!("{} points x {stride} numbers (overflows)", lattice.len()),
                budget: options
                    .memory_budget
                    .map_or("none".into(), |b| b.to_string()),
            })?;
        check_bytes(
            &format!(
                "the field's factors ({} points x {stride} numbers of {} bytes)",
                lattice.len(),
                S::BYTES
            ),
            n,
            S::BYTES,
            options.memory_budget,
        )?;
        let mut data: Vec<S> = try_vec("the field's factors", n)?;
        accumulate(
            &lattice,
            &model,
            kind,
            sigma,
            landmarks,
            selector,
            &mut data,
            1.0,
            true,
            options.progress,
            options.gemm,
            options.cancel,
        );
        if options.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(FifError::Cancelled {
                what: "the field build".into(),
            });
        }
        check_finite(&lattice, stride, &data)?;
        Ok(Self {
            lattice,
            model,
            kind,
            sigma,
            provenance: FieldProvenance {
                selector: selector.describe(),
                net_landmarks: landmarks.len() as i64,
            },
            data,
        })
    }

    /// Adds the contribution of new landmarks (the factor is a sum over landmarks,
    /// eq. `general_info_pif`). `selector` indexes into `landmarks`.
    pub fn add_landmarks<P: LandmarkSelector + ?Sized>(
        &mut self,
        landmarks: &[Point3],
        selector: &P,
    ) -> Result<()> {
        check_landmarks(landmarks)?;
        accumulate(
            &self.lattice,
            &self.model,
            self.kind,
            self.sigma,
            landmarks,
            selector,
            &mut self.data,
            1.0,
            false,
            None,
            GemmPrecision::F64,
            None,
        );
        check_finite(&self.lattice, self.stride(), &self.data)?;
        self.provenance.net_landmarks += landmarks.len() as i64;
        Ok(())
    }

    /// Subtracts the contribution of landmarks that were part of the build. The same selector
    /// decisions as at their addition must hold for the result to equal a rebuild.
    pub fn remove_landmarks<P: LandmarkSelector + ?Sized>(
        &mut self,
        landmarks: &[Point3],
        selector: &P,
    ) -> Result<()> {
        check_landmarks(landmarks)?;
        accumulate(
            &self.lattice,
            &self.model,
            self.kind,
            self.sigma,
            landmarks,
            selector,
            &mut self.data,
            -1.0,
            false,
            None,
            GemmPrecision::F64,
            None,
        );
        check_finite(&self.lattice, self.stride(), &self.data)?;
        self.provenance.net_landmarks -= landmarks.len() as i64;
        Ok(())
    }
}
