//! The smooth visibility target of the GP and polynomial fits (eq. `sigmoid_vis_func`).

/// `v_sig(theta) = 1 / (1 + exp(-k_s (cos(theta) - cos(alpha))))` (eq. `sigmoid_vis_func`).
#[inline(always)]
pub fn sigmoid_visibility(cos_theta: f64, cos_alpha: f64, k_s: f64) -> f64 {
    1.0 / (1.0 + crate::fastexp::exp(-k_s * (cos_theta - cos_alpha)))
}
