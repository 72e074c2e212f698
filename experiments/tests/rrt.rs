//! The `rrt` experiment runs end to end with `--quick` (stand-in landmarks), writes per-run
//! paths, growth tables and done markers, the summary and the figures, and resumes.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use std::process::Command;

#[test]
fn quick_rrt_writes_paths_summary_figures_and_resumes() {
    let root = std::env::temp_dir().join(format!("fif-exp-rrt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let (out, fig) = (root.join("rrt"), root.join("figures"));
    let cfg = root.join("rrt.toml");
    std::fs::write(
        &cfg,
        format!(
            "allow_stand_in = true\n[build]\ncache_dir = \"{}\"\n",
            root.join("cache").display()
        ),
    )
    .unwrap();
    let run = || {
        let o = Command::new(env!("CARGO_BIN_EXE_rrt"))
            .args([
                "--quick",
                "--config",
                cfg.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--figures",
                fig.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "rrt failed: {}\n{}",
            String::from_utf8_lossy(&o.stderr),
            String::from_utf8_lossy(&o.stdout)
        );
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let first = run();
    assert!(
        first.contains("STAND-IN"),
        "the stand-in set must be announced"
    );
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let lines: Vec<&str> = summary.lines().collect();
    assert_eq!(lines.len(), 1 + 3, "one row per map: {summary}");
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in [
        "config",
        "landmarks",
        "map",
        "found",
        "cost",
        "vertices",
        "info_query_us",
    ] {
        assert!(header.contains(&col), "summary lacks {col}");
    }
    let found = header.iter().position(|c| *c == "found").unwrap();
    let vertices = header.iter().position(|c| *c == "vertices").unwrap();
    let map = header.iter().position(|c| *c == "map").unwrap();
    for row in &lines[1..] {
        let f: Vec<&str> = row.split(',').collect();
        let note = f.last().unwrap();
        // A planner either grew a tree or says why not (e.g. a start below the threshold).
        assert!(
            f[vertices].parse::<u64>().unwrap() > 10 || note.contains("start"),
            "{row}"
        );
        if f[map] == "No Info" {
            assert!(f[vertices].parse::<u64>().unwrap() > 1000, "{row}");
        }
        if f[map] == "No Info" {
            assert_eq!(
                f[found], "true",
                "geometry alone must find the bottom corridor: {row}"
            );
        }
        let dir = out
            .join("bottom")
            .join("r2-a20")
            .join(f[map].to_lowercase().replace(' ', "-"));
        for file in [
            "path_poses.csv",
            "body_path.csv",
            "growth.csv",
            "tree.csv",
            "done.json",
        ] {
            assert!(
                dir.join(file).exists(),
                "{} missing",
                dir.join(file).display()
            );
        }
        let poses = std::fs::read_to_string(dir.join("path_poses.csv")).unwrap();
        assert!(poses.starts_with("tx,ty,tz,qw,qx,qy,qz"));
        if f[found] == "true" {
            let rows: Vec<Vec<f64>> = poses
                .lines()
                .skip(1)
                .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
                .collect();
            assert!(rows.len() >= 2);
            for r in &rows {
                let qn: f64 = r[3..7].iter().map(|q| q * q).sum();
                assert!((qn - 1.0).abs() < 1e-9, "unit quaternion");
                assert!(r[2] >= 1.0 && r[2] <= 3.0, "camera in the height band");
            }
        }
    }
    let run_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run_json["quick"], true);
    assert_eq!(run_json["config"]["stand_in_used"][0], "r2-a20");
    assert!(out.join("memory.csv").exists() && out.join("summary.parquet").exists());
    for f in [
        "rrt_vert_edges.png",
        "rrt_vert_top.svg",
        "rrt_r2_a20_top.png",
    ] {
        assert!(fig.join(f).exists(), "{f} missing");
    }
    // A rerun with the same config skips every run.
    let second = run();
    assert_eq!(
        second.matches("done before, skipped").count(),
        3,
        "{second}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.csv")).unwrap(),
        summary
    );
    std::fs::remove_dir_all(&root).unwrap();
}
