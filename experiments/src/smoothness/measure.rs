//! The smoothness measures of a curve normalised to [0, 1]: the total variation
//! `sum |y_{i+1} - y_i|`, the roughness (total variation of the first difference)
//! `sum |y_{i+1} - 2 y_i + y_{i-1}|`, and the largest single jump; sums run over the windows
//! whose values are all finite.
//!
//! Two normalisations: ours ([`normalised`], the metric mapped linearly to [0, 1]) and the
//! authors' ([`log_normalised`], the natural log of the metric mapped to [0, 1]; values <= 0
//! have no log and are left out).

/// `y` mapped linearly to [0, 1] over its finite values (all zeros when it is constant).
pub fn normalised(y: &[f64]) -> Vec<f64> {
    let (lo, hi) = y
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    y.iter()
        .map(|v| {
            if !v.is_finite() {
                f64::NAN
            } else if hi > lo {
                (v - lo) / (hi - lo)
            } else {
                0.0
            }
        })
        .collect()
}

/// `ln y` mapped linearly to [0, 1]; NaN where `y <= 0` (see [`nonpositive`]).
pub fn log_normalised(y: &[f64]) -> Vec<f64> {
    let logs: Vec<f64> = y
        .iter()
        .map(|&v| if v > 0.0 { v.ln() } else { f64::NAN })
        .collect();
    normalised(&logs)
}

/// How many values of `y` are <= 0 (left out of the log normalisation).
pub fn nonpositive(y: &[f64]) -> usize {
    y.iter().filter(|v| **v <= 0.0).count()
}

/// `(total variation, roughness, largest jump)` of an already normalised curve `n`; NaN for a
/// measure with no window of finite values to sum over.
pub fn measures(n: &[f64]) -> (f64, f64, f64) {
    let finite = |w: &&[f64]| w.iter().all(|v| v.is_finite());
    let sum = |v: Vec<f64>| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum()
        }
    };
    let steps: Vec<f64> = n
        .windows(2)
        .filter(finite)
        .map(|w| (w[1] - w[0]).abs())
        .collect();
    let curv: Vec<f64> = n
        .windows(3)
        .filter(finite)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    let jump = steps.iter().copied().reduce(f64::max).unwrap_or(f64::NAN);
    (sum(steps), sum(curv), jump)
}

/// `(total variation, roughness, largest jump)` of `y` normalised to [0, 1] (ours).
pub fn smoothness(y: &[f64]) -> (f64, f64, f64) {
    measures(&normalised(y))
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

    #[test]
    fn the_log_normalisation_maps_an_exponential_to_a_ramp_and_skips_nonpositive_values() {
        let exp: Vec<f64> = (0..50).map(|i| (0.3 * i as f64).exp()).collect();
        let n = log_normalised(&exp);
        assert!((n[0]).abs() < 1e-12 && (n[49] - 1.0).abs() < 1e-12);
        assert!(measures(&n).1 < 1e-9, "a ramp after the log");
        assert!(smoothness(&exp).1 > 0.1, "curved before it");
        let with_zero = [1.0, 0.0, -2.0, 10.0, 100.0];
        let l = log_normalised(&with_zero);
        assert!(l[1].is_nan() && l[2].is_nan() && (l[4] - 1.0).abs() < 1e-12);
        assert_eq!(nonpositive(&with_zero), 2);
        // windows touching a left-out value do not count; nothing to sum over is NaN, not 0
        assert_eq!(measures(&l).0, (l[4] - l[3]).abs());
        assert!(measures(&log_normalised(&[-1.0, 0.0, -2.0])).1.is_nan());
    }
}
