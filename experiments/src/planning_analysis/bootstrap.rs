//! The intervals of the analysis plan: a percentile bootstrap over problems, resampled within
//! their strata, every map of a drawn problem coming with it (paired); and, for the sensitivity
//! that reproduces the committed page, each side's runs resampled as an independent group. Seeded:
//! the same units give the same interval on any machine.

use rand::{RngExt, SeedableRng};

/// One unit of resampling (a problem): its stratum and the two sides' sums `(numerator,
/// denominator)`: rates summed over the side's maps and the number of maps for the run endpoint,
/// failed and localized views for the pooled one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Index of its stratum.
    pub stratum: usize,
    /// The side expected to fail more.
    pub a: (f64, f64),
    /// The side expected to fail less.
    pub b: (f64, f64),
}

/// How the units become one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// The mean over strata (equal weights) of the mean over the stratum's units of
    /// `a.0 / a.1 - b.0 / b.1` (the plan's).
    MeanOfStrata,
    /// `sum a.0 / sum a.1 - sum b.0 / sum b.1` over all units (views pooled).
    Pooled,
}

/// A difference in percentage points with its interval and one-sided p-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The estimate on the data.
    pub value: f64,
    /// The lower percentile bound.
    pub lo: f64,
    /// The upper percentile bound.
    pub hi: f64,
    /// The share of resamples at or below 0 (the evidence against the paper's side).
    pub p: f64,
}

fn statistic(units: &[&Unit], strata: usize, stat: Statistic) -> f64 {
    match stat {
        Statistic::MeanOfStrata => {
            let mut sum = vec![0.0; strata];
            let mut n = vec![0usize; strata];
            for u in units {
                sum[u.stratum] += u.a.0 / u.a.1 - u.b.0 / u.b.1;
                n[u.stratum] += 1;
            }
            let means: Vec<f64> = (0..strata)
                .filter(|&s| n[s] > 0)
                .map(|s| sum[s] / n[s] as f64)
                .collect();
            means.iter().sum::<f64>() / means.len() as f64
        }
        Statistic::Pooled => {
            let s = units.iter().fold([0.0; 4], |s, u| {
                [s[0] + u.a.0, s[1] + u.a.1, s[2] + u.b.0, s[3] + u.b.1]
            });
            s[0] / s[1] - s[2] / s[3]
        }
    }
}

/// The `q` quantile of sorted `v` (linear between order statistics).
fn quantile(v: &[f64], q: f64) -> f64 {
    let x = q * (v.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x.fract());
    if i + 1 < v.len() {
        v[i] * (1.0 - f) + v[i + 1] * f
    } else {
        v[i]
    }
}

fn summarise(value: f64, mut draws: Vec<f64>, level: f64) -> Estimate {
    draws.retain(|d| d.is_finite());
    draws.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    let p = draws.iter().filter(|&&d| d <= 0.0).count() as f64 / draws.len() as f64;
    Estimate {
        value: 100.0 * value,
        lo: 100.0 * quantile(&draws, tail),
        hi: 100.0 * quantile(&draws, 1.0 - tail),
        p,
    }
}

/// The paired, stratified bootstrap of `stat` over `units` (`None` without units).
pub fn paired(
    units: &[Unit],
    stat: Statistic,
    resamples: usize,
    seed: u64,
    level: f64,
) -> Option<Estimate> {
    let strata = units.iter().map(|u| u.stratum + 1).max()?;
    let by_stratum: Vec<Vec<&Unit>> = (0..strata)
        .map(|s| units.iter().filter(|u| u.stratum == s).collect())
        .collect();
    let all: Vec<&Unit> = units.iter().collect();
    let value = statistic(&all, strata, stat);
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut drawn: Vec<&Unit> = Vec::with_capacity(units.len());
    let draws = (0..resamples)
        .map(|_| {
            drawn.clear();
            for group in by_stratum.iter().filter(|g| !g.is_empty()) {
                for _ in 0..group.len() {
                    drawn.push(group[rng.random_range(0..group.len())]);
                }
            }
            statistic(&drawn, strata, stat)
        })
        .collect();
    Some(summarise(value, draws, level))
}

/// Each side's runs `(failed, localized views)` resampled as an independent group, the pooled
/// rates' difference (the committed page's bootstrap; `None` when a side has no views).
pub fn unpaired(
    a: &[(f64, f64)],
    b: &[(f64, f64)],
    resamples: usize,
    seed: u64,
    level: f64,
) -> Option<Estimate> {
    let pooled = |v: &mut dyn Iterator<Item = (f64, f64)>| {
        let (f, n) = v.fold((0.0, 0.0), |s, r| (s.0 + r.0, s.1 + r.1));
        f / n
    };
    if a.is_empty() || b.is_empty() {
        return None;
    }
    let value = pooled(&mut a.iter().copied()) - pooled(&mut b.iter().copied());
    if !value.is_finite() {
        return None;
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let draws = (0..resamples)
        .map(|_| {
            let mut pick = |s: &[(f64, f64)]| -> f64 {
                let n = s.len();
                pooled(&mut (0..n).map(|_| s[rng.random_range(0..n)]))
            };
            pick(a) - pick(b)
        })
        .collect();
    Some(summarise(value, draws, level))
}

/// The mean of `values` (rates in [0, 1]) in percent with its percentile-bootstrap interval.
pub fn mean(values: &[f64], resamples: usize, seed: u64, level: f64) -> Option<(f64, f64, f64)> {
    let units: Vec<Unit> = values
        .iter()
        .map(|&v| Unit {
            stratum: 0,
            a: (v, 1.0),
            b: (0.0, 1.0),
        })
        .collect();
    paired(&units, Statistic::MeanOfStrata, resamples, seed, level).map(|e| (e.value, e.lo, e.hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(stratum: usize, a: f64, b: f64) -> Unit {
        Unit {
            stratum,
            a: (a, 1.0),
            b: (b, 1.0),
        }
    }

    #[test]
    fn strata_weigh_the_same_and_a_constant_difference_has_a_zero_width_interval() {
        // Stratum 0: three units of difference 0.1; stratum 1: one unit of difference 0.3.
        let units = [
            unit(0, 0.5, 0.4),
            unit(0, 0.2, 0.1),
            unit(0, 0.9, 0.8),
            unit(1, 0.6, 0.3),
        ];
        let e = paired(&units, Statistic::MeanOfStrata, 2000, 1, 0.95).unwrap();
        assert!((e.value - 20.0).abs() < 1e-12, "{e:?}");
        // Every unit of a stratum has the same difference: no resample can move the estimate.
        assert!(
            (e.lo - 20.0).abs() < 1e-9 && (e.hi - 20.0).abs() < 1e-9,
            "{e:?}"
        );
        assert_eq!(e.p, 0.0);
    }

    #[test]
    fn pairing_removes_the_variation_shared_by_both_sides() {
        // The problems differ a lot in difficulty, the two maps by a constant 5 points: paired,
        // the interval is a point; unpaired it is wide and holds 0.
        let rates = [0.05, 0.95, 0.3, 0.7, 0.1, 0.9, 0.5, 0.2];
        let units: Vec<Unit> = rates.iter().map(|&r| unit(0, r + 0.05, r)).collect();
        let e = paired(&units, Statistic::MeanOfStrata, 4000, 2, 0.95).unwrap();
        assert!(
            (e.lo - 5.0).abs() < 1e-9 && (e.hi - 5.0).abs() < 1e-9,
            "{e:?}"
        );
        let a: Vec<(f64, f64)> = rates.iter().map(|&r| (r + 0.05, 1.0)).collect();
        let b: Vec<(f64, f64)> = rates.iter().map(|&r| (r, 1.0)).collect();
        let u = unpaired(&a, &b, 4000, 2, 0.95).unwrap();
        assert!(
            (u.value - 5.0).abs() < 1e-9 && u.lo < 0.0 && u.hi > 10.0,
            "{u:?}"
        );
        assert!(u.p > 0.2, "{u:?}");
    }

    #[test]
    fn pooled_views_weigh_long_runs_more() {
        // a: one long run failing 1/10 and one short run failing 1/1; b: never fails.
        let units = [
            Unit {
                stratum: 0,
                a: (1.0, 10.0),
                b: (0.0, 10.0),
            },
            Unit {
                stratum: 0,
                a: (1.0, 1.0),
                b: (0.0, 1.0),
            },
        ];
        let pooled = paired(&units, Statistic::Pooled, 1000, 3, 0.95).unwrap();
        assert!((pooled.value - 100.0 * 2.0 / 11.0).abs() < 1e-9);
        let runs = [unit(0, 0.1, 0.0), unit(0, 1.0, 0.0)];
        let per_run = paired(&runs, Statistic::MeanOfStrata, 1000, 3, 0.95).unwrap();
        assert!((per_run.value - 55.0).abs() < 1e-9);
        assert!(paired(&[], Statistic::Pooled, 1000, 3, 0.95).is_none());
    }

    #[test]
    fn the_seed_fixes_the_interval() {
        let units: Vec<Unit> = (0..12)
            .map(|i| unit(i % 3, (i as f64 * 0.37) % 1.0, (i as f64 * 0.61) % 1.0))
            .collect();
        let a = paired(&units, Statistic::MeanOfStrata, 3000, 7, 0.95).unwrap();
        assert_eq!(
            a,
            paired(&units, Statistic::MeanOfStrata, 3000, 7, 0.95).unwrap()
        );
        assert_ne!(
            a,
            paired(&units, Statistic::MeanOfStrata, 3000, 8, 0.95).unwrap()
        );
    }
}
