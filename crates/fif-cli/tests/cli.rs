//! The `fif` binary end to end: outputs agree with the library and with each other, and every bad
//! input exits non-zero with one line naming the file, row and field, leaving no output file.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

use std::path::{Path, PathBuf};

use fif_core::{AllLandmarks, InformationMap, PinholeCamera, PointCloudMap};

mod common;

use common::s;

/// A scratch folder of this test file.
struct Dir(common::Dir);

impl Dir {
    fn new(name: &str) -> Self {
        Dir(common::Dir::new("cli", name))
    }
    fn file(&self, name: &str, text: &str) -> PathBuf {
        self.0.file(name, text)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.path(name)
    }
}

fn fif(args: &[&str]) -> (bool, String, String) {
    let out = common::run(args);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Writes the paper-like landmarks and poses; returns their paths.
fn inputs(d: &Dir, n_landmarks: usize) -> (PathBuf, PathBuf) {
    let lm = d.path("lm.csv");
    let poses = d.path("poses.csv");
    fif_sim::write_landmarks(
        &lm,
        &fif_sim::uniform_box(n_landmarks, [-5.0, -5.0, -2.5], [5.0, 5.0, 2.5], 3),
    )
    .unwrap();
    fif_sim::write_poses(&poses, &fif_sim::random_poses(12, [-1.9; 3], [1.9; 3], 4)).unwrap();
    (lm, poses)
}

fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs `fif` expecting failure; checks the message has every `needle` and that `out` was not written.
fn fails(args: &[&str], needles: &[&str], out: &Path) {
    let (ok, _, err) = fif(args);
    assert!(!ok, "expected failure for {args:?}");
    assert_eq!(
        err.trim().lines().count(),
        1,
        "one line expected, got: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "'{n}' missing from: {err}");
    }
    assert!(
        !out.exists(),
        "{} must not be written on error",
        out.display()
    );
}

#[test]
fn eval_pc_direct_matches_the_library_to_full_precision() {
    let d = Dir::new("pc");
    let (lm, poses) = inputs(&d, 300);
    let out = d.path("out.csv");
    let (ok, _, err) = fif(&[
        "eval",
        "--landmarks",
        s(&lm),
        "--poses",
        s(&poses),
        "--model",
        "pc",
        "--out",
        s(&out),
    ]);
    assert!(ok, "{err}");
    let (header, rows) = read_csv(&out);
    assert_eq!(header.len(), 40);
    assert_eq!(
        (header[0].as_str(), header[1].as_str(), header[36].as_str()),
        ("i", "f00", "f55")
    );
    assert_eq!(&header[37..], ["det", "mineig", "trace"]);
    let pc = PointCloudMap::new(
        fif_sim::read_landmarks(&lm).unwrap(),
        PinholeCamera::default(),
        AllLandmarks,
        1.0,
    )
    .unwrap();
    let ps = fif_sim::read_poses(&poses).unwrap();
    assert_eq!(rows.len(), ps.len());
    for (row, p) in rows.iter().zip(&ps) {
        let f = pc.fim(p).unwrap();
        for k in 0..36 {
            assert_eq!(
                row[1 + k],
                f[(k / 6, k % 6)],
                "printed numbers must round-trip exactly"
            );
        }
        assert_eq!(row[39], f.trace());
    }
}

#[test]
fn on_the_fly_lattice_and_saved_field_give_identical_rows() {
    let d = Dir::new("field");
    let (lm, poses) = inputs(&d, 200);
    let field = d.path("f.fif");
    let box_args = ["--min", "-2,-2,-2", "--max", "2,2,2", "--res", "1"];
    for model in ["gp:30", "quad-trace:0.5"] {
        let mut build = vec![
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            model,
            "--out",
            s(&field),
        ];
        build.extend_from_slice(&box_args);
        let (ok, _, err) = fif(&build);
        assert!(ok, "{err}");
        for at in ["nearest", "trilinear"] {
            let (a, b) = (d.path("a.csv"), d.path("b.csv"));
            let mut fly = vec![
                "eval",
                "--landmarks",
                s(&lm),
                "--poses",
                s(&poses),
                "--model",
                model,
                "--at",
                at,
                "--out",
                s(&a),
            ];
            fly.extend_from_slice(&box_args);
            assert!(fif(&fly).0);
            assert!(
                fif(&[
                    "eval",
                    "--poses",
                    s(&poses),
                    "--field",
                    s(&field),
                    "--at",
                    at,
                    "--out",
                    s(&b)
                ])
                .0
            );
            assert_eq!(
                std::fs::read_to_string(&a).unwrap(),
                std::fs::read_to_string(&b).unwrap(),
                "{model} {at}"
            );
        }
    }
    let (header, _) = read_csv(&d.path("b.csv"));
    assert_eq!(header, ["i", "trace"]);
}

#[test]
fn direct_equals_nearest_at_lattice_points() {
    let d = Dir::new("direct");
    let (lm, _) = inputs(&d, 150);
    let poses = d.file(
        "p.csv",
        "tx,ty,tz,qw,qx,qy,qz\n1,0,-1,0.5,0.5,0.5,0.5\n0,1,2,1,0,0,0\n",
    );
    let (a, b) = (d.path("a.csv"), d.path("b.csv"));
    for model in ["gp:50", "quad:0.8", "poly:3"] {
        assert!(
            fif(&[
                "eval",
                "--landmarks",
                s(&lm),
                "--poses",
                s(&poses),
                "--model",
                model,
                "--out",
                s(&a)
            ])
            .0
        );
        assert!(
            fif(&[
                "eval",
                "--landmarks",
                s(&lm),
                "--poses",
                s(&poses),
                "--model",
                model,
                "--at",
                "nearest",
                "--min",
                "-2,-2,-2",
                "--max",
                "2,2,2",
                "--res",
                "1",
                "--out",
                s(&b)
            ])
            .0
        );
        let ((_, ra), (_, rb)) = (read_csv(&a), read_csv(&b));
        for (x, y) in ra.iter().zip(&rb) {
            for k in 1..37 {
                assert!(
                    (x[k] - y[k]).abs() <= 1e-9 * x[k].abs().max(1e-3),
                    "{model}: {} vs {}",
                    x[k],
                    y[k]
                );
            }
        }
    }
}

#[test]
fn error_missing_column() {
    let d = Dir::new("e1");
    let (_, poses) = inputs(&d, 10);
    let lm = d.file("bad.csv", "x,y\n1,2\n");
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["bad.csv", "'z'"],
        &out,
    );
}

#[test]
fn error_non_numeric_cell() {
    let d = Dir::new("e2");
    let (lm, _) = inputs(&d, 10);
    let poses = d.file(
        "p.csv",
        "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,zero,0,1,0,0,0\n",
    );
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["p.csv", "line 3", "'ty'", "zero"],
        &out,
    );
}

#[test]
fn error_nan_cell() {
    let d = Dir::new("e3");
    let (_, poses) = inputs(&d, 10);
    let lm = d.file("lm.csv", "x,y,z\n1,2,3\n4,NaN,6\n");
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "gp:30",
            "--out",
            s(&out),
        ],
        &["lm.csv", "line 3", "'y'", "not finite"],
        &out,
    );
}

#[test]
fn error_non_unit_quaternion() {
    let d = Dir::new("e4");
    let (lm, _) = inputs(&d, 10);
    let poses = d.file("p.csv", "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1.00001,0,0,0\n");
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["p.csv", "line 2", "norm"],
        &out,
    );
}

#[test]
fn nearly_unit_quaternion_is_normalised() {
    let d = Dir::new("q");
    let (lm, _) = inputs(&d, 10);
    let poses = d.file("p.csv", "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1.0000005,0,0,0\n");
    let out = d.path("o.csv");
    assert!(
        fif(&[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out)
        ])
        .0
    );
}

#[test]
fn error_empty_landmark_set() {
    let d = Dir::new("e5");
    let (_, poses) = inputs(&d, 10);
    let lm = d.file("lm.csv", "x,y,z\n");
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["lm.csv", "no data rows"],
        &out,
    );
}

#[test]
fn error_pose_outside_field() {
    let d = Dir::new("e6");
    let (lm, _) = inputs(&d, 10);
    let poses = d.file(
        "p.csv",
        "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,0,3,1,0,0,0\n",
    );
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "quad:0.5",
            "--at",
            "trilinear",
            "--min",
            "-1,-1,-1",
            "--max",
            "1,1,1",
            "--res",
            "0.5",
            "--out",
            s(&out),
        ],
        &["p.csv", "row 1", "outside the field"],
        &out,
    );
}

#[test]
fn error_unknown_model() {
    let d = Dir::new("e7");
    let (lm, poses) = inputs(&d, 10);
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "cubic:3",
            "--out",
            s(&out),
        ],
        &["--model", "cubic:3"],
        &out,
    );
}

#[test]
fn error_field_file_of_another_version() {
    let d = Dir::new("e8");
    let (lm, poses) = inputs(&d, 20);
    let field = d.path("f.fif");
    assert!(
        fif(&[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "1,1,1",
            "--res",
            "1",
            "--out",
            s(&field)
        ])
        .0
    );
    let mut bytes = std::fs::read(&field).unwrap();
    bytes[8] = 99;
    std::fs::write(&field, bytes).unwrap();
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--poses",
            s(&poses),
            "--field",
            s(&field),
            "--out",
            s(&out),
        ],
        &["f.fif", "version 99"],
        &out,
    );
}

#[test]
fn error_model_does_not_match_the_field() {
    let d = Dir::new("e12");
    let (lm, poses) = inputs(&d, 20);
    let field = d.path("f.fif");
    assert!(
        fif(&[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "gp-trace:30",
            "--min",
            "0,0,0",
            "--max",
            "1,1,1",
            "--res",
            "1",
            "--out",
            s(&field)
        ])
        .0
    );
    let out = d.path("o.csv");
    for wrong in ["gp:30", "gp-trace:50", "quad-trace:0.5"] {
        fails(
            &[
                "eval",
                "--poses",
                s(&poses),
                "--field",
                s(&field),
                "--model",
                wrong,
                "--out",
                s(&out),
            ],
            &["f.fif", "gp-trace:30", wrong],
            &out,
        );
    }
    let poses_in = d.file("p.csv", "tx,ty,tz,qw,qx,qy,qz\n0.5,0.5,0.5,1,0,0,0\n");
    assert!(
        fif(&[
            "eval",
            "--poses",
            s(&poses_in),
            "--field",
            s(&field),
            "--model",
            "gp-trace:30",
            "--out",
            s(&out)
        ])
        .0
    );
}

#[test]
fn error_missing_file() {
    let d = Dir::new("e9");
    let (_, poses) = inputs(&d, 10);
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            "/nonexistent/lm.csv",
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["/nonexistent/lm.csv"],
        &out,
    );
}

#[test]
fn error_bad_camera_file() {
    let d = Dir::new("e10");
    let (lm, poses) = inputs(&d, 10);
    let cam = d.file(
        "cam.json",
        r#"{"fx": 320, "fy": 320, "cx": 320, "cy": 240, "width": 640}"#,
    );
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "pc",
            "--camera",
            s(&cam),
            "--out",
            s(&out),
        ],
        &["cam.json", "height"],
        &out,
    );
}

#[test]
fn error_gp_params_for_another_sample_count() {
    let d = Dir::new("e11");
    let (lm, poses) = inputs(&d, 10);
    let gp = d.file("gp.json", r#"{"n_samples":30,"length_scale":0.6,"variance":0.1,"noise":1e-10,"k_s":15,"hfov_deg":45}"#);
    let out = d.path("o.csv");
    fails(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&poses),
            "--model",
            "gp:70",
            "--gp-params",
            s(&gp),
            "--out",
            s(&out),
        ],
        &["n_samples", "gp:70"],
        &out,
    );
}

#[test]
fn render_writes_rgb_and_depth_per_pose_and_refuses_an_unknown_scene() {
    let d = Dir::new("render");
    let poses = d.file(
        "p.csv",
        "tx,ty,tz,qw,qx,qy,qz\n3,2.5,1.5,0.5,-0.5,0.5,-0.5\n3,2.5,1.5,1,0,0,0\n",
    );
    let cam = d.file(
        "cam.json",
        r#"{"fx": 40, "fy": 40, "cx": 40, "cy": 30, "width": 80, "height": 60}"#,
    );
    let out = d.path("views");
    let (ok, stdout, err) = fif(&[
        "render",
        "--scene",
        "room",
        "--poses",
        s(&poses),
        "--camera",
        s(&cam),
        "--out",
        s(&out),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("rendered 2 views"), "{stdout}");
    for f in [
        "000000.png",
        "000000_depth.png",
        "000001.png",
        "000001_depth.png",
    ] {
        let bytes = std::fs::read(out.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
    }
    let (ok, _, err) = fif(&[
        "render",
        "--scene",
        "castle",
        "--poses",
        s(&poses),
        "--out",
        s(&out),
    ]);
    assert!(!ok && err.contains("castle"), "{err}");
}

#[test]
fn demo_runs_and_writes_its_files() {
    let d = Dir::new("demo");
    let (ok, out, err) = fif(&[
        "demo",
        "--out",
        s(&d.0.0),
        "--model",
        "quad:0.5",
        "--poses",
        "20",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("median") && out.contains("faster"), "{out}");
    for f in ["landmarks.csv", "poses.csv", "field.fif", "eval.csv"] {
        assert!(d.path(f).exists(), "{f}");
    }
}

/// Regression: `fif fit-gp --out results/gp/gp_70.json` on a fresh clone failed because
/// `results/gp/` did not exist (the first cold CI run of `just reproduce --quick` stopped there).
#[test]
fn regression_fit_gp_creates_its_output_folder() {
    let d = Dir::new("fitgp");
    let out = d.path("new/nested/gp.json");
    let (ok, stdout, stderr) = fif(&[
        "fit-gp",
        "--samples",
        "30",
        "--landmarks",
        "20",
        "--out",
        s(&out),
    ]);
    assert!(ok, "fit-gp failed: {stdout}\n{stderr}");
    let params: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(params["n_samples"], 30, "{params}");
    let ell = params["length_scale"].as_f64().unwrap();
    assert!(ell.is_finite() && ell > 0.0, "{params}");
}
