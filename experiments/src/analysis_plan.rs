//! The analysis plan of Section VI-B (`experiments/config/planning_analysis.toml`, issue 24):
//! the design, endpoint, interval, claim family, sensitivities, budget study and registration
//! rule that decide the planning verdicts, fixed before the recomputation they govern. This
//! module is its typed form: the plan is read through it, so a key the code does not know, or
//! one it needs and the file lacks, is an error naming the file, never a silent default.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The plan file, relative to the repository root.
pub const PLAN_FILE: &str = "experiments/config/planning_analysis.toml";

/// The whole plan.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisPlan {
    /// The plan's version (a changed plan is a new version with its own commit).
    pub version: u32,
    /// Problems, strata, conditions.
    pub design: Design,
    /// What one run contributes.
    pub endpoint: Endpoint,
    /// Identical and inert runs.
    pub runs: RunKinds,
    /// The paired, stratified bootstrap.
    pub bootstrap: Bootstrap,
    /// The claim family and its correction.
    pub claims: Claims,
    /// The analyses shown beside the plan's, never deciding a verdict.
    pub sensitivity: Vec<Sensitivity>,
    /// The RRT* budget and the budget study.
    pub budget: Budget,
    /// The registration protocol's agreement rule.
    pub registration: Registration,
}

/// The experimental design: every map solves the same problems.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// The fields that name an RRT* problem.
    pub rrt_problem: Vec<String>,
    /// The fields that name a trajectory problem.
    pub trajopt_problem: Vec<String>,
    /// The fields whose values make a stratum (a cell of the paper's tables).
    pub strata: Vec<String>,
    /// The conditions, each analysed on its own.
    pub conditions: Vec<String>,
}

/// How a run without a path counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoPath {
    /// A failed task: rate 1.0.
    Fails,
    /// Left out of the rates (the paper's way), its cell marked X.
    Excluded,
}

/// The endpoint.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Endpoint {
    /// `run`: a run's failure rate is its failed views over its views.
    pub unit: String,
    /// A registered view off by more than this fails (m).
    pub max_position_m: f64,
    /// ... or by more than this (deg).
    pub max_rotation_deg: f64,
    /// Registration accepts a view with at least this many inliers.
    pub min_inliers: u32,
    /// The primary handling of a run without a path.
    pub no_path: NoPath,
    /// The paper's handling, reported beside it.
    pub no_path_paper: NoPath,
}

/// The definitions of identical and inert runs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunKinds {
    /// States equal to No Info's within this tolerance (position and yaw) make a run identical.
    pub identical_tolerance: f64,
    /// `never_acted`: the information term never acted during the whole run.
    pub inert: String,
}

impl RunKinds {
    /// Whether a run is identical to No Info's plan of the same problem: as many states, and each
    /// state's position and yaw within `identical_tolerance` (yaw compared on the circle). States
    /// are `[x, y, z, yaw]`; a run without states (no path) is not identical to anything.
    pub fn identical(&self, run: &[[f64; 4]], no_info: &[[f64; 4]]) -> bool {
        let tol = self.identical_tolerance;
        let yaw = |a: f64, b: f64| {
            let d = (a - b).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d)
        };
        !run.is_empty()
            && run.len() == no_info.len()
            && run
                .iter()
                .zip(no_info)
                .all(|(a, b)| (0..3).all(|k| (a[k] - b[k]).abs() <= tol) && yaw(a[3], b[3]) <= tol)
    }
}

/// The bootstrap.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bootstrap {
    /// `problems_within_strata`: problems resampled within their stratum, all maps jointly.
    pub resample: String,
    /// `equal`: each stratum weighs the same in an estimate.
    pub stratum_weights: String,
    /// Resamples.
    pub resamples: usize,
    /// Seed of the reported interval.
    pub seed: u64,
    /// Further seeds, for the Monte-Carlo error of each bound.
    pub mc_seeds: Vec<u64>,
    /// The interval's level.
    pub level: f64,
}

/// A map, or a list of maps, on one side of a claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Side {
    /// One map (or `information maps`, or a landmark set with `over`).
    One(String),
    /// Several, compared pairwise with the other side.
    Many(Vec<String>),
}

impl Side {
    /// The names on this side.
    pub fn names(&self) -> Vec<&str> {
        match self {
            Side::One(s) => vec![s.as_str()],
            Side::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

/// One claim of the family: `a - b > 0` is the paper's side.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// A short id.
    pub id: String,
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// The claim in words.
    pub text: String,
    /// The side expected to fail more.
    pub a: Side,
    /// The side expected to fail less.
    pub b: Side,
    /// The design field the two sides differ in (`landmark_set`); none: the map.
    #[serde(default)]
    pub over: Option<String>,
}

impl Claim {
    /// The comparisons this claim makes: `(a, b)` pairs, one per entry of the longer side (a
    /// list against one name compares each; two lists of one length compare entry by entry).
    pub fn comparisons(&self) -> Result<Vec<(&str, &str)>, String> {
        let (a, b) = (self.a.names(), self.b.names());
        match (a.len(), b.len()) {
            (1, _) => Ok(b.iter().map(|y| (a[0], *y)).collect()),
            (_, 1) => Ok(a.iter().map(|x| (*x, b[0])).collect()),
            (n, m) if n == m => Ok(a.into_iter().zip(b).collect()),
            (n, m) => Err(format!(
                "claim {}: {n} maps against {m} (lists must have one length)",
                self.id
            )),
        }
    }
}

/// The family and its correction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claims {
    /// `holm`.
    pub correction: String,
    /// The familywise error rate.
    pub familywise_alpha: f64,
    /// The confirmatory claims.
    pub family: Vec<Claim>,
    /// The count and ratio rules outside the family.
    pub descriptive: Descriptive,
}

/// The descriptive rules.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Descriptive {
    /// The map expected to have the most RRT* runs without a path.
    pub most_no_path: String,
    /// The least speed-up of the field over the point cloud.
    pub min_speedup: f64,
    /// The Quad-trace-0.5 / No Info time rule.
    pub quad_trace_time: TimeRule,
    /// Whether point-cloud trajectories are expected to stop early.
    pub pc_terminates_early: bool,
}

/// A time-ratio rule.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeRule {
    /// The quantity compared (`total_optimisation_time`).
    pub quantity: String,
    /// The accepted range of the ratio.
    pub range: [f64; 2],
}

/// One sensitivity analysis.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensitivity {
    /// Its id.
    pub id: String,
    /// What it changes, in words.
    #[serde(default)]
    pub text: Option<String>,
    /// The inlier floor it uses instead of the plan's.
    #[serde(default)]
    pub min_inliers: Option<u32>,
}

/// The budget.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// The main runs' RRT* time budget (s).
    pub primary_s: f64,
    /// The budget study's time budgets (s).
    pub study_s: Vec<f64>,
    /// Its setting.
    pub study_setting: String,
    /// Its maps.
    pub study_maps: Vec<String>,
    /// Its machine-independent budgets (RRT* iterations).
    pub study_iterations: Vec<u64>,
}

/// The registration rule.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Registration {
    /// The reference pipeline.
    pub reference: String,
    /// Views sampled per map and condition.
    pub sample_views_per_map_and_condition: usize,
    /// Inlier-count strata of the sample.
    pub inlier_strata: Vec<u32>,
    /// The least agreement every map must reach.
    pub min_agreement: f64,
}

impl AnalysisPlan {
    /// Reads and checks the plan at `path`.
    pub fn load(path: &Path) -> Result<Self, String> {
        let err = |why: String| format!("{}: {why}", path.display());
        let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
        let plan: Self = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
        plan.check().map_err(err)?;
        Ok(plan)
    }

    /// The plan of this source tree.
    pub fn shipped() -> Result<Self, String> {
        let here = PathBuf::from(PLAN_FILE);
        let path = if here.exists() {
            here
        } else {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("config")
                .join("planning_analysis.toml")
        };
        Self::load(&path)
    }

    /// What serde cannot check: the claims' sides, the levels, the sizes.
    pub fn check(&self) -> Result<(), String> {
        if !(0.0 < self.claims.familywise_alpha && self.claims.familywise_alpha < 1.0) {
            return Err(format!(
                "claims.familywise_alpha = {} is not in (0, 1)",
                self.claims.familywise_alpha
            ));
        }
        if !(0.5 < self.bootstrap.level && self.bootstrap.level < 1.0) {
            return Err(format!(
                "bootstrap.level = {} is not in (0.5, 1)",
                self.bootstrap.level
            ));
        }
        if self.bootstrap.resamples < 1000 {
            return Err(format!(
                "bootstrap.resamples = {} is below 1000",
                self.bootstrap.resamples
            ));
        }
        for c in &self.claims.family {
            if !matches!(c.planner.as_str(), "rrt" | "trajopt") {
                return Err(format!("claim {}: planner '{}'", c.id, c.planner));
            }
            c.comparisons()?;
        }
        Ok(())
    }

    /// The number of comparisons in the family (the `k` of the Holm correction).
    pub fn family_size(&self) -> usize {
        self.claims
            .family
            .iter()
            .map(|c| c.comparisons().map_or(0, |v| v.len()))
            .sum()
    }
}

/// Holm's step-down decisions at familywise `alpha` for the one-sided `p` values: `true` where
/// the hypothesis is rejected (the claim reproduced). The `i`-th smallest of `k` is rejected
/// while every smaller one was and `p_(i) <= alpha / (k - i + 1)`.
pub fn holm(p: &[f64], alpha: f64) -> Vec<bool> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let k = p.len();
    let mut out = vec![false; k];
    for (i, &j) in order.iter().enumerate() {
        if p[j] <= alpha / (k - i) as f64 {
            out[j] = true;
        } else {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_means_every_state_position_and_yaw_within_the_tolerance() {
        let kinds = AnalysisPlan::shipped().unwrap().runs;
        let a = [[1.0, 2.0, 3.0, 3.0], [4.0, 5.0, 6.0, -0.5]];
        assert!(kinds.identical(&a, &a));
        // Yaw on the circle: pi and -pi are the same heading.
        let pi = [[0.0, 0.0, 0.0, std::f64::consts::PI]];
        assert!(kinds.identical(&pi, &[[0.0, 0.0, 0.0, -std::f64::consts::PI]]));
        // The same x-y path with another yaw (what the old figure check called equal) is not.
        let mut yawed = a;
        yawed[1][3] += 0.1;
        assert!(!kinds.identical(&yawed, &a));
        let mut lifted = a;
        lifted[0][2] += 1e-6;
        assert!(!kinds.identical(&lifted, &a));
        assert!(!kinds.identical(&a[..1], &a));
        assert!(!kinds.identical(&[], &[]));
    }

    #[test]
    fn the_shipped_plan_reads_and_has_eleven_comparisons_per_condition() {
        let plan = AnalysisPlan::shipped().unwrap();
        assert_eq!(plan.family_size(), 11);
        assert_eq!(plan.endpoint.no_path, NoPath::Fails);
        assert_eq!(plan.endpoint.no_path_paper, NoPath::Excluded);
        assert_eq!(plan.design.conditions, ["paper-like", "dense"]);
        let diff = plan
            .claims
            .family
            .iter()
            .find(|c| c.id == "trajopt-differentiable")
            .unwrap();
        assert_eq!(
            diff.comparisons().unwrap(),
            [("PC-det", "GP-det"), ("PC-trace", "GP-trace")]
        );
    }

    #[test]
    fn an_unknown_or_missing_key_and_a_bad_level_are_errors_naming_the_file() {
        let dir = crate::testdir::TestDir::new("analysis-plan");
        let text = std::fs::read_to_string(
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/planning_analysis.toml"),
        )
        .unwrap();
        let bad = |name: &str, text: &str| {
            let p = dir.path().join(name);
            std::fs::write(&p, text).unwrap();
            AnalysisPlan::load(&p).unwrap_err()
        };
        let e = bad(
            "typo.toml",
            &text.replace("resamples = ", "resample_count = "),
        );
        assert!(e.contains("typo.toml") && e.contains("resample"), "{e}");
        let e = bad("level.toml", &text.replace("level = 0.95", "level = 95"));
        assert!(e.contains("bootstrap.level"), "{e}");
        let e = bad(
            "sides.toml",
            &text.replace("b = [\"GP-det\", \"GP-trace\"]", "b = [\"GP-det\"]\nc = 1"),
        );
        assert!(e.contains("sides.toml"), "{e}");
    }

    #[test]
    fn holm_steps_down_and_stops_at_the_first_kept_hypothesis() {
        // k = 4: thresholds 0.0125, 0.0167, 0.025, 0.05 for the sorted p values.
        assert_eq!(
            holm(&[0.04, 0.001, 0.015, 0.03], 0.05),
            [false, true, true, false]
        );
        assert_eq!(
            holm(&[0.01, 0.02, 0.03, 0.04], 0.05),
            [true, false, false, false]
        );
        assert_eq!(holm(&[0.001; 3], 0.05), [true; 3]);
        assert!(holm(&[], 0.05).is_empty());
    }
}
