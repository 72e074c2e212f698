//! The trajectory-optimisation experiment runs end to end with `--quick` (stand-in landmarks),
//! writes its per-run files, summary, Table `tb:traj_aver_iter_times` and figures, resumes
//! from `done.json`, and refuses a missing landmark file without `allow_stand_in`.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use std::path::Path;
use std::process::Command;

fn exists(p: &Path) {
    assert!(p.exists(), "{} missing", p.display());
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_trajopt"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn quick_trajopt_writes_runs_summary_figures_and_resumes() {
    let root = std::env::temp_dir().join(format!("fif-exp-trajopt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let (out, fig) = (root.join("trajopt"), root.join("figures"));
    let cfg = root.join("trajopt.toml");
    std::fs::write(
        &cfg,
        "allow_stand_in = true\n[[landmark_sets]]\nname = \"r2-a20\"\npath = \"/nonexistent/r2-a20.csv\"\n",
    )
    .unwrap();
    let args = [
        "--quick",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--figures",
        fig.to_str().unwrap(),
    ];
    let t0 = std::time::Instant::now();
    let (ok, stdout, stderr) = run(&args);
    assert!(ok, "trajopt --quick failed: {stderr}\n{stdout}");
    eprintln!("quick run: {:.1} s\n{stdout}", t0.elapsed().as_secs_f64());
    assert!(
        stdout.contains("STAND-IN"),
        "the stand-in must be announced"
    );
    for f in [
        "summary.csv",
        "summary.parquet",
        "traj_aver_iter_times.csv",
        "run.json",
    ] {
        exists(&out.join(f));
    }
    for f in [
        "traj_opt_viz.png",
        "traj_opt_viz.svg",
        "traj_opt_viz_top.png",
        "traj_opt_convergence.png",
    ] {
        exists(&fig.join(f));
    }
    let run_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run_json["quick"], true);
    assert_eq!(run_json["config"]["stand_in_used"][0], "r2-a20");

    // One row per map; the optimiser never raised the cost and kept out of the obstacles; a
    // map with information iterated.
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{summary}");
    for r in &rows {
        let f = |name: &str| r[col(name)].parse::<f64>().unwrap();
        assert!(f("total") <= f("initial_total"), "{r:?}");
        // No Info in free space may stop at once: the initial guess is the QP optimum.
        assert!(f("iterations") <= 100.0, "{r:?}");
        assert!(f("min_clearance_m") > 0.0, "{r:?}");
        assert!(f("time_per_iteration_ms") > 0.0, "{r:?}");
    }
    let quad = rows
        .iter()
        .find(|r| r[col("map")] == "Quad-trace-0.5")
        .unwrap();
    assert!(
        quad[col("iterations")].parse::<f64>().unwrap() >= 1.0,
        "{quad:?}"
    );
    assert!(
        quad[col("information")].parse::<f64>().unwrap()
            < quad[col("initial_information")].parse::<f64>().unwrap(),
        "{quad:?}"
    );

    // Per-run files: 101 camera poses (10 s every 0.1 s) with unit quaternions, body samples,
    // the iteration log.
    for slug in ["no-info", "gp-det", "quad-trace-0.5"] {
        let dir = out.join("top").join("r2-a20").join(slug);
        let poses = std::fs::read_to_string(dir.join("traj_poses.csv")).unwrap();
        let mut pl = poses.lines();
        assert_eq!(pl.next().unwrap(), "tx,ty,tz,qw,qx,qy,qz");
        let pose_rows: Vec<Vec<f64>> = pl
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(pose_rows.len(), 101, "{slug}");
        for p in &pose_rows {
            let qn: f64 = p[3..].iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((qn - 1.0).abs() < 1e-9);
        }
        for f in [
            "body.csv",
            "initial_body.csv",
            "iterations.csv",
            "done.json",
        ] {
            exists(&dir.join(f));
        }
        let log = std::fs::read_to_string(dir.join("iterations.csv")).unwrap();
        assert!(log.lines().count() >= 2, "{slug}: {log}");
    }

    // A second run skips every finished piece.
    let (ok, stdout, stderr) = run(&args);
    assert!(ok, "{stderr}");
    assert_eq!(
        stdout.matches("done before, skipped").count(),
        3,
        "{stdout}"
    );

    // Without allow_stand_in a missing landmark file is one clear error.
    let strict = root.join("strict.toml");
    std::fs::write(
        &strict,
        "[[landmark_sets]]\nname = \"r2-a20\"\npath = \"/nonexistent/r2-a20.csv\"\n",
    )
    .unwrap();
    let (ok, _, stderr) = run(&[
        "--quick",
        "--config",
        strict.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("/nonexistent/r2-a20.csv"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&root).unwrap();
}
