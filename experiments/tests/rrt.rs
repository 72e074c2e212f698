//! The planners (`rrt`, `trajopt`) run end to end with `--quick` on stand-in landmarks: per-run
//! folders, summaries with the inert-run columns, figures, resume from the harness markers, a
//! rerun when the landmark file changes, and one clear error for a missing landmark file.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::Command;

struct Root(PathBuf);

impl Drop for Root {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A temp root with the shipped config of `name` and its quick overlay, with stand-ins allowed
/// (or not); the field cache is the output root's (`Layout::cache`).
fn make_root(name: &str, stand_in: bool) -> (Root, PathBuf) {
    make_root_tagged(name, stand_in, "")
}

/// As [`make_root`], in a folder of its own for `tag` (tests run in parallel in one process).
fn make_root_tagged(name: &str, stand_in: bool, tag: &str) -> (Root, PathBuf) {
    let root = std::env::temp_dir().join(format!(
        "fif-exp-{name}{tag}-{}-{stand_in}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let text = std::fs::read_to_string(format!("config/{name}.toml")).unwrap();
    let text = text.replace(
        "allow_stand_in = false",
        &format!("allow_stand_in = {stand_in}"),
    );
    let cfg = root.join(format!("{name}.toml"));
    std::fs::write(&cfg, text).unwrap();
    std::fs::copy(
        format!("config/{name}.quick.toml"),
        root.join(format!("{name}.quick.toml")),
    )
    .unwrap();
    (Root(root), cfg)
}

fn run(bin: &str, cfg: &Path, out: &Path) -> (bool, String) {
    let o = Command::new(bin)
        .args(["--quick", "--config", cfg.to_str().unwrap(), "--out"])
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.success(),
        format!(
            "{}\n{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
    )
}

fn table(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn cases_resumed(results: &Path) -> (u64, u64) {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(results.join("run.json")).unwrap()).unwrap();
    (
        v["cases"].as_u64().unwrap(),
        v["cases_resumed"].as_u64().unwrap(),
    )
}

#[test]
fn quick_rrt_writes_runs_summary_figures_and_resumes() {
    let (root, cfg) = make_root("rrt", true);
    let out = root.0.join("out");
    let (ok, log) = run(env!("CARGO_BIN_EXE_rrt"), &cfg, &out);
    assert!(ok, "{log}");
    assert!(log.contains("STAND-IN"), "the stand-in must be announced");
    let results = out.join("results/planning/rrt");
    let (h, rows) = table(&results.join("summary.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    assert_eq!(rows.len(), 3 * 2, "3 maps x 2 seeds");
    for r in &rows {
        let dir = results
            .join("paper-like/top/r2-a20")
            .join(r[col("map")].to_lowercase().replace(' ', "-"))
            .join(format!("seed-{}", r[col("seed")]));
        for f in ["path_poses.csv", "body_path.csv", "growth.csv", "tree.csv"] {
            assert!(dir.join(f).exists(), "{} missing", dir.join(f).display());
        }
        let active: f64 = r[col("info_active_fraction")].parse().unwrap();
        if r[col("map")] == "No Info" {
            assert!(active.is_nan(), "{r:?}");
            assert_eq!(
                r[col("found")],
                "true",
                "geometry alone crosses the open area"
            );
        } else {
            assert!((0.0..=1.0).contains(&active), "{r:?}");
            assert_eq!(r[col("inert")], (active == 0.0).to_string());
        }
        assert_eq!(r[col("stand_in")], "true");
    }
    assert!(results.join("variants.csv").exists() && results.join("memory.csv").exists());
    for f in [
        "rrt_vert_edges_paper_like.png",
        "rrt_final_paths_paper_like.svg",
        "rrt_r2_a20_top_paper_like.png",
        "rrt_vert_top_r2-a20_gp-det_paper_like.png",
    ] {
        assert!(out.join("figures").join(f).exists(), "{f} missing");
    }
    // A rerun resumes every case and writes the same summary.
    let before = std::fs::read_to_string(results.join("summary.csv")).unwrap();
    assert!(run(env!("CARGO_BIN_EXE_rrt"), &cfg, &out).0);
    assert_eq!(cases_resumed(&results), (6, 6));
    assert_eq!(
        std::fs::read_to_string(results.join("summary.csv")).unwrap(),
        before
    );
}

#[test]
fn quick_trajopt_writes_runs_and_a_missing_landmark_file_is_one_error() {
    let (root, cfg) = make_root("trajopt", true);
    let out = root.0.join("out");
    let (ok, log) = run(env!("CARGO_BIN_EXE_trajopt"), &cfg, &out);
    assert!(ok, "{log}");
    let results = out.join("results/planning/trajopt");
    let (h, rows) = table(&results.join("summary.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    assert_eq!(rows.len(), 2 * 3, "(top, random-0) x 3 maps");
    for r in &rows {
        let f = |n: &str| r[col(n)].parse::<f64>().unwrap();
        assert!(f("total") <= f("initial_total"), "{r:?}");
        assert!(
            f("iterations") <= 100.0 && f("min_clearance_m") > 0.0,
            "{r:?}"
        );
        let kind = if r[col("config")].starts_with("random-") {
            "random"
        } else {
            "paper"
        };
        assert_eq!(r[col("kind")], kind);
        let inert = f("initial_information") == 0.0 && f("information") == 0.0;
        assert_eq!(
            r[col("inert")],
            (inert && r[col("map")] != "No Info").to_string()
        );
        let dir = results
            .join("paper-like")
            .join(&r[col("config")])
            .join("r2-a20")
            .join(r[col("map")].to_lowercase().replace(' ', "-"));
        let poses = std::fs::read_to_string(dir.join("traj_poses.csv")).unwrap();
        assert_eq!(poses.lines().count(), 1 + 101, "10 s every 0.1 s");
    }
    assert!(out.join("figures/traj_opt_viz_top_paper_like.png").exists());
    assert!(
        out.join("figures/traj_opt_convergence_paper_like.png")
            .exists()
    );
    assert!(results.join("traj_aver_iter_times.md").exists());

    // Without allow_stand_in a missing landmark file is one clear error naming it.
    let (strict, cfg) = make_root("trajopt", false);
    let (ok, log) = run(env!("CARGO_BIN_EXE_trajopt"), &cfg, &strict.0.join("out"));
    assert!(
        !ok && log.contains("paper-like/r2-a20.csv") && log.contains("not found"),
        "{log}"
    );
}

/// The machine-independent budget (issue 24, item 3): with a number of samples and no time
/// budget, a seed plans the same path on any machine and under any load; the paper's budget
/// (time) stays the main runs'.
#[test]
fn a_sample_budget_plans_the_same_paths_twice() {
    let plan = || {
        let (root, cfg) = make_root_tagged("rrt", true, "-samples");
        let text = std::fs::read_to_string(&cfg)
            .unwrap()
            .replace("max_iterations = 1000000000", "max_iterations = 400");
        std::fs::write(&cfg, text).unwrap();
        let quick = root.0.join("rrt.quick.toml");
        let overlay = std::fs::read_to_string(&quick).unwrap();
        assert!(overlay.contains("max_iterations = 20000"), "{overlay}");
        let overlay = overlay.replace("max_iterations = 20000", "max_iterations = 300");
        std::fs::write(&quick, overlay).unwrap();
        let out = root.0.join("out");
        let (ok, log) = run(env!("CARGO_BIN_EXE_rrt"), &cfg, &out);
        assert!(ok, "{log}");
        let mut paths = Vec::new();
        for e in walk(&out.join("results/planning/rrt")) {
            if e.ends_with(fif_experiments::layout::RRT_POSES) {
                let rel = e.strip_prefix(&out).unwrap().to_path_buf();
                paths.push((rel, std::fs::read(&e).unwrap()));
            }
        }
        paths.sort();
        let (header, rows) = table(&out.join("results/planning/rrt/summary.csv"));
        let it = header.iter().position(|h| h == "iterations").unwrap();
        assert!(
            rows.iter().all(|r| r[it] == "300"),
            "every run draws 300 samples"
        );
        drop(root);
        paths
    };
    let first = plan();
    let second = plan();
    assert!(!first.is_empty());
    assert_eq!(first, second, "the same poses, byte for byte");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}
