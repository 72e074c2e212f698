//! Where results live: the only code that maps an experiment's outputs and a planning run's
//! [`RunKey`] to folders and file names, and a run folder back to its key.
//!
//! Under an output root (the repository by default, `out/quick/` for quick runs):
//! ```text
//! results/<experiment>/            summary.{csv,parquet}, raw.*, run.json, table.md,
//!                                  cases.{csv,parquet}, case_rows.parquet (every harness run)
//! results/warehouse/[<condition>/] map_warehouse: <set>.csv (r2-a20, r1-a30), model.json
//!                                  (summary and run.json of both conditions in results/warehouse/)
//! results/planning/<planner>/      rrt and trajopt: summary, run.json, and per run
//!   [<condition>/]<config>/<landmarks>/<map>/[seed-<n>/]  (path or trajectory, tree, growth ...)
//! results/planning/                plan_eval: localization.*, views.*, failure_rates.*
//! figures/                         PNG + SVG
//! state/<experiment>/              resume markers (out/state/ for the repository root)
//! cache/{fields,warehouse-map,room-map}/  built fields and COLMAP models (out/cache/ likewise)
//! ```

use std::path::{Path, PathBuf};

use crate::planning::MapVariant;

/// The provenance file of an experiment's run, in its results folder.
pub const RUN_JSON: &str = "run.json";
/// The stem of the per-case record (`cases.csv`: one line per case, its key, revision, commit
/// and seconds), in an experiment's results folder.
pub const CASES: &str = "cases";
/// The stem of every row with its case's id (`case_rows.parquet`), in an experiment's results
/// folder: the markers' contents, committed, so that any number traces back to its case.
pub const CASE_ROWS: &str = "case_rows";

/// A table one experiment writes and others read, declared once beside its row type `R`:
/// `<results of experiment>/<stem>.{csv,parquet}`. The writer
/// ([`crate::harness::TableOut::artifact`]) and the reader ([`crate::harness::table::read`])
/// both go through it, so the path and the columns cannot drift apart.
#[derive(Debug)]
pub struct Artifact<R> {
    /// The experiment that writes it.
    pub experiment: &'static str,
    /// Its file stem.
    pub stem: &'static str,
    row: std::marker::PhantomData<fn() -> R>,
}

impl<R> Artifact<R> {
    /// The table `stem` of `experiment`.
    pub const fn new(experiment: &'static str, stem: &'static str) -> Self {
        Self {
            experiment,
            stem,
            row: std::marker::PhantomData,
        }
    }
}

/// The camera poses an RRT* run wrote (its path's vertices and states between them), in its run
/// folder: the views plan_eval localizes.
pub const RRT_POSES: &str = "path_poses.csv";
/// The camera poses a trajectory run wrote (every `output_dt`), in its run folder.
pub const TRAJ_POSES: &str = "traj_poses.csv";

/// The output root's folders.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    results: PathBuf,
    figures: PathBuf,
    state: PathBuf,
    cache: PathBuf,
}

/// The condition a run key without a condition folder belongs to (today's warehouse).
pub const DEFAULT_CONDITION: &str = "dense";

/// One planning run: which experiment, scene condition, start/goal config, landmark set, map
/// variant and seed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunKey {
    /// `rrt` or `trajopt`.
    pub experiment: String,
    /// The scene condition (`dense`, the default, has no folder of its own).
    pub condition: String,
    /// The start/goal configuration (`top`, `middle`, `bottom`, ...).
    pub config: String,
    /// The landmark set (`r2-a20`, `r1-a30`).
    pub landmarks: String,
    /// The map variant (serialised as its label).
    #[serde(serialize_with = "map_label")]
    pub map: MapVariant,
    /// The seed of a repeated run (None: the single run of a deterministic or unseeded planner).
    pub seed: Option<u64>,
}

fn map_label<S: serde::Serializer>(m: &MapVariant, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&m.label())
}

impl RunKey {
    /// A short unique name (a harness case id): `<condition>/<config>/<landmarks>/<map>[/seed-<n>]`.
    pub fn id(&self) -> String {
        let mut s = format!(
            "{}/{}/{}/{}",
            self.condition,
            self.config,
            self.landmarks,
            self.map.slug()
        );
        if let Some(n) = self.seed {
            s.push_str(&format!("/seed-{n}"));
        }
        s
    }
}

impl Layout {
    /// The repository's `results/` and `figures/` (state in `out/state/`, which git ignores).
    pub fn repository() -> Self {
        Self {
            results: "results".into(),
            figures: "figures".into(),
            state: PathBuf::from("out").join("state"),
            cache: PathBuf::from("out").join("cache"),
        }
    }

    /// Everything under `root`.
    pub fn under(root: &Path) -> Self {
        Self {
            results: root.join("results"),
            figures: root.join("figures"),
            state: root.join("state"),
            cache: root.join("cache"),
        }
    }

    /// A layout that reads the results under `results` (figures, state and cache beside it): for
    /// readers handed a results folder, such as the results page.
    pub fn reading(results: &Path) -> Self {
        let root = results.parent().unwrap_or(Path::new("."));
        Self {
            results: results.to_path_buf(),
            ..Self::under(root)
        }
    }

    /// The root of quick (CI) runs: `out/quick/`.
    pub fn quick() -> Self {
        Self::under(&PathBuf::from("out").join("quick"))
    }

    /// How a case's key names the input file `p`: by its place in this output root
    /// (`results/...`, `cache/...`) when it lies there, so that the same input read under
    /// another root (a shard's `--out`) keys the same; by its path as given otherwise (the
    /// configs, read from the repository).
    pub fn input_name(&self, p: &Path) -> String {
        for (name, dir) in [("results", &self.results), ("cache", &self.cache)] {
            if let Ok(rel) = p.strip_prefix(dir) {
                return format!("{name}/{}", rel.display());
            }
        }
        p.display().to_string()
    }

    /// The results folder of all experiments.
    pub fn results_root(&self) -> &Path {
        &self.results
    }

    /// The results folder of `experiment`: `results/<experiment>/`, except the Section VI-B
    /// stages: `map_warehouse` in `results/warehouse/`, the planners in
    /// `results/planning/<planner>/`, `plan_eval` in `results/planning/`, `planning_analysis` in
    /// `results/planning/analysis/`.
    pub fn results(&self, experiment: &str) -> PathBuf {
        match experiment {
            "map_warehouse" => self.results.join("warehouse"),
            "rrt" | "trajopt" => self.planning(experiment),
            "plan_eval" => self.results.join("planning"),
            "planning_analysis" => self.planning("analysis"),
            _ => self.results.join(experiment),
        }
    }

    /// The path of `a` without extension (the table is written as `.csv` and `.parquet`).
    pub fn artifact<R>(&self, a: &Artifact<R>) -> PathBuf {
        self.results(a.experiment).join(a.stem)
    }

    /// The figures folder.
    pub fn figures(&self) -> &Path {
        &self.figures
    }

    /// A figure's path without extension (the writers add `.png` and `.svg`).
    pub fn figure(&self, stem: &str) -> PathBuf {
        self.figures.join(stem)
    }

    /// The provenance of `experiment`'s last whole run: `<results>/run.json`.
    pub fn run_json(&self, experiment: &str) -> PathBuf {
        self.results(experiment).join(RUN_JSON)
    }

    /// The cache of `what` (`fields`, `warehouse-map`, `room-map`): built fields and COLMAP
    /// models, each file keyed by a hash of its inputs, under the output root (`out/cache/` for
    /// the repository), so a quick run or another `--out` never shares the repository's.
    pub fn cache(&self, what: &str) -> PathBuf {
        self.cache.join(what)
    }

    /// The resume markers of `experiment`.
    pub fn state(&self, experiment: &str) -> PathBuf {
        self.state.join(experiment)
    }

    /// The folder of `map_warehouse`'s outputs for `condition` (`dense` has none of its own).
    pub fn warehouse(&self, condition: &str) -> PathBuf {
        let p = self.results.join("warehouse");
        if condition == DEFAULT_CONDITION {
            p
        } else {
            p.join(condition)
        }
    }

    /// The landmark set `name` of `condition` exported by `map_warehouse`.
    pub fn landmark_set(&self, condition: &str, name: &str) -> PathBuf {
        self.warehouse(condition).join(format!("{name}.csv"))
    }

    /// The tracks of landmark set `name` of `condition` (`landmark,image`, the views that
    /// matched each landmark; `fif_colmap::write_tracks_csv`), exported beside the set.
    pub fn landmark_tracks(&self, condition: &str, name: &str) -> PathBuf {
        self.warehouse(condition).join(format!("{name}-tracks.csv"))
    }

    /// The mapping survey's camera poses of `condition` (`T_wc` rows, the tracks' image
    /// indices), exported by `map_warehouse`.
    pub fn mapping_views(&self, condition: &str) -> PathBuf {
        self.warehouse(condition).join("mapping-views.csv")
    }

    /// The files a planning run's result depends on (its landmark set, and for a map that
    /// selects by the tracks their files): its resume inputs.
    pub fn run_inputs(&self, key: &RunKey) -> Vec<PathBuf> {
        let mut v = vec![self.landmark_set(&key.condition, &key.landmarks)];
        if key.map.uses_tracks() {
            v.push(self.landmark_tracks(&key.condition, &key.landmarks));
            v.push(self.mapping_views(&key.condition));
        }
        v
    }

    /// Where `map_warehouse` names the cached COLMAP model of `condition`.
    pub fn model_pointer(&self, condition: &str) -> PathBuf {
        self.warehouse(condition).join("model.json")
    }

    /// The folder of all runs of a planning experiment.
    pub fn planning(&self, experiment: &str) -> PathBuf {
        self.results.join("planning").join(experiment)
    }

    /// The folder of one planning run.
    pub fn run_dir(&self, key: &RunKey) -> PathBuf {
        let mut p = self.planning(&key.experiment);
        if key.condition != DEFAULT_CONDITION {
            p.push(&key.condition);
        }
        p.push(&key.config);
        p.push(&key.landmarks);
        p.push(key.map.slug());
        if let Some(s) = key.seed {
            p.push(format!("seed-{s}"));
        }
        p
    }

    /// The camera poses file of a planning run ([`RRT_POSES`] of `rrt`, [`TRAJ_POSES`] else).
    pub fn run_poses(&self, key: &RunKey) -> PathBuf {
        let file = if key.experiment == "rrt" {
            RRT_POSES
        } else {
            TRAJ_POSES
        };
        self.run_dir(key).join(file)
    }

    /// The key of a run folder made by [`Layout::run_dir`].
    pub fn parse_run_dir(&self, dir: &Path) -> Result<RunKey, String> {
        let bad = |why: &str| format!("{}: not a planning run folder ({why})", dir.display());
        let rel = dir
            .strip_prefix(self.results.join("planning"))
            .map_err(|_| bad("outside results/planning"))?;
        let mut parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        let seed = match parts.last().and_then(|l| l.strip_prefix("seed-")) {
            Some(n) => {
                let s = n.parse().map_err(|_| bad("seed folder is not seed-<n>"))?;
                parts.pop();
                Some(s)
            }
            None => None,
        };
        let (experiment, condition, rest) = match parts.as_slice() {
            [e, c, rest @ ..] if rest.len() == 3 => (e.clone(), c.clone(), rest),
            [e, rest @ ..] if rest.len() == 3 => (e.clone(), DEFAULT_CONDITION.into(), rest),
            _ => {
                return Err(bad(
                    "expected <experiment>/[<condition>/]<config>/<landmarks>/<map>",
                ));
            }
        };
        Ok(RunKey {
            experiment,
            condition,
            config: rest[0].clone(),
            landmarks: rest[1].clone(),
            map: MapVariant::from_slug(&rest[2])?,
            seed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_keys_round_trip_through_their_folders() {
        let l = Layout::quick();
        for label in MapVariant::PAPER {
            for (condition, seed) in [("dense", None), ("paper", Some(3)), ("dense", Some(0))] {
                let key = RunKey {
                    experiment: "rrt".into(),
                    condition: condition.into(),
                    config: "top".into(),
                    landmarks: "r2-a20".into(),
                    map: MapVariant::parse(label).unwrap(),
                    seed,
                };
                let dir = l.run_dir(&key);
                assert_eq!(l.parse_run_dir(&dir).unwrap(), key, "{}", dir.display());
            }
        }
    }

    #[test]
    fn todays_folders_keep_their_names() {
        let key = RunKey {
            experiment: "trajopt".into(),
            condition: DEFAULT_CONDITION.into(),
            config: "bottom".into(),
            landmarks: "r1-a30".into(),
            map: MapVariant::parse("Quad-trace-0.5").unwrap(),
            seed: None,
        };
        assert_eq!(
            Layout::repository().run_dir(&key),
            Path::new("results/planning/trajopt/bottom/r1-a30/quad-trace-0.5")
        );
        assert_eq!(
            Layout::repository().landmark_set("dense", "r2-a20"),
            Path::new("results/warehouse/r2-a20.csv")
        );
        assert_eq!(
            Layout::repository().landmark_set("paper-like", "r1-a30"),
            Path::new("results/warehouse/paper-like/r1-a30.csv")
        );
        assert_eq!(
            Layout::repository().results("rrt"),
            Path::new("results/planning/rrt")
        );
        assert!(
            Layout::repository()
                .parse_run_dir(Path::new("results/planning/rrt/top"))
                .is_err()
        );
    }
}
