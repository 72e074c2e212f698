//! 95 % intervals of failure rates with the run as the cluster: views of one run are not
//! independent (one bad stretch of a path fails several views), so the percentile bootstrap
//! resamples whole runs and pools their views. A difference of two groups resamples each group's
//! runs independently. Seeded: the same runs give the same interval.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// One run's views and failed views.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCount {
    /// Failed views.
    pub failures: u64,
    /// Views.
    pub views: u64,
}

/// A rate (percent) with its 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The pooled estimate: 100 x sum failures / sum views.
    pub value: f64,
    /// Lower end (2.5 % percentile).
    pub lo: f64,
    /// Upper end (97.5 % percentile).
    pub hi: f64,
}

impl Interval {
    /// `value [lo, hi]` with `digits` decimals.
    pub fn show(&self, digits: usize) -> String {
        format!(
            "{:.d$} [{:.d$}, {:.d$}]",
            self.value,
            self.lo,
            self.hi,
            d = digits
        )
    }

    /// The verdict of a claim that this difference is positive (the paper's side): reproduced
    /// when the interval lies above zero, not reproduced below, inconclusive when it holds 0.
    pub fn verdict_positive(&self) -> &'static str {
        if self.lo > 0.0 {
            "reproduced"
        } else if self.hi < 0.0 {
            "not reproduced"
        } else {
            "inconclusive"
        }
    }
}

/// The pooled failure rate of `runs` in percent (NaN without views).
pub fn pooled(runs: &[RunCount]) -> f64 {
    let (f, v) = runs
        .iter()
        .fold((0u64, 0u64), |(f, v), r| (f + r.failures, v + r.views));
    if v == 0 {
        f64::NAN
    } else {
        100.0 * f as f64 / v as f64
    }
}

fn resample(runs: &[RunCount], rng: &mut rand::rngs::StdRng) -> f64 {
    let picked: Vec<RunCount> = (0..runs.len())
        .map(|_| runs[rng.random_range(0..runs.len())])
        .collect();
    pooled(&picked)
}

fn percentiles(mut v: Vec<f64>) -> (f64, f64) {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((q * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)];
    (at(0.025), at(0.975))
}

/// The pooled failure rate of `runs` with its cluster-bootstrap interval.
pub fn rate(runs: &[RunCount], resamples: usize, seed: u64) -> Interval {
    let value = pooled(runs);
    if runs.is_empty() {
        return Interval {
            value,
            lo: f64::NAN,
            hi: f64::NAN,
        };
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let (lo, hi) = percentiles((0..resamples).map(|_| resample(runs, &mut rng)).collect());
    Interval { value, lo, hi }
}

/// The difference `pooled(a) - pooled(b)` (percentage points) with its interval.
pub fn difference(a: &[RunCount], b: &[RunCount], resamples: usize, seed: u64) -> Interval {
    let value = pooled(a) - pooled(b);
    if a.is_empty() || b.is_empty() {
        return Interval {
            value,
            lo: f64::NAN,
            hi: f64::NAN,
        };
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let d = (0..resamples)
        .map(|_| resample(a, &mut rng) - resample(b, &mut rng))
        .collect();
    let (lo, hi) = percentiles(d);
    Interval { value, lo, hi }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(v: &[(u64, u64)]) -> Vec<RunCount> {
        v.iter()
            .map(|&(failures, views)| RunCount { failures, views })
            .collect()
    }

    #[test]
    fn identical_runs_give_a_point_interval_and_pooling_weights_by_views() {
        let r = rate(&runs(&[(2, 10), (2, 10), (2, 10)]), 500, 1);
        assert_eq!((r.value, r.lo, r.hi), (20.0, 20.0, 20.0));
        assert_eq!(pooled(&runs(&[(0, 10), (10, 30)])), 25.0);
        assert!(pooled(&[]).is_nan());
    }

    #[test]
    fn the_interval_holds_the_estimate_and_narrows_with_more_runs() {
        let few = runs(&[(0, 10), (5, 10), (10, 10), (2, 10)]);
        let many: Vec<RunCount> = few.iter().cycle().take(64).copied().collect();
        let a = rate(&few, 2000, 7);
        let b = rate(&many, 2000, 7);
        assert!(a.lo <= a.value && a.value <= a.hi);
        assert!((a.value - b.value).abs() < 1e-12);
        assert!(b.hi - b.lo < 0.5 * (a.hi - a.lo), "{a:?} vs {b:?}");
        assert_eq!(a, rate(&few, 2000, 7));
    }

    #[test]
    fn a_clear_difference_is_decided_and_a_null_one_is_not() {
        let bad = runs(&[(8, 10), (9, 10), (7, 10), (8, 10), (9, 10)]);
        let good = runs(&[(1, 10), (0, 10), (2, 10), (1, 10), (0, 10)]);
        let d = difference(&bad, &good, 2000, 3);
        assert_eq!(d.verdict_positive(), "reproduced");
        assert_eq!(
            difference(&good, &bad, 2000, 3).verdict_positive(),
            "not reproduced"
        );
        assert_eq!(
            difference(&bad, &bad, 2000, 3).verdict_positive(),
            "inconclusive"
        );
    }
}
