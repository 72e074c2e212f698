//! The ROC AUC of a predictor for registration success (the Mann-Whitney probability that a
//! registered view scores higher than a failed one, ties counting half), with weights so that a
//! bootstrap resample (each cluster drawn `w` times) is one pass over the views sorted once.

/// One predictor's views sorted by score: `order` the view indices in ascending score, `ends`
/// the end of each group of equal scores in `order`.
#[derive(Debug, Clone)]
pub struct Sorted {
    order: Vec<u32>,
    ends: Vec<u32>,
}

impl Sorted {
    /// `scores` (finite) sorted.
    pub fn new(scores: &[f64]) -> Self {
        let mut order: Vec<u32> = (0..scores.len() as u32).collect();
        order.sort_by(|&a, &b| scores[a as usize].total_cmp(&scores[b as usize]));
        let mut ends = Vec::new();
        for k in 1..=order.len() {
            if k == order.len()
                || scores[order[k] as usize].to_bits() != scores[order[k - 1] as usize].to_bits()
            {
                ends.push(k as u32);
            }
        }
        Self { order, ends }
    }

    /// The AUC of the views weighted by `weight[i]` with outcomes `success[i]`; NaN without a
    /// weighted success or failure.
    pub fn auc(&self, success: &[bool], weight: &[f64]) -> f64 {
        let (mut below, mut num, mut ws_all) = (0.0, 0.0, 0.0);
        let mut start = 0usize;
        for &end in &self.ends {
            let (mut ws, mut wf) = (0.0, 0.0);
            for &i in &self.order[start..end as usize] {
                let w = weight[i as usize];
                if success[i as usize] {
                    ws += w;
                } else {
                    wf += w;
                }
            }
            num += ws * (below + 0.5 * wf);
            below += wf;
            ws_all += ws;
            start = end as usize;
        }
        if ws_all > 0.0 && below > 0.0 {
            num / (ws_all * below)
        } else {
            f64::NAN
        }
    }

    /// The ROC curve `(false-positive rate, true-positive rate)` from the strictest threshold to
    /// the loosest, one point per group of equal scores (unweighted).
    pub fn roc(&self, success: &[bool]) -> Vec<(f64, f64)> {
        let p = success.iter().filter(|&&s| s).count() as f64;
        let n = success.len() as f64 - p;
        let (mut tp, mut fp) = (0.0, 0.0);
        let mut out = vec![(0.0, 0.0)];
        let mut end_prev = self.order.len();
        for &start in self.ends.iter().rev().skip(1).chain(std::iter::once(&0)) {
            for &i in &self.order[start as usize..end_prev] {
                if success[i as usize] {
                    tp += 1.0;
                } else {
                    fp += 1.0;
                }
            }
            end_prev = start as usize;
            out.push((fp / n, tp / p));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AUC by its definition: over all (success, failure) pairs.
    fn brute(scores: &[f64], success: &[bool], w: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..scores.len() {
            for j in 0..scores.len() {
                if success[i] && !success[j] {
                    let ww = w[i] * w[j];
                    den += ww;
                    num += ww
                        * if scores[i] > scores[j] {
                            1.0
                        } else if scores[i] == scores[j] {
                            0.5
                        } else {
                            0.0
                        };
                }
            }
        }
        num / den
    }

    #[test]
    fn the_weighted_pass_is_the_pairwise_definition_with_ties() {
        let scores = [3.0, 1.0, 2.0, 2.0, 5.0, 1.0, 4.0, 2.0, 0.5];
        let success = [true, false, true, false, true, true, false, false, true];
        let w = [1.0, 2.0, 0.0, 1.0, 3.0, 1.0, 1.0, 2.0, 1.0];
        let s = Sorted::new(&scores);
        let ones = vec![1.0; scores.len()];
        assert!((s.auc(&success, &ones) - brute(&scores, &success, &ones)).abs() < 1e-15);
        assert!((s.auc(&success, &w) - brute(&scores, &success, &w)).abs() < 1e-15);
    }

    #[test]
    fn separation_gives_one_reversal_zero_and_a_constant_one_half() {
        let success = [false, false, true, true];
        let ones = [1.0; 4];
        assert_eq!(Sorted::new(&[1.0, 2.0, 3.0, 4.0]).auc(&success, &ones), 1.0);
        assert_eq!(Sorted::new(&[4.0, 3.0, 2.0, 1.0]).auc(&success, &ones), 0.0);
        assert_eq!(Sorted::new(&[7.0; 4]).auc(&success, &ones), 0.5);
        assert!(
            Sorted::new(&[1.0, 2.0])
                .auc(&[true, true], &[1.0; 2])
                .is_nan()
        );
    }

    #[test]
    fn the_roc_runs_from_the_origin_to_one_one_and_its_area_is_the_auc() {
        let scores = [3.0, 1.0, 2.0, 2.0, 5.0, 1.0, 4.0, 2.0, 0.5];
        let success = [true, false, true, false, true, true, false, false, true];
        let s = Sorted::new(&scores);
        let roc = s.roc(&success);
        assert_eq!(roc.first(), Some(&(0.0, 0.0)));
        assert_eq!(roc.last(), Some(&(1.0, 1.0)));
        let area: f64 = roc
            .windows(2)
            .map(|w| (w[1].0 - w[0].0) * (w[1].1 + w[0].1) / 2.0)
            .sum();
        assert!((area - s.auc(&success, &[1.0; 9])).abs() < 1e-12);
    }
}
