//! A per-phase profile of a field build: the time of each phase of the positional factor
//! ([`crate::factor::Phase`]) summed over every lattice point on one thread, with the admitted
//! landmarks that size the work (what `just bench-core` and the `timing` experiment set beside the
//! machine's limits).

use std::time::Instant;

use super::Lattice;
use crate::Point3;
use crate::error::Result;
use crate::factor::{FactorKind, FactorScratch, Phase, PhaseClock, positional_factor_clocked};
use crate::limits::check_sigma;
use crate::predicate::LandmarkSelector;
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// Seconds per phase of a build on one thread.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildProfile {
    /// Seconds of each phase, in the order of [`Phase::ALL`].
    pub seconds: [f64; 5],
    /// Lattice points.
    pub points: usize,
    /// Landmarks admitted, summed over the lattice points.
    pub admitted: usize,
}

impl BuildProfile {
    /// Seconds of `phase`.
    pub fn of(&self, phase: Phase) -> f64 {
        self.seconds[phase as usize]
    }

    /// Seconds of all phases.
    pub fn total(&self) -> f64 {
        self.seconds.iter().sum()
    }
}

/// A [`PhaseClock`] that adds the time since its last lap to the phase named.
struct Stopwatch {
    last: Instant,
    seconds: [f64; 5],
}

impl PhaseClock for Stopwatch {
    fn lap(&mut self, phase: Phase) {
        let now = Instant::now();
        self.seconds[phase as usize] += (now - self.last).as_secs_f64();
        self.last = now;
    }
}

/// Profiles building the factors of `kind` with `model` over `lattice` (the landmarks that
/// `selector` admits at each point, bearing noise `sigma`), on the calling thread. The factors
/// are computed as [`super::Field::build`] computes them, and dropped.
pub fn profile_build<P: LandmarkSelector + ?Sized>(
    model: &VisibilityModel,
    kind: FactorKind,
    lattice: &Lattice,
    landmarks: &[Point3],
    selector: &P,
    sigma: f64,
) -> Result<BuildProfile> {
    check_sigma(sigma)?;
    let inv_sigma2 = 1.0 / (sigma * sigma);
    let mut scratch = FactorScratch::new(model, landmarks.len());
    let mut out = vec![0.0; model.len() * kind.width()];
    let mut admitted = 0;
    let mut watch = Stopwatch {
        last: Instant::now(),
        seconds: [0.0; 5],
    };
    for k in 0..lattice.len() {
        let t = lattice.point_flat(k);
        admitted += landmarks
            .iter()
            .enumerate()
            .filter(|(i, p)| selector.admits(&t, *i, p))
            .count();
        watch.last = Instant::now();
        positional_factor_clocked(
            model,
            kind,
            &t,
            landmarks,
            selector,
            inv_sigma2,
            &mut scratch,
            &mut out,
            &mut watch,
        );
        std::hint::black_box(&out);
    }
    Ok(BuildProfile {
        seconds: watch.seconds,
        points: lattice.len(),
        admitted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::factor::{NoClock, positional_factor};
    use crate::visibility::QuadraticVisibility;
    use crate::{AllLandmarks, GpVisibility, Vector3};

    /// A clock behind a trait object (so that one closure serves every clock).
    struct Dyn<'a>(&'a mut dyn PhaseClock);

    impl PhaseClock for Dyn<'_> {
        fn lap(&mut self, phase: Phase) {
            self.0.lap(phase);
        }
    }

    /// Records the order of the laps.
    struct Order(Vec<Phase>);

    impl PhaseClock for Order {
        fn lap(&mut self, phase: Phase) {
            self.0.push(phase);
        }
    }

    fn landmarks() -> Vec<Point3> {
        (0..300)
            .map(|i| {
                let a = i as f64 * 0.37;
                Point3::new(3.0 * a.cos(), 3.0 * a.sin(), (i % 7) as f64 * 0.3 - 1.0)
            })
            .collect()
    }

    #[test]
    fn the_clocked_factor_is_the_factor_bit_for_bit_and_laps_in_order() {
        let lm = landmarks();
        let t = Vector3::new(0.2, -0.1, 0.3);
        let models: [VisibilityModel; 2] = [
            GpVisibility::shipped(70).expect("shipped").into(),
            QuadraticVisibility::new(std::f64::consts::FRAC_PI_4, 0.5)
                .expect("valid")
                .into(),
        ];
        for model in &models {
            for kind in [FactorKind::Information, FactorKind::Trace] {
                let n = model.len() * kind.width();
                let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
                let mut s = FactorScratch::new(model, lm.len());
                positional_factor(model, kind, &t, &lm, &AllLandmarks, 1.0, &mut s, &mut a);
                let clocked =
                    |b: &mut Vec<f64>, s: &mut FactorScratch, clock: &mut dyn PhaseClock| {
                        positional_factor_clocked(
                            model,
                            kind,
                            &t,
                            &lm,
                            &AllLandmarks,
                            1.0,
                            s,
                            b,
                            &mut Dyn(clock),
                        )
                    };
                let mut order = Order(Vec::new());
                clocked(&mut b, &mut s, &mut order);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&a), bits(&b), "{} {kind:?}", model.name());
                assert_eq!(order.0.first(), Some(&Phase::Select));
                assert_eq!(order.0.last(), Some(&Phase::Map));
                assert!(order.0.contains(&Phase::Samples) && order.0.contains(&Phase::Product));
                clocked(&mut b, &mut s, &mut NoClock);
                assert_eq!(bits(&a), bits(&b));
            }
        }
    }

    #[test]
    fn the_profile_counts_every_point_and_admitted_landmark() {
        let lm = landmarks();
        let lattice = Lattice::new([-1.0, -1.0, -0.5], [1.0, 1.0, 0.5], 0.5).expect("valid");
        let model: VisibilityModel = GpVisibility::shipped(30).expect("shipped").into();
        let range = crate::DistanceRange { min: 0.0, max: 3.5 };
        let p = profile_build(&model, FactorKind::Information, &lattice, &lm, &range, 1.0)
            .expect("profiles");
        assert_eq!(p.points, lattice.len());
        let expected: usize = (0..lattice.len())
            .map(|k| {
                let t = lattice.point_flat(k);
                lm.iter().filter(|l| (l.coords - t).norm() <= 3.5).count()
            })
            .sum();
        assert_eq!(p.admitted, expected);
        assert!(p.of(Phase::Samples) > 0.0 && p.of(Phase::Product) > 0.0);
        assert!((p.total() - p.seconds.iter().sum::<f64>()).abs() < 1e-15);
        assert!(profile_build(&model, FactorKind::Trace, &lattice, &lm, &range, -1.0).is_err());
    }
}
