//! The parameters of the warehouse mapping (`experiments/config/map_warehouse.toml`).

use fif_colmap::{LandmarkFilter, MappingConfig};
use fif_scene::SurveyConfig;
use serde::{Deserialize, Serialize};

use crate::harness::{HarnessError, Result};
use crate::planning::condition;

/// The config.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Seed of the warehouse.
    pub scene_seed: u64,
    /// Scene conditions to map (`dense`, `paper-like`).
    pub conditions: Vec<String>,
    /// Landmark sets to export (`r<px>-a<deg>`: the paper's r2-a20 and r1-a30).
    pub filters: Vec<String>,
    /// Seed of the COLMAP bridge.
    pub colmap_seed: u64,
    /// COLMAP's mapping (features, pairs, threads) and the dense condition's survey grid
    /// (spacing, rows, heights, headings).
    pub mapping: MappingConfig,
    /// The paper-like condition's survey: passes along the lanes looking forward.
    pub survey: SurveyConfig,
}

impl Config {
    /// What serde cannot check; the parsed filters.
    pub fn check(&self) -> Result<Vec<LandmarkFilter>> {
        for c in &self.conditions {
            condition(c).map_err(HarnessError::Experiment)?;
        }
        self.filters
            .iter()
            .map(|s| {
                LandmarkFilter::parse(s).ok_or_else(|| {
                    HarnessError::Experiment(format!(
                        "filters: '{s}' is not r<px>-a<deg> (e.g. r2-a20)"
                    ))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_paper_like_survey_is_the_frozen_one() {
        let text = std::fs::read_to_string("config/map_warehouse.toml").unwrap();
        let c: Config = toml::from_str(&text).unwrap();
        assert_eq!(c.survey, SurveyConfig::paper_like());
        assert_eq!(c.check().unwrap().len(), c.filters.len());
    }
}
