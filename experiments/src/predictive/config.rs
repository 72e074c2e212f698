//! The parameters of the predictive-validity experiment (`experiments/config/predictive.toml`,
//! the single source; its comments state the claims' rules, written before the run).

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};
use crate::planning::MapVariant;

/// The free-space sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Free {
    /// Camera poses per condition.
    pub poses: usize,
    /// Poses per case.
    pub per_case: usize,
    /// Seed of the sample.
    pub seed: u64,
}

/// How the claims are decided.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rules {
    /// Interval level.
    pub level: f64,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Bootstrap seed.
    pub seed: u64,
}

/// The matchability learned from the SfM tracks (issue 28 item 3): a field built with it as the
/// landmark selection, compared with the same field built with the view cone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tracks {
    /// The tracks variant (`GP-det-tracks`).
    pub map: String,
    /// The variant of `maps` it is compared with (`GP-det`).
    pub against: String,
}

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Scene conditions.
    pub conditions: Vec<String>,
    /// Landmark sets (each registered against its own SfM model, as plan_eval does).
    pub landmark_sets: Vec<String>,
    /// The information maps evaluated (labels of `MapVariant::PAPER`, No Info excluded).
    pub maps: Vec<String>,
    /// RRT*'s config: the maps' build spec and thresholds, the sampling bounds, the mount.
    pub rrt_config: PathBuf,
    /// plan_eval's config: the registration options and the outcome's floors.
    pub plan_eval_config: PathBuf,
    /// Distance range of the FoV-count baseline (m).
    pub fov_range_m: (f64, f64),
    /// The free-space sample.
    pub free: Free,
    /// The claims' rules.
    pub rules: Rules,
    /// The tracks' matchability and its comparison (claim C4); none: not evaluated.
    #[serde(default)]
    pub tracks: Option<Tracks>,
}

impl Config {
    /// The maps, checked: information variants with a column in the rows.
    pub fn variants(&self) -> Result<Vec<MapVariant>> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        let vs = MapVariant::parse_all(&self.maps).map_err(HarnessError::Experiment)?;
        if vs.is_empty() {
            return bad("maps must not be empty".into());
        }
        for v in &vs {
            if super::predictor::Predictor::Map(*v).column().is_none() {
                return bad(format!(
                    "maps: '{}' has no column (the paper's eight information variants have)",
                    v.label()
                ));
            }
        }
        Ok(vs)
    }

    /// The tracks variant and the variant it is compared with, checked (None without `tracks`).
    pub fn tracks_pair(&self) -> Result<Option<(MapVariant, MapVariant)>> {
        let Some(t) = &self.tracks else {
            return Ok(None);
        };
        let bad = |why: String| Err(HarnessError::Experiment(why));
        let map = MapVariant::parse(&t.map).map_err(HarnessError::Experiment)?;
        let against = MapVariant::parse(&t.against).map_err(HarnessError::Experiment)?;
        if !map.uses_tracks() || super::predictor::Predictor::Map(map).column().is_none() {
            return bad(format!(
                "tracks.map: '{}' is not a tracks variant with a column (GP-det-tracks is)",
                t.map
            ));
        }
        if !self.variants()?.contains(&against) {
            return bad(format!("tracks.against: '{}' is not among maps", t.against));
        }
        Ok(Some((map, against)))
    }

    /// Every map evaluated: `maps`, then the tracks variant.
    pub fn all_maps(&self) -> Result<Vec<MapVariant>> {
        let mut v = self.variants()?;
        if let Some((t, _)) = self.tracks_pair()? {
            v.push(t);
        }
        Ok(v)
    }

    /// What serde cannot check.
    pub fn check(&self) -> Result<()> {
        let bad = |why: String| Err(HarnessError::Experiment(why));
        self.variants()?;
        self.tracks_pair()?;
        if self.conditions.is_empty() || self.landmark_sets.is_empty() {
            return bad("conditions and landmark_sets must not be empty".into());
        }
        for c in &self.conditions {
            crate::planning::condition(c).map_err(HarnessError::Experiment)?;
        }
        let (lo, hi) = self.fov_range_m;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi) {
            return bad(format!("fov_range_m = ({lo}, {hi}): need 0 <= lo < hi"));
        }
        if self.free.per_case == 0 {
            return bad("free.per_case must be > 0".into());
        }
        let r = &self.rules;
        if !(r.level > 0.0 && r.level < 1.0) || r.resamples < 10 {
            return bad(format!(
                "rules: level {} must be in (0, 1) and resamples {} at least 10",
                r.level, r.resamples
            ));
        }
        Ok(())
    }
}
