//! The smoothness measures of a curve `y` normalised to [0, 1]: the total variation
//! `sum |y_{i+1} - y_i|`, the roughness (total variation of the first difference)
//! `sum |y_{i+1} - 2 y_i + y_{i-1}|`, and the largest single jump.

/// `y` mapped linearly to [0, 1] (all zeros when it is constant).
pub fn normalised(y: &[f64]) -> Vec<f64> {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    y.iter()
        .map(|v| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
        .collect()
}

/// `(total variation, roughness, largest jump)` of `y` normalised to [0, 1].
pub fn smoothness(y: &[f64]) -> (f64, f64, f64) {
    let n = normalised(y);
    let tv: f64 = n.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let rough: f64 = n.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).sum();
    let jump = n
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    (tv, rough, jump)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roughness_separates_a_step_from_a_ramp() {
        let ramp: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let step: Vec<f64> = (0..50).map(|i| if i < 25 { 0.0 } else { 1.0 }).collect();
        let (tv_r, rough_r, jump_r) = smoothness(&ramp);
        let (tv_s, rough_s, jump_s) = smoothness(&step);
        assert!((tv_r - 1.0).abs() < 1e-12 && (tv_s - 1.0).abs() < 1e-12);
        assert!(rough_r < 1e-12 && (rough_s - 2.0).abs() < 1e-12);
        assert!(jump_s == 1.0 && jump_r < 0.03);
    }
}
