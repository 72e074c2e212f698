//! The visibility-models config (`experiments/config/visibility_models.toml`).

use serde::{Deserialize, Serialize};

/// Parameters of the visibility figures.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Sigmoid steepnesses of `sigmoid_vis`.
    pub k_s: Vec<f64>,
    /// `v(alpha)` values of `quad_approx_eg` (left).
    pub v_alpha: Vec<f64>,
    /// Half-FoVs (deg) of `quad_approx_eg` (right) and `1st_order_poly`.
    pub alpha_deg: Vec<f64>,
    /// Shipped GP files whose fit is measured.
    pub gp_samples: Vec<usize>,
    /// Orders of the monotone polynomial fits.
    pub poly_orders: Vec<usize>,
    /// Samples of theta over [0, 180] deg (at least 2).
    pub points: usize,
}
