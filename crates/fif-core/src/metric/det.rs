//! The determinant, its logarithm and the adjugate that gives their gradients.

use crate::Matrix6;
use crate::error::{FifError, Result};

/// `det(I)` (LU).
pub fn det(fim: &Matrix6) -> f64 {
    fim.determinant()
}

/// `ln det(I)`; errors with [`FifError::DegenerateFim`] when `det <= 0` or not finite.
pub fn log_det(fim: &Matrix6) -> Result<f64> {
    let d = det(fim);
    if d > 0.0 && d.is_finite() {
        Ok(d.ln())
    } else {
        Err(degenerate("log det needs det > 0", fim))
    }
}

pub(crate) fn degenerate(why: &str, fim: &Matrix6) -> FifError {
    FifError::DegenerateFim {
        why: why.into(),
        det: det(fim),
        min_eig: super::mineig::min_eig(fim),
    }
}

/// `adj(I) = Q diag(prod_{j != i} lambda_j) Q^T` for the symmetric `I = Q diag(lambda) Q^T`:
/// `d det = tr(adj(I) dI)`, valid for singular matrices too.
pub fn adjugate(fim: &Matrix6) -> Matrix6 {
    let e = fim.symmetric_eigen();
    let l = e.eigenvalues;
    let mut d = nalgebra::Vector6::zeros();
    for i in 0..6 {
        d[i] = (0..6).filter(|&j| j != i).map(|j| l[j]).product();
    }
    e.eigenvectors * Matrix6::from_diagonal(&d) * e.eigenvectors.transpose()
}

/// `I^{-1}` for the gradient of `ln det`; errors when `det <= 0`.
pub fn inverse_for_log_det(fim: &Matrix6) -> Result<Matrix6> {
    log_det(fim)?;
    fim.try_inverse()
        .ok_or_else(|| degenerate("FIM is not invertible", fim))
}
