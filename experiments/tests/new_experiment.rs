//! The worked example of `experiments/README.md`, compiled and run: a whole experiment is one
//! config type, one row type and one `Experiment` impl; the harness does the rest (cases,
//! resume markers, tables, run.json). Here: the point cloud's FIM trace at random poses of the
//! paper's setting, per landmark count (a case per entry of `landmarks`).
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use clap::Parser;
use fif_core::{AllLandmarks, InformationMap, PinholeCamera, PointCloudMap};
use fif_experiments::harness::cli::Args;
use fif_experiments::harness::{Ctx, Experiment, Result, TableOut};
use serde::{Deserialize, Serialize};

// README: begin
/// Every parameter, read from the TOML file (no defaults: a missing key names the file).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Config {
    landmarks: Vec<usize>,
    poses: usize,
    seed: u64,
}

/// One record: a flat struct, it becomes a table row.
#[derive(Clone, Serialize, Deserialize)]
struct Row {
    landmarks: u64,
    pose: u64,
    trace: f64,
}

struct LandmarkTrace;

impl Experiment for LandmarkTrace {
    const NAME: &'static str = "landmark_trace";
    const REVISION: u32 = 1; // bump when a case's rows change
    const CASE_LISTS: &'static [&'static str] = &["landmarks"]; // a case per entry
    type Config = Config;
    type Case = usize;
    type Row = Row;
    type Setup = ();
    fn cases(config: &Config) -> Result<Vec<usize>> {
        Ok(config.landmarks.clone())
    }
    fn case_id(n: &usize) -> String {
        format!("n{n}")
    }
    fn setup(_: &Config) -> Result<()> {
        Ok(())
    }
    fn run(n: &usize, ctx: &Ctx<'_, Self>) -> Result<Vec<Row>> {
        let c = ctx.config;
        let landmarks = fif_experiments::paper_box_landmarks(*n, c.seed);
        let map = PointCloudMap::new(landmarks, PinholeCamera::default(), AllLandmarks, 1.0)
            .map_err(|e| fif_experiments::harness::HarnessError::Experiment(e.to_string()))?;
        let (lo, hi) = fif_experiments::paper_pose_box();
        let poses = fif_sim::random_poses(c.poses, lo, hi, c.seed + 1);
        Ok(poses
            .iter()
            .enumerate()
            .map(|(i, p)| Row {
                landmarks: *n as u64,
                pose: i as u64,
                trace: map.trace(p).unwrap_or(f64::NAN),
            })
            .collect())
    }
    fn tables(rows: &[Row], _: &Ctx<'_, Self>) -> Result<Vec<TableOut>> {
        Ok(vec![TableOut::of("summary", rows)?])
    }
}
// README: end

fn run(dir: &std::path::Path, config: &std::path::Path, extra: &[&str]) {
    let mut argv = vec![
        "landmark_trace",
        "--config",
        config.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    argv.extend_from_slice(extra);
    fif_experiments::harness::run::<LandmarkTrace>(&Args::parse_from(argv)).unwrap();
}

#[test]
fn the_worked_example_runs_resumes_and_reruns_only_a_new_case() {
    let dir = std::env::temp_dir().join(format!("fif-new-experiment-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("landmark_trace.toml");
    std::fs::write(&config, "landmarks = [50, 200]\nposes = 20\nseed = 3\n").unwrap();
    run(&dir, &config, &[]);
    let results = dir.join("results").join("landmark_trace");
    let first = std::fs::read_to_string(results.join("summary.csv")).unwrap();
    assert_eq!(first.lines().count(), 1 + 2 * 20);
    let record = |k: &str| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(results.join("run.json")).unwrap())
                .unwrap();
        v[k].as_u64().unwrap()
    };
    assert_eq!(record("cases_computed"), 2);
    // Adding a landmark count runs only that case; the others are read back, unchanged.
    std::fs::write(
        &config,
        "landmarks = [50, 200, 800]\nposes = 20\nseed = 3\n",
    )
    .unwrap();
    run(&dir, &config, &[]);
    assert_eq!((record("cases_computed"), record("cases_resumed")), (1, 2));
    let second = std::fs::read_to_string(results.join("summary.csv")).unwrap();
    assert!(
        second.starts_with(&first),
        "the old cases' rows are unchanged"
    );
    // More landmarks in view: a larger mean trace.
    let mean = |n: &str| {
        let v: Vec<f64> = second
            .lines()
            .filter(|l| l.starts_with(&format!("{n},")))
            .filter_map(|l| l.rsplit(',').next()?.parse().ok())
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(mean("800") > mean("50"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The README shows this file's experiment, line for line.
#[test]
fn the_readme_shows_this_example() {
    let here = include_str!("new_experiment.rs");
    let code = here
        .split("// README: begin\n")
        .nth(1)
        .and_then(|s| s.split("// README: end").next())
        .unwrap();
    let readme = include_str!("../README.md");
    for line in code.lines().filter(|l| !l.trim().is_empty()) {
        assert!(readme.contains(line), "experiments/README.md lacks: {line}");
    }
}
