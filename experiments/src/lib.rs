//! The paper's experiments on one harness (see `experiments/README.md`).
//!
//! - [`harness`]: the [`harness::Experiment`] trait and the one runner (CLI, config + quick
//!   overlay, resume per case, parallel cases, `--shard`, provenance, tables from rows);
//! - [`layout`]: the only code that knows result paths; [`paper`]: the paper's numbers;
//! - one module per experiment ([`accuracy`], [`timing`], [`scaling`], [`optimal_views`],
//!   [`smoothness`], [`visibility_models`]), each with its section of the results page ([`page`]);
//! - Section VI-B on the same harness: [`map_warehouse`] (COLMAP maps of both scene conditions),
//!   [`rrt`], [`trajopt`], [`plan_eval`] (localization of the planned runs), over
//!   [`planning`] (map variants, field builds), [`worlds`] (condition x landmark set, made on
//!   first use) and [`interval`] (cluster-bootstrap intervals of failure rates).
//! - shared helpers: map names in the paper's notation ([`MapName`]), statistics, progress.

pub mod accuracy;
pub mod analysis_plan;
pub mod figure_names;
pub mod harness;
pub mod incremental;
pub mod interval;
pub mod layout;
#[cfg(feature = "colmap")]
pub mod localize_demo;
#[cfg(feature = "colmap")]
pub mod map_warehouse;
pub mod optimal_views;
pub mod page;
pub mod paper;
#[cfg(feature = "colmap")]
pub mod pipeline;
#[cfg(feature = "colmap")]
pub mod plan_eval;
pub mod planning;
pub mod planning_analysis;
pub mod precision;
#[cfg(feature = "colmap")]
pub mod predictive;
#[cfg(test)]
mod readme_quote;
pub mod rrt;
pub mod run_files;
pub mod scaling;
pub mod smoothness;
#[cfg(test)]
mod testdir;
pub mod timing;
pub mod trajopt;
pub mod visibility_models;
pub mod worlds;

use std::str::FromStr;

use fif_core::field::BuildOptions;
use fif_core::{
    AllLandmarks, FactorKind, Field, GpVisibility, Lattice, ModelSpec, PinholeCamera, Point3,
    VisibilityModel,
};

/// A map in the paper's notation `V-M-x`: `PC`, `Q-I-0.5`, `Q-T-0.8`, `G-I-70`, `G-T-30`, and
/// our polynomial `P-I-8` / `P-T-8`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapName {
    /// As written.
    pub label: String,
    /// The model it denotes.
    pub spec: ModelSpec,
}

impl FromStr for MapName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "map '{s}': expected PC, Q-I-<v_alpha>, Q-T-<v_alpha>, G-I-<N_s>, G-T-<N_s>, P-I-<order> or P-T-<order>"
            )
        };
        if s == "PC" {
            return Ok(Self {
                label: s.into(),
                spec: ModelSpec::PointCloud,
            });
        }
        let parts: Vec<&str> = s.splitn(3, '-').collect();
        if parts.len() != 3 {
            return Err(bad());
        }
        let kind = match parts[1] {
            "I" => "",
            "T" => "-trace",
            _ => return Err(bad()),
        };
        let family = match parts[0] {
            "Q" => "quad",
            "G" => "gp",
            "P" => "poly",
            _ => return Err(bad()),
        };
        let spec: ModelSpec = format!("{family}{kind}:{}", parts[2])
            .parse()
            .map_err(|e| format!("map '{s}': {e}"))?;
        Ok(Self {
            label: s.into(),
            spec,
        })
    }
}

impl MapName {
    /// The visibility model (None for PC), with the paper's camera and the shipped GP files.
    pub fn model(&self) -> Result<Option<VisibilityModel>, String> {
        self.spec
            .visibility(Some(&PinholeCamera::default()), None)
            .map_err(|e| format!("{}: {e}", self.label))
    }

    /// Information or trace (None for PC).
    pub fn kind(&self) -> Option<FactorKind> {
        self.spec.kind()
    }

    /// Builds this map's field over `lattice` (errors for PC).
    pub fn build(&self, lattice: Lattice, landmarks: &[Point3]) -> Result<Field, String> {
        let model = self
            .model()?
            .ok_or_else(|| format!("{}: the point cloud has no field", self.label))?;
        let kind = self.kind().expect("a field map has a kind");
        Field::build(
            model,
            kind,
            lattice,
            landmarks,
            &AllLandmarks,
            BuildOptions::default(),
        )
        .map_err(|e| format!("{}: {e}", self.label))
    }
}

pub use fif_sim::{paper_box_landmarks, paper_lattice, paper_pose_box};

/// Parses map names (the configs' `maps` lists).
pub fn parse_maps(names: &[String]) -> Result<Vec<MapName>, String> {
    names.iter().map(|m| m.parse()).collect()
}

/// The exact point-cloud map of `landmarks` (the paper's camera, all landmarks admitted).
pub fn point_cloud(landmarks: &[Point3]) -> Result<fif_core::PointCloudMap, String> {
    fif_core::PointCloudMap::new(
        landmarks.to_vec(),
        PinholeCamera::default(),
        AllLandmarks,
        1.0,
    )
    .map_err(|e| e.to_string())
}

/// The shipped GP file's source line for `n` (for the results page).
pub fn gp_source(n: usize) -> String {
    GpVisibility::shipped(n)
        .ok()
        .and_then(|g| g.params().source.clone())
        .unwrap_or_default()
}

/// Sorted copy.
pub fn sorted(v: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s
}

pub use fif_core::stats::quantile_sorted as quantile;

/// Median, p25, p75 of `v`.
pub fn median_iqr(v: &[f64]) -> (f64, f64, f64) {
    let s = sorted(v);
    (quantile(&s, 0.5), quantile(&s, 0.25), quantile(&s, 0.75))
}

/// A progress bar (drawn only on a terminal).
pub fn progress(total: usize, what: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(total as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template("{msg:>14} [{bar:36}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// Runs `main`, printing one error line and exiting 2 on failure.
pub fn run(main: impl FnOnce() -> Result<(), String>) -> std::process::ExitCode {
    match main() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_map_names_parse() {
        assert_eq!(
            "G-I-70".parse::<MapName>().unwrap().spec.to_string(),
            "gp:70"
        );
        assert_eq!(
            "Q-T-0.5".parse::<MapName>().unwrap().spec.to_string(),
            "quad-trace:0.5"
        );
        assert_eq!(
            "P-I-8".parse::<MapName>().unwrap().spec.to_string(),
            "poly:8"
        );
        assert_eq!("PC".parse::<MapName>().unwrap().spec, ModelSpec::PointCloud);
        assert!("G-X-70".parse::<MapName>().is_err());
        assert!("H-I-3".parse::<MapName>().is_err());
        let s = sorted(&[3.0, 1.0, 2.0, f64::NAN]);
        assert_eq!(quantile(&s, 0.5), 2.0);
        assert_eq!(median_iqr(&[1.0, 2.0, 3.0, 4.0, 5.0]), (3.0, 2.0, 4.0));
    }
}
