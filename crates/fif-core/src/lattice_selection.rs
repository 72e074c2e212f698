//! A landmark selector precomputed at every lattice point: [`LatticeSelection`] evaluates an
//! expensive selector (a view cone, a distance range and a ray-cast line of sight, say) once per
//! lattice point and landmark, keeps one bit each, and answers from the bits at lattice points.
//! Several field builds over the same lattice and landmarks (the map variants of the planning
//! experiments) then share one evaluation. Positions off the lattice fall back to the selector.

use rayon::prelude::*;

use crate::{LandmarkSelector, Lattice, Point3, Vector3};

/// `selector` evaluated once at every point of a lattice (a bit per point and landmark).
#[derive(Debug, Clone)]
pub struct LatticeSelection<S> {
    lattice: Lattice,
    n_landmarks: usize,
    bits: Vec<u64>,
    fallback: S,
}

impl<S: LandmarkSelector> LatticeSelection<S> {
    /// Evaluates `selector` at every point of `lattice` for every landmark (in parallel).
    pub fn compute(lattice: &Lattice, landmarks: &[Point3], selector: S) -> Self {
        let n = landmarks.len();
        let words = n.div_ceil(64);
        let mut bits = vec![0u64; lattice.len() * words];
        bits.par_chunks_mut(words.max(1))
            .enumerate()
            .for_each(|(k, row)| {
                let p = lattice.point_flat(k);
                for (i, l) in landmarks.iter().enumerate() {
                    if selector.admits(&p, i, l) {
                        row[i / 64] |= 1 << (i % 64);
                    }
                }
            });
        Self {
            lattice: *lattice,
            n_landmarks: n,
            bits,
            fallback: selector,
        }
    }

    /// Mean number of admitted landmarks per lattice point.
    pub fn mean_admitted(&self) -> f64 {
        let total: u64 = self.bits.iter().map(|w| w.count_ones() as u64).sum();
        total as f64 / self.lattice.len().max(1) as f64
    }

    /// The selector used off the lattice.
    pub fn fallback(&self) -> &S {
        &self.fallback
    }

    fn lattice_index(&self, p: &Vector3) -> Option<usize> {
        let i = self.lattice.nearest(p).ok()?;
        let q = self.lattice.point(i);
        ((q - p).norm() <= 1e-9).then(|| self.lattice.flat(i))
    }
}

impl<S: LandmarkSelector> LandmarkSelector for LatticeSelection<S> {
    fn admits(&self, position: &Vector3, index: usize, landmark: &Point3) -> bool {
        match self.lattice_index(position) {
            Some(k) if index < self.n_landmarks => {
                let words = self.n_landmarks.div_ceil(64);
                self.bits[k * words + index / 64] >> (index % 64) & 1 == 1
            }
            _ => self.fallback.admits(position, index, landmark),
        }
    }
    fn describe(&self) -> String {
        self.fallback.describe()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Admits landmarks within 1.2 m.
    struct Near;

    impl LandmarkSelector for Near {
        fn admits(&self, p: &Vector3, _: usize, l: &Point3) -> bool {
            (l.coords - p).norm() <= 1.2
        }
        fn describe(&self) -> String {
            "near".into()
        }
    }

    #[test]
    fn the_bits_agree_with_the_selector_on_and_off_the_lattice() {
        let lattice = Lattice::new([0.0; 3], [2.0, 2.0, 1.0], 0.5).unwrap();
        let landmarks: Vec<Point3> = (0..70)
            .map(|i| Point3::new(0.03 * i as f64, 0.02 * i as f64, 0.5))
            .collect();
        let sel = LatticeSelection::compute(&lattice, &landmarks, Near);
        for k in 0..lattice.len() {
            let p = lattice.point_flat(k);
            for (i, l) in landmarks.iter().enumerate() {
                assert_eq!(
                    sel.admits(&p, i, l),
                    Near.admits(&p, i, l),
                    "point {k}, landmark {i}"
                );
            }
        }
        let off = Vector3::new(0.26, 0.3, 0.4);
        assert_eq!(
            sel.admits(&off, 3, &landmarks[3]),
            Near.admits(&off, 3, &landmarks[3])
        );
        assert!(sel.mean_admitted() > 0.0);
    }
}
