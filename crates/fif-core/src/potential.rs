//! The information potential cost of eq. `info_pot_cost` (Sec. V-B).

use crate::error::{FifError, Result};

/// `c(v) = 0` for `v > eps`; `k_q (v - eps)^2` for `0 <= v <= eps`; `k_l v + b_l` for `v < 0`,
/// with `k_l = -2 k_q eps` and `b_l = k_q eps^2` so that `c` and `c'` are continuous at 0.
/// (The paper's eq. writes `(v - c_FIM)`; the threshold `eps` is meant.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InfoPotential {
    /// The threshold `eps_FIM`.
    pub epsilon: f64,
    /// The quadratic weight `k_q > 0`.
    pub k_q: f64,
}

impl InfoPotential {
    /// A potential with `k_q = 100 / eps^2` (the original implementation's choice).
    pub fn new(epsilon: f64) -> Result<Self> {
        Self::with_k_q(epsilon, 100.0 / (epsilon * epsilon))
    }

    /// A potential with an explicit `k_q`.
    pub fn with_k_q(epsilon: f64, k_q: f64) -> Result<Self> {
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(FifError::InvalidParameter {
                what: "information threshold epsilon".into(),
                value: epsilon.to_string(),
                why: "must be finite and > 0".into(),
            });
        }
        if !(k_q.is_finite() && k_q > 0.0) {
            return Err(FifError::InvalidParameter {
                what: "k_q".into(),
                value: k_q.to_string(),
                why: "must be finite and > 0".into(),
            });
        }
        Ok(Self { epsilon, k_q })
    }

    /// `c(v)`.
    pub fn cost(&self, v: f64) -> f64 {
        let e = self.epsilon;
        if v > e {
            0.0
        } else if v >= 0.0 {
            self.k_q * (v - e) * (v - e)
        } else {
            -2.0 * self.k_q * e * v + self.k_q * e * e
        }
    }

    /// `c'(v)`, continuous everywhere.
    pub fn derivative(&self, v: f64) -> f64 {
        let e = self.epsilon;
        if v > e {
            0.0
        } else if v >= 0.0 {
            2.0 * self.k_q * (v - e)
        } else {
            -2.0 * self.k_q * e
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cost_and_derivative_are_continuous_at_the_joints() {
        let p = InfoPotential::new(3.0).unwrap();
        let h = 1e-9;
        for x in [0.0, 3.0] {
            assert!((p.cost(x - h) - p.cost(x + h)).abs() < 1e-6);
            assert!((p.derivative(x - h) - p.derivative(x + h)).abs() < 1e-6);
        }
        assert!((p.cost(0.0) - 100.0).abs() < 1e-12);
        assert_eq!(p.cost(4.0), 0.0);
        for x in [-2.0, 0.5, 2.9, 5.0] {
            let fd = (p.cost(x + 1e-6) - p.cost(x - 1e-6)) / 2e-6;
            assert!((fd - p.derivative(x)).abs() < 1e-4 * (1.0 + fd.abs()));
        }
        assert!(InfoPotential::new(0.0).is_err());
    }
}
