//! The information threshold `eps_FIM` of Sec. V-B: the mean metric, at the identity pose, of maps
//! built from random landmark sets that "can just be localized" (`M` landmarks in the FoV at
//! `d_min..d_max`). The sets themselves are drawn, seeded, by `fif-sim`
//! (`fif_sim::threshold_landmark_sets`); the core averages over them for any map type.
//!
//! For a field this equals querying a field whose lattice contains the origin at the origin
//! (a lattice point's factor is the direct sum there), so the map is built with
//! [`crate::DirectMap`] directly.

use crate::error::{FifError, Result};
use crate::information_map::InformationMap;
use crate::metric::{Metric, mineig};
use crate::pose::Pose;
use crate::{Point3, Vector3};

/// Relative eigenvalue floor below which a threshold sample's FIM counts as degenerate and is
/// left out of the mean (the paper's suggested rank / condition check).
pub const DEGENERATE_RELATIVE_EIGENVALUE: f64 = 1e-12;

/// The estimated threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdEstimate {
    /// `eps_FIM`, the mean over the usable sets.
    pub epsilon: f64,
    /// Standard deviation over the usable sets.
    pub std_dev: f64,
    /// Sets used.
    pub n_used: usize,
    /// Sets left out as degenerate.
    pub n_degenerate: usize,
}

/// Averages `metric` at the identity pose over the maps `make_map(set)` for each set.
pub fn information_threshold<M, F>(
    sets: &[Vec<Point3>],
    metric: Metric,
    make_map: F,
) -> Result<ThresholdEstimate>
where
    M: InformationMap,
    F: Fn(&[Point3]) -> Result<M>,
{
    if sets.is_empty() {
        return Err(FifError::InvalidParameter {
            what: "threshold sets".into(),
            value: "0".into(),
            why: "need at least one set".into(),
        });
    }
    let pose = Pose::from_translation(Vector3::zeros());
    let mut values = Vec::with_capacity(sets.len());
    let mut n_degenerate = 0;
    for set in sets {
        let map = make_map(set)?;
        if map.provides_fim() {
            let fim = map.fim(&pose)?;
            let e = fim.symmetric_eigenvalues();
            let scale = e.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            // `scale` is a fold of `max` from 0, never NaN: `<= 0` is exact.
            if scale <= 0.0 || mineig::min_eig(&fim).abs() <= DEGENERATE_RELATIVE_EIGENVALUE * scale
            {
                n_degenerate += 1;
                continue;
            }
        }
        match metric.eval(&map, &pose) {
            Ok(v) if v.is_finite() => values.push(v),
            Ok(_) | Err(FifError::DegenerateFim { .. }) => n_degenerate += 1,
            Err(e) => return Err(e),
        }
    }
    if values.is_empty() {
        return Err(FifError::InvalidParameter {
            what: "threshold sets".into(),
            value: sets.len().to_string(),
            why: "every set gave a degenerate FIM".into(),
        });
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    Ok(ThresholdEstimate {
        epsilon: mean,
        std_dev: var.sqrt(),
        n_used: values.len(),
        n_degenerate,
    })
}
