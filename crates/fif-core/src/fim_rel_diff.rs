//! Eq. `fim_rel_diff`: the relative Frobenius difference of an approximate FIM to the exact one,
//! `e_FIM = ||H_hat - H||_F / ||H||_F` (Table `tb:sim_fim_acc`).

use crate::Matrix6;

/// `||approx - exact||_F / ||exact||_F` (eq. `fim_rel_diff`); NaN or infinite when `exact` is 0.
pub fn fim_rel_diff(approx: &Matrix6, exact: &Matrix6) -> f64 {
    (approx - exact).norm() / exact.norm()
}

/// Eq. `fim_rel_diff` in percent, computed as `100 ||approx - exact||_F / ||exact||_F` (the
/// order of the operations of the published tables, so their numbers are reproduced bit for bit).
pub fn fim_rel_diff_pct(approx: &Matrix6, exact: &Matrix6) -> f64 {
    100.0 * (approx - exact).norm() / exact.norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_difference_is_relative_to_the_exact_fim() {
        let exact = Matrix6::identity() * 2.0;
        assert_eq!(fim_rel_diff(&exact, &exact), 0.0);
        // Off by 10 % everywhere: 10 % relative difference.
        let approx = exact * 1.1;
        assert!((fim_rel_diff(&approx, &exact) - 0.1).abs() < 1e-12);
        assert!((fim_rel_diff_pct(&approx, &exact) - 10.0).abs() < 1e-10);
        assert!(!fim_rel_diff(&approx, &Matrix6::zeros()).is_finite());
    }
}
