//! The accuracy config (`experiments/config/accuracy.toml`; the quick overlay
//! `accuracy.quick.toml`).

use serde::{Deserialize, Serialize};

use crate::MapName;
use crate::harness::{HarnessError, Result};

/// Parameters of Table `tb:sim_fim_acc`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Uniform landmarks in the paper's box.
    pub landmarks: usize,
    /// Their seed.
    pub landmark_seed: u64,
    /// Random query poses in 0.8x the field range.
    pub poses: usize,
    /// Their seed.
    pub pose_seed: u64,
    /// Information maps in the paper's notation (`Q-I-0.5`, `G-I-70`, `P-I-8`).
    pub maps: Vec<String>,
}

impl Config {
    /// Every map must parse and be an information field (V-I-x).
    pub fn check(&self) -> Result<()> {
        for m in &self.maps {
            let name: MapName = m.parse().map_err(HarnessError::Experiment)?;
            if name.kind() != Some(fif_core::FactorKind::Information) {
                return Err(HarnessError::Experiment(format!(
                    "{m}: accuracy needs an information field (V-I-x)"
                )));
            }
        }
        Ok(())
    }
}
