//! The per-run outcomes the analysis plan is computed over, read from the rows the planning
//! stages committed: `planning/localization.csv` (one row per localized run, with its failed
//! views at each inlier floor) and `planning/rrt/summary.csv` (one row per RRT* run, with whether
//! it found a path). An RRT* run without a path has no localization row; it is kept here as a
//! run with `path = false`, so that no analysis can lose it silently.

use std::collections::BTreeMap;
use std::path::Path;

use fif_report::Table;

use crate::harness::{HarnessError, Result};

/// One planning run of one map on one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// `rrt` or `trajopt`.
    pub planner: String,
    /// The setting (`bottom`, `random-3`, ...).
    pub setting: String,
    /// The landmark set (`r2-a20`, `r1-a30`).
    pub landmark_set: String,
    /// The seed (0 for the deterministic trajectory optimiser).
    pub seed: u64,
    /// The map variant.
    pub map: String,
    /// Whether the planner returned a path (always for trajectories).
    pub path: bool,
    /// Localized views (0 without a path).
    pub views: u64,
    /// Failed views at each inlier floor of [`Outcomes::floors`] (empty without a path).
    pub failures: Vec<u64>,
}

/// The runs of one condition, with the inlier floors their failure counts are given at.
#[derive(Debug, Clone)]
pub struct Outcomes {
    /// The inlier floors, in the order of [`RunOutcome::failures`].
    pub floors: Vec<u32>,
    /// Every run.
    pub runs: Vec<RunOutcome>,
}

fn err(path: &Path, why: impl std::fmt::Display) -> HarnessError {
    HarnessError::Experiment(format!("{}: {why}", path.display()))
}

/// A column that must be there (a missing or renamed column is an error naming the file).
fn strs(t: &Table, path: &Path, name: &str) -> Result<Vec<String>> {
    t.str_column(name)
        .map_err(|e| err(path, format!("column `{name}`: {e}")))
}

fn uints(t: &Table, path: &Path, name: &str) -> Result<Vec<u64>> {
    let v = t
        .f64_column(name)
        .map_err(|e| err(path, format!("column `{name}`: {e}")))?;
    v.iter()
        .enumerate()
        .map(|(i, x)| {
            if x.is_finite() && *x >= 0.0 && x.fract() == 0.0 && *x < 2f64.powi(53) {
                Ok(*x as u64)
            } else {
                Err(err(
                    path,
                    format!("row {}: `{name}` = {x} is not a count", i + 1),
                ))
            }
        })
        .collect()
}

type Key = (String, String, String, u64, String);

/// The columns that name a run in a planning table: its condition, setting, landmark set, map
/// and seed.
struct RunColumns {
    condition: Vec<String>,
    setting: Vec<String>,
    set: Vec<String>,
    map: Vec<String>,
    seed: Vec<u64>,
}

impl RunColumns {
    fn read(t: &Table, path: &Path) -> Result<Self> {
        Ok(Self {
            condition: strs(t, path, "condition")?,
            setting: strs(t, path, "config")?,
            set: strs(t, path, "landmarks")?,
            map: strs(t, path, "map")?,
            seed: uints(t, path, "seed")?,
        })
    }
    /// The rows of `condition`.
    fn rows_of<'a>(&'a self, condition: &'a str) -> impl Iterator<Item = usize> + 'a {
        (0..self.condition.len()).filter(move |&i| self.condition[i] == condition)
    }
    /// Row `i`'s run key under `planner`.
    fn key(&self, i: usize, planner: &str) -> Key {
        (
            planner.to_string(),
            self.setting[i].clone(),
            self.set[i].clone(),
            self.seed[i],
            self.map[i].clone(),
        )
    }
}

/// The runs of `condition` under the results root `results`: the localized runs, and the RRT*
/// runs without a path from the planner's summary. `floors` are the inlier floors of
/// `failures_at` (plan_eval's `sensitivity_inliers`, in its order).
pub fn load(results: &Path, condition: &str, floors: &[u32]) -> Result<Outcomes> {
    let loc_path = results.join("planning").join("localization.csv");
    let t = Table::read_csv(&loc_path).map_err(|e| err(&loc_path, e))?;
    let cols = RunColumns::read(&t, &loc_path)?;
    let planner = strs(&t, &loc_path, "planner")?;
    let views = uints(&t, &loc_path, "views")?;
    let at = strs(&t, &loc_path, "failures_at")?;
    let mut runs: BTreeMap<Key, RunOutcome> = BTreeMap::new();
    for i in cols.rows_of(condition) {
        let failures = at[i]
            .split(';')
            .map(|s| s.trim().parse::<u64>())
            .collect::<std::result::Result<Vec<_>, _>>()
            .ok()
            .filter(|f| f.len() == floors.len() && f.iter().all(|&x| x <= views[i]))
            .ok_or_else(|| {
                err(
                    &loc_path,
                    format!(
                        "row {}: failures_at `{}` is not {} counts of at most {} views",
                        i + 1,
                        at[i],
                        floors.len(),
                        views[i]
                    ),
                )
            })?;
        let key = cols.key(i, &planner[i]);
        let run = RunOutcome {
            planner: key.0.clone(),
            setting: key.1.clone(),
            landmark_set: key.2.clone(),
            seed: key.3,
            map: key.4.clone(),
            path: true,
            views: views[i],
            failures,
        };
        if runs.insert(key.clone(), run).is_some() {
            return Err(err(&loc_path, format!("run {key:?} appears twice")));
        }
    }
    add_no_path_runs(results, condition, &mut runs)?;
    Ok(Outcomes {
        floors: floors.to_vec(),
        runs: runs.into_values().collect(),
    })
}

/// Adds the RRT* runs of `condition` that found no path; a run that found one must have been
/// localized (else the localization is incomplete: an error, not a silent gap).
fn add_no_path_runs(
    results: &Path,
    condition: &str,
    runs: &mut BTreeMap<Key, RunOutcome>,
) -> Result<()> {
    let path = results.join("planning").join("rrt").join("summary.csv");
    let t = Table::read_csv(&path).map_err(|e| err(&path, e))?;
    let cols = RunColumns::read(&t, &path)?;
    let found = strs(&t, &path, "found")?;
    for i in cols.rows_of(condition) {
        let key = cols.key(i, "rrt");
        match found[i].as_str() {
            "true" if runs.contains_key(&key) => {}
            "true" => {
                return Err(err(
                    &path,
                    format!("run {key:?} found a path but has no localization row"),
                ));
            }
            "false" => {
                let run = RunOutcome {
                    planner: key.0.clone(),
                    setting: key.1.clone(),
                    landmark_set: key.2.clone(),
                    seed: key.3,
                    map: key.4.clone(),
                    path: false,
                    views: 0,
                    failures: Vec::new(),
                };
                if runs.insert(key.clone(), run).is_some() {
                    return Err(err(
                        &path,
                        format!("run {key:?} has no path but was localized"),
                    ));
                }
            }
            other => return Err(err(&path, format!("row {}: found = `{other}`", i + 1))),
        }
    }
    Ok(())
}

impl RunOutcome {
    /// The run's failure rate at floor index `floor` (`None` without a path).
    pub fn rate(&self, floor: usize) -> Option<f64> {
        (self.path && self.views > 0).then(|| self.failures[floor] as f64 / self.views as f64)
    }
}
