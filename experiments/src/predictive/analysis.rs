//! The statistics step: per condition and population, the views of every landmark set with the
//! predictors' AUCs, a cluster bootstrap that draws every predictor of a view together (paired),
//! and the claims under the config's rules.

use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

use super::auc::Sorted;
use super::predictor::{Population, Predictor, Row};

/// The views of one condition and population, by landmark set, that every predictor scores.
pub struct Sample {
    /// The landmark sets with views, in config order.
    pub sets: Vec<String>,
    /// The predictors, maps first.
    pub predictors: Vec<Predictor>,
    /// Per set: the outcome of each kept view.
    success: Vec<Vec<bool>>,
    /// Per set: each kept view's cluster.
    cluster: Vec<Vec<usize>>,
    /// Per set and predictor: the views sorted by score.
    sorted: Vec<Vec<Sorted>>,
    /// Per cluster: its stratum.
    stratum: Vec<usize>,
    /// Per set: views kept, and views dropped (outside the fields' region or without a value).
    pub counts: Vec<(usize, usize)>,
}

/// An estimate with its percentile interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// On the data.
    pub value: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Sample {
    /// The views of `rows` in `population` of `condition`, set by set (`sets` in order), scored
    /// by `predictors` (a view without a finite value of every predictor is dropped). Planned
    /// runs are clusters within their set's stratum; a free pose is one cluster across the sets.
    pub fn new(
        rows: &[Row],
        condition: &str,
        population: Population,
        sets: &[String],
        predictors: &[Predictor],
    ) -> Self {
        // Each cluster's index, in the order of first appearance.
        let mut units: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        let mut stratum = Vec::new();
        let mut s = Self {
            sets: Vec::new(),
            predictors: predictors.to_vec(),
            success: Vec::new(),
            cluster: Vec::new(),
            sorted: Vec::new(),
            stratum: Vec::new(),
            counts: Vec::new(),
        };
        for set in sets {
            let all: Vec<&Row> = rows
                .iter()
                .filter(|r| {
                    r.condition == condition && r.population == population && &r.landmarks == set
                })
                .collect();
            if all.is_empty() {
                continue;
            }
            let scored = |r: &&&Row| {
                r.inside
                    && predictors
                        .iter()
                        .all(|p| p.column().is_some_and(|c| r.get(c).is_finite()))
            };
            let kept: Vec<&Row> = all.iter().filter(scored).copied().collect();
            let set_index = s.sets.len();
            let mut cl = Vec::with_capacity(kept.len());
            for r in &kept {
                let name = match population {
                    Population::Planned => format!("{set}/{}", r.unit),
                    Population::Free => r.unit.clone(),
                };
                let next = units.len();
                let k = *units.entry(name).or_insert_with(|| {
                    stratum.push(match population {
                        Population::Planned => set_index,
                        Population::Free => 0,
                    });
                    next
                });
                cl.push(k);
            }
            s.sorted.push(
                predictors
                    .iter()
                    .map(|p| {
                        let c = p.column().expect("checked above");
                        Sorted::new(&kept.iter().map(|r| r.get(c)).collect::<Vec<_>>())
                    })
                    .collect(),
            );
            s.success.push(kept.iter().map(|r| r.success).collect());
            s.counts.push((kept.len(), all.len() - kept.len()));
            s.cluster.push(cl);
            s.sets.push(set.clone());
        }
        s.stratum = stratum;
        s
    }

    /// Whether there are views.
    pub fn is_empty(&self) -> bool {
        self.sets.is_empty()
    }

    /// The AUC of every set and predictor (`[set * predictors + predictor]`) with clusters drawn
    /// `w[cluster]` times.
    fn aucs(&self, w: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.sets.len() * self.predictors.len());
        for (k, sorted) in self.sorted.iter().enumerate() {
            let weight: Vec<f64> = self.cluster[k].iter().map(|&c| w[c]).collect();
            for s in sorted {
                out.push(s.auc(&self.success[k], &weight));
            }
        }
        out
    }

    /// The AUCs on the data and under `resamples` cluster resamples within strata.
    pub fn bootstrap(&self, resamples: usize, seed: u64) -> Draws {
        let n = self.stratum.len();
        let point = self.aucs(&vec![1.0; n]);
        let strata = self.stratum.iter().map(|s| s + 1).max().unwrap_or(0);
        let members: Vec<Vec<usize>> = (0..strata)
            .map(|s| (0..n).filter(|&c| self.stratum[c] == s).collect())
            .collect();
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let draws = (0..resamples)
            .map(|_| {
                let mut w = vec![0.0; n];
                for m in members.iter().filter(|m| !m.is_empty()) {
                    for _ in 0..m.len() {
                        w[m[rng.random_range(0..m.len())]] += 1.0;
                    }
                }
                self.aucs(&w)
            })
            .collect();
        Draws {
            predictors: self.predictors.len(),
            point,
            draws,
        }
    }

    /// The ROC curve of predictor `p` in set `k`.
    pub fn roc(&self, k: usize, p: usize) -> Vec<(f64, f64)> {
        self.sorted[k][p].roc(&self.success[k])
    }

    /// Views and registered views of set `k`.
    pub fn outcomes(&self, k: usize) -> (usize, usize) {
        let s = &self.success[k];
        (s.len(), s.iter().filter(|&&x| x).count())
    }
}

/// The AUC of `(set, predictor)` in one resample (or on the data).
pub type Auc<'a> = dyn Fn(usize, usize) -> f64 + 'a;

/// A statistic of one resample's AUCs.
pub type Statistic<'a> = dyn Fn(&Auc<'_>) -> f64 + 'a;

/// The bootstrap's AUCs: on the data and per resample, `[set * predictors + predictor]`.
pub struct Draws {
    predictors: usize,
    point: Vec<f64>,
    draws: Vec<Vec<f64>>,
}

impl Draws {
    /// The estimate of `f` (of one AUC vector, indexed by `(set, predictor)`) with its
    /// percentile interval at `level` (resamples where `f` is not finite are left out).
    pub fn estimate(&self, level: f64, f: &Statistic<'_>) -> Estimate {
        let at = |v: &Vec<f64>| {
            let get = |k: usize, p: usize| v[k * self.predictors + p];
            f(&get)
        };
        let mut d: Vec<f64> = self
            .draws
            .iter()
            .map(at)
            .filter(|x| x.is_finite())
            .collect();
        d.sort_by(f64::total_cmp);
        let tail = (1.0 - level) / 2.0;
        let q = |x: f64| {
            if d.is_empty() {
                f64::NAN
            } else {
                crate::quantile(&d, x)
            }
        };
        Estimate {
            value: at(&self.point),
            lo: q(tail),
            hi: q(1.0 - tail),
        }
    }
}

/// One claim's outcome in one population (or the condition's, `population` = `both`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRow {
    /// Condition.
    pub condition: String,
    /// `planned`, `free` or `both` (the condition's verdict).
    pub population: String,
    /// `C1`, `C2`, `C3`.
    pub claim: String,
    /// What is estimated (`GP-det - 0.5`, `mean det - trace`, `PC: det - trace`).
    pub term: String,
    /// Whether this row decides the claim (else it is shown beside it).
    pub decides: bool,
    /// The estimate (mean over landmark sets).
    pub estimate: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// The interval's level.
    pub level: f64,
    /// `reproduced`, `not reproduced`, `inconclusive`, `not run` (empty for rows that do not
    /// decide).
    pub verdict: String,
}

/// The verdict of an interval that supports the claim above 0 and contradicts it below (an
/// interval that is not defined, such as the AUC of views that all failed, decides nothing).
pub fn verdict_above_zero(e: &Estimate) -> &'static str {
    if !(e.lo.is_finite() && e.hi.is_finite()) {
        "inconclusive"
    } else if e.lo > 0.0 {
        "reproduced"
    } else if e.hi <= 0.0 {
        "not reproduced"
    } else {
        "inconclusive"
    }
}

/// The condition's verdict from its populations' (the config's rule).
pub fn combine(verdicts: &[&str]) -> &'static str {
    if verdicts.is_empty() || verdicts.contains(&"not run") {
        "not run"
    } else if verdicts.iter().all(|v| *v == "reproduced") {
        "reproduced"
    } else if verdicts.contains(&"not reproduced") {
        "not reproduced"
    } else {
        "inconclusive"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_follow_the_rules() {
        let e = |lo, hi| Estimate { value: 0.0, lo, hi };
        assert_eq!(verdict_above_zero(&e(0.1, 0.2)), "reproduced");
        assert_eq!(verdict_above_zero(&e(-0.2, 0.0)), "not reproduced");
        assert_eq!(verdict_above_zero(&e(-0.1, 0.1)), "inconclusive");
        assert_eq!(verdict_above_zero(&e(f64::NAN, 0.1)), "inconclusive");
        assert_eq!(combine(&["reproduced", "reproduced"]), "reproduced");
        assert_eq!(combine(&["reproduced", "not reproduced"]), "not reproduced");
        assert_eq!(combine(&["reproduced", "inconclusive"]), "inconclusive");
        assert_eq!(combine(&["reproduced", "not run"]), "not run");
        assert_eq!(combine(&[]), "not run");
    }
}
