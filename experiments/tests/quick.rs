//! Every experiment runs end to end with `--quick` and writes its summary, run record and figures;
//! the results page is generated from them and states a verdict per claim.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use std::path::{Path, PathBuf};
use std::process::Command;

use fif_experiments::figure_names::{SIM_FIGURES, matches};

fn run(bin: &str, args: &[&str]) {
    let out = Command::new(bin).args(args).output().expect("runs");
    assert!(
        out.status.success(),
        "{bin} {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn exists(p: &Path) {
    assert!(p.exists(), "{} missing", p.display());
}

/// A temp folder removed on drop (also when the test fails).
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("fif-exp-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn config(name: &str) -> String {
    format!("{}/config/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn quick_experiments_write_results_figures_and_the_page() {
    let root = TempDir::new("quick");
    let (res, fig) = (root.0.join("results"), root.0.join("figures"));
    let bins: [(&str, &str); 7] = [
        (env!("CARGO_BIN_EXE_accuracy"), "accuracy"),
        (env!("CARGO_BIN_EXE_timing"), "timing"),
        (env!("CARGO_BIN_EXE_scaling"), "scaling"),
        (env!("CARGO_BIN_EXE_optimal_views"), "optimal_views"),
        (env!("CARGO_BIN_EXE_smoothness"), "smoothness"),
        (env!("CARGO_BIN_EXE_visibility_models"), "visibility_models"),
        (env!("CARGO_BIN_EXE_incremental_replay"), "incremental"),
    ];
    for (bin, name) in bins {
        let out: PathBuf = res.join(name);
        run(
            bin,
            &[
                "--quick",
                "--config",
                &config(name),
                "--out",
                root.0.to_str().unwrap(),
            ],
        );
        exists(&out.join("summary.csv"));
        exists(&out.join("summary.parquet"));
        exists(&out.join("run.json"));
    }
    // The f32 path: the paper-setting part (the planning part needs the COLMAP landmark sets;
    // the quick pipeline runs it after map_warehouse).
    run(
        env!("CARGO_BIN_EXE_precision"),
        &[
            "--quick",
            "--config",
            &config("precision"),
            "--out",
            root.0.to_str().unwrap(),
            "--set",
            "planning.variants=[]",
        ],
    );
    exists(&res.join("precision/summary.csv"));
    // The files written are exactly the figure table's: every PNG has a row, every row a PNG
    // (and its SVG twin).
    let pngs: Vec<String> = std::fs::read_dir(&fig)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix(".png").map(str::to_string))
        .collect();
    for stem in &pngs {
        assert!(
            SIM_FIGURES.iter().any(|f| matches(f.pattern, stem)),
            "{stem}.png is not in the figure table"
        );
        // The incremental replay's frames and panels are PNG only (its GIF is the animation).
        if !stem.starts_with("incremental_") {
            exists(&fig.join(format!("{stem}.svg")));
        }
    }
    for f in SIM_FIGURES {
        assert!(
            pngs.iter().any(|s| matches(f.pattern, s)),
            "no file of {} ({})",
            f.pattern,
            f.experiment
        );
    }
    exists(&res.join("optimal_views/views.csv"));
    run(
        env!("CARGO_BIN_EXE_results_page"),
        &["--results", res.to_str().unwrap()],
    );
    let page = std::fs::read_to_string(res.join("README.md")).unwrap();
    for section in [
        "tb:sim_fim_acc",
        "tb:sim_complexity",
        "sim_orient_boxplot",
        "cont_motion_info",
        "How the cost grows",
        "An f32 path, measured",
        "Recommended default for planning maps",
        "Cost grows with N_s",
        "subsec:inc_update",
        "reproduced",
        "Highlights of Section VI-A",
        "failure case (f)",
    ] {
        assert!(page.contains(section), "page lacks {section}");
    }
    let run_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("accuracy/run.json")).unwrap())
            .unwrap();
    assert_eq!(run_json["quick"], true);
    assert!(run_json["config"]["maps"].is_array());
    assert_eq!(run_json["cases"], 3, "the quick overlay's three maps");
}

#[test]
fn a_bad_config_is_one_clear_error() {
    let dir = TempDir::new("badcfg");
    let cfg = dir.0.join("bad.toml");
    std::fs::write(
        &cfg,
        "landmarks = 10\nlandmark_seed = 0\nposes = \"many\"\npose_seed = 1\nmaps = []\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_accuracy"))
        .args([
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            dir.0.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml") && err.contains("poses"), "{err}");
    let cfg2 = dir.0.join("bad2.toml");
    std::fs::write(
        &cfg2,
        "landmarks = 10\nlandmark_seed = 0\nposes = 2\npose_seed = 1\nmaps = [\"G-X-70\"]\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_accuracy"))
        .args([
            "--config",
            cfg2.to_str().unwrap(),
            "--out",
            dir.0.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("G-X-70"));
    // A config that leaves out a parameter is refused (the TOML is the single source).
    let cfg3 = dir.0.join("short.toml");
    std::fs::write(&cfg3, "landmarks = 10\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_accuracy"))
        .args([
            "--config",
            cfg3.to_str().unwrap(),
            "--out",
            dir.0.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        !out.status.success() && String::from_utf8_lossy(&out.stderr).contains("missing field")
    );
}

/// Issue 25, item 2 at the harness level: the quick accuracy and smoothness runs as three
/// shards, each under its own output root, then merged (`--merge`), give byte-identical
/// summaries to one whole run; the merged `run.json` counts every case as read, none computed.
#[test]
fn three_shards_under_their_own_roots_merge_into_the_whole_runs_summary() {
    let root = TempDir::new("merge");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    for (bin, name) in [
        (env!("CARGO_BIN_EXE_accuracy"), "accuracy"),
        (env!("CARGO_BIN_EXE_smoothness"), "smoothness"),
    ] {
        let (whole, merged) = (root.0.join("whole"), root.0.join("merged"));
        let cfg = config(name);
        let base = ["--quick", "--config", cfg.as_str()];
        run(bin, &[&base[..], &["--out", &s(&whole)]].concat());
        let mut merge: Vec<String> = base.iter().map(|a| a.to_string()).collect();
        merge.extend(["--out".into(), s(&merged)]);
        for i in 1..=3 {
            let shard = root.0.join(format!("{name}-shard-{i}"));
            let sh = format!("{i}/3");
            run(
                bin,
                &[&base[..], &["--shard", &sh, "--out", &s(&shard)]].concat(),
            );
            merge.extend(["--merge".into(), s(&shard)]);
        }
        let merge: Vec<&str> = merge.iter().map(String::as_str).collect();
        run(bin, &merge);
        let read = |r: &Path, f: &str| std::fs::read(r.join("results").join(name).join(f)).unwrap();
        assert_eq!(
            read(&whole, "summary.csv"),
            read(&merged, "summary.csv"),
            "{name}: merged summary differs from the whole run's"
        );
        let info: serde_json::Value = serde_json::from_slice(&read(&merged, "run.json")).unwrap();
        assert_eq!(info["cases_computed"], 0, "{name}: {info}");
        assert_eq!(info["cases_resumed"], info["cases"], "{name}: {info}");
        assert_eq!(info["merged_from"].as_array().map(Vec::len), Some(3));
    }
}
