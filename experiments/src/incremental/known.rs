//! The landmarks in the order they become known along the path: the block field's landmark
//! indices (landmark `i` of the field is `order[i]` of the world's list).

use fif_core::{Point3, Vector3};

use super::observe::FirstSeen;

/// Landmarks sorted by the step that first observed them (ties in list order).
#[derive(Debug, Clone)]
pub struct KnownOrder {
    /// World indices of the observed landmarks, in the order they become known.
    pub order: Vec<usize>,
    /// Their positions, in that order.
    pub points: Vec<Point3>,
    /// Their view directions, in that order.
    pub views: Vec<Vector3>,
    /// `known[k]`: how many are known after step `k` (so step `k` adds
    /// `known[k] - known[k - 1]`).
    pub known: Vec<usize>,
}

impl KnownOrder {
    /// The order of `landmarks` given their first observations over a path of `steps` poses.
    pub fn new(landmarks: &[Point3], first: &[Option<FirstSeen>], steps: usize) -> Self {
        let mut seen: Vec<(usize, usize, Vector3)> = first
            .iter()
            .enumerate()
            .filter_map(|(i, f)| f.map(|f| (f.step, i, f.view)))
            .collect();
        seen.sort_by_key(|&(step, i, _)| (step, i));
        let mut known = vec![0usize; steps];
        for &(step, _, _) in &seen {
            if step < steps {
                known[step] += 1;
            }
        }
        for k in 1..steps {
            known[k] += known[k - 1];
        }
        Self {
            order: seen.iter().map(|s| s.1).collect(),
            points: seen.iter().map(|s| landmarks[s.1]).collect(),
            views: seen.iter().map(|s| s.2).collect(),
            known,
        }
    }

    /// The landmarks step `k` makes known (field indices).
    pub fn new_at(&self, k: usize) -> std::ops::Range<usize> {
        let start = if k == 0 { 0 } else { self.known[k - 1] };
        start..self.known[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn landmarks_are_ordered_by_their_first_step() {
        let p = |x: f64| Point3::new(x, 0.0, 0.0);
        let f = |step: usize| {
            Some(FirstSeen {
                step,
                view: Vector3::x(),
            })
        };
        let order = KnownOrder::new(
            &[p(0.0), p(1.0), p(2.0), p(3.0)],
            &[f(2), None, f(0), f(2)],
            4,
        );
        assert_eq!(order.order, vec![2, 0, 3]);
        assert_eq!(order.points, vec![p(2.0), p(0.0), p(3.0)]);
        assert_eq!(order.known, vec![1, 1, 3, 3]);
        assert_eq!(order.new_at(0), 0..1);
        assert_eq!(order.new_at(1), 1..1);
        assert_eq!(order.new_at(2), 1..3);
    }
}
