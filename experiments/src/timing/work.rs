//! The work of a build and of a query, counted analytically from the sizes (what the achieved
//! rates of the timing table divide by):
//! - a build computes, at each of `P` lattice points over `L` admitted landmarks, the product
//!   `S^T U` (`N_v x L` by `L x w`, `w = 21` for information and 1 for trace factors; eqs.
//!   `general_info_pif`, `general_trace_pif`): `2 N_v L w` FLOPs; a GP field then applies
//!   `K^{-1}` by two triangular solves (`2 N_v^2 w` FLOPs) and evaluates one sigmoid, one `exp`,
//!   per landmark and sample axis (`N_v L`; eq. `sigmoid_vis_func`);
//! - a query reads the factors of one lattice point (nearest) or of the 8 corners of its cell
//!   (trilinear): `N_v w` numbers each (eqs. `general_info_query`, `fim_trace_separation`); a
//!   point-cloud query reads every landmark (3 doubles).

use fif_core::FactorKind;

/// FLOPs and exps of one field build.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BuildWork {
    /// FLOPs of the products (and of the GP's solves).
    pub flops: f64,
    /// `exp` evaluations (GP only; 0 otherwise).
    pub exps: f64,
}

/// The work of building a field with `n_v` components of `kind` over `points` lattice points
/// and `landmarks` admitted landmarks; `gp`: the field applies `K^{-1}` and evaluates sigmoids.
pub fn build_work(
    n_v: usize,
    kind: FactorKind,
    gp: bool,
    points: usize,
    landmarks: usize,
) -> BuildWork {
    let (n, w, p, l) = (
        n_v as f64,
        kind.width() as f64,
        points as f64,
        landmarks as f64,
    );
    let solve = if gp { 2.0 * n * n * w } else { 0.0 };
    BuildWork {
        flops: p * (2.0 * n * l * w + solve),
        exps: if gp { p * n * l } else { 0.0 },
    }
}

/// The work of one phase of a profiled build ([`fif_core::factor::Phase`]) over its admitted
/// landmarks (summed over the lattice points): the samples' `exp`s (GP only: one per landmark and
/// sample axis), the product's `2 N_v L w` FLOPs, the GP's map `2 N_v^2 w` per point; the
/// selection and the landmark FIMs have no counted work (0).
pub fn phase_work(
    phase: fif_core::factor::Phase,
    n_v: usize,
    kind: FactorKind,
    gp: bool,
    profile: &fif_core::field::BuildProfile,
) -> BuildWork {
    use fif_core::factor::Phase;
    let (n, w) = (n_v as f64, kind.width() as f64);
    let (l, p) = (profile.admitted as f64, profile.points as f64);
    let none = BuildWork {
        flops: 0.0,
        exps: 0.0,
    };
    match phase {
        Phase::Samples if gp => BuildWork {
            flops: 0.0,
            exps: n * l,
        },
        Phase::Product => BuildWork {
            flops: 2.0 * n * l * w,
            exps: 0.0,
        },
        Phase::Map if gp => BuildWork {
            flops: 2.0 * n * n * w * p,
            exps: 0.0,
        },
        _ => none,
    }
}

/// Bytes of factors one field query reads: one lattice point (nearest) or 8 (trilinear), of
/// `n_v * width` numbers of `scalar_bytes` each.
pub fn field_query_bytes(
    n_v: usize,
    kind: FactorKind,
    trilinear: bool,
    scalar_bytes: usize,
) -> f64 {
    let corners = if trilinear { 8 } else { 1 };
    (corners * n_v * kind.width() * scalar_bytes) as f64
}

/// Bytes one point-cloud query reads: the landmarks' positions.
pub fn point_cloud_query_bytes(landmarks: usize) -> f64 {
    (landmarks * 3 * 8) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_follow_the_sizes() {
        // G-I-70 at the paper's point: 2 * 70 * 1000 * 21 + 2 * 70^2 * 21 per point.
        let w = build_work(70, FactorKind::Information, true, 3249, 1000);
        assert_eq!(
            w.flops,
            3249.0 * (2.0 * 70.0 * 1000.0 * 21.0 + 2.0 * 4900.0 * 21.0)
        );
        assert_eq!(w.exps, 3249.0 * 70.0 * 1000.0);
        let q = build_work(10, FactorKind::Trace, false, 2, 5);
        assert_eq!((q.flops, q.exps), (2.0 * 2.0 * 10.0 * 5.0, 0.0));
        // Trilinear G-I-70 reads 8 x 70 x 21 doubles; nearest a trace field N_v doubles.
        assert_eq!(
            field_query_bytes(70, FactorKind::Information, true, 8),
            94080.0
        );
        assert_eq!(field_query_bytes(70, FactorKind::Trace, false, 8), 560.0);
        assert_eq!(point_cloud_query_bytes(1000), 24000.0);
        // The phases add up to the build's work: products + solves, and every exp in the samples.
        let profile = fif_core::field::BuildProfile {
            seconds: [1.0; 5],
            points: 3249,
            admitted: 3249 * 1000,
        };
        let all = fif_core::factor::Phase::ALL
            .map(|ph| phase_work(ph, 70, FactorKind::Information, true, &profile));
        let whole = build_work(70, FactorKind::Information, true, 3249, 1000);
        assert_eq!(all.iter().map(|x| x.flops).sum::<f64>(), whole.flops);
        assert_eq!(all.iter().map(|x| x.exps).sum::<f64>(), whole.exps);
        let q = phase_work(
            fif_core::factor::Phase::Samples,
            10,
            FactorKind::Trace,
            false,
            &profile,
        );
        assert_eq!(q.exps, 0.0, "the quadratic model has no exp");
    }
}
