//! The smallest eigenvalue (signed) and its eigenvector.

use crate::Matrix6;
use nalgebra::Vector6;

/// The signed smallest eigenvalue of the symmetric `I`. (The original C++ reported the smallest
/// singular value `|lambda|`; they differ only for indefinite FIMs, e.g. quadratic models.)
pub fn min_eig(fim: &Matrix6) -> f64 {
    fim.symmetric_eigenvalues().min()
}

/// The smallest eigenvalue and a unit eigenvector of it.
pub fn min_eigenpair(fim: &Matrix6) -> (f64, Vector6<f64>) {
    let e = fim.symmetric_eigen();
    let (i, l) = e.eigenvalues.argmin();
    (l, e.eigenvectors.column(i).into_owned())
}
