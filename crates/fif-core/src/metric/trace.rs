//! The trace (T-optimality): linear in the FIM, hence storable as a trace factor
//! (eq. `fim_trace_separation`).

use crate::Matrix6;

/// `Tr(I)`.
pub fn trace(fim: &Matrix6) -> f64 {
    fim.trace()
}
