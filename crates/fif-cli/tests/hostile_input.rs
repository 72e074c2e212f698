//! Issue 10: hostile input. One regression test per cause, named after it; each failed before its
//! fix (a panic, an abort, NaN rows with exit 0, or an input overwritten). Every refusal must be
//! exit status 2 with exactly one line on stderr, no panic, and no output file.
#![allow(clippy::unwrap_used)] // test helpers: a failed unwrap is a failed test

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::s;

fn dir(name: &str) -> common::Dir {
    common::Dir::new("hostile", name)
}

fn fif(args: &[&str]) -> (Option<i32>, String, String) {
    let out = common::run(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Expects a clean refusal: status 2, one stderr line containing every needle, no panic.
fn refused(args: &[&str], needles: &[&str]) -> String {
    let (code, _, err) = fif(args);
    assert_eq!(code, Some(2), "expected exit 2 for {args:?}, stderr: {err}");
    assert_eq!(
        err.trim().lines().count(),
        1,
        "one line expected for {args:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' missing for {args:?}: {err}");
    }
    err
}

fn succeeds(args: &[&str]) -> String {
    let (code, out, err) = fif(args);
    assert_eq!(code, Some(0), "{args:?} failed: {err}");
    out
}

/// Every number of an eval CSV (header skipped) is finite.
fn all_finite(csv: &Path) -> bool {
    let text = std::fs::read_to_string(csv).unwrap();
    text.lines()
        .skip(1)
        .flat_map(|l| l.split(','))
        .all(|c| c.parse::<f64>().map(f64::is_finite).unwrap_or(false))
}

fn landmarks(d: &common::Dir) -> PathBuf {
    d.file(
        "lm.csv",
        "x,y,z\n1,0,3\n-1,0.5,3\n0,-1,2\n2,1,4\n0.5,0.2,2.5\n",
    )
}

fn poses(d: &common::Dir) -> PathBuf {
    d.file(
        "poses.csv",
        "tx,ty,tz,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0.2,0.1,0,1,0,0,0\n",
    )
}

fn small_field(d: &common::Dir, model: &str) -> PathBuf {
    let lm = landmarks(d);
    let f = d.path("f.fif");
    succeeds(&[
        "build",
        "--landmarks",
        s(&lm),
        "--model",
        model,
        "--min",
        "-1,-1,-1",
        "--max",
        "1,1,1",
        "--res",
        "0.5",
        "--out",
        s(&f),
    ]);
    f
}

#[test]
fn regression_lattice_size_overflow() {
    let d = dir("overflow");
    let lm = landmarks(&d);
    let out = d.path("f.fif");
    // Extents of 1e30 (wrapped to a 0-point field before) are beyond the coordinate bound.
    refused(
        &[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "1e30,1e30,1e30",
            "--res",
            "1",
            "--out",
            s(&out),
        ],
        &["1e30"],
    );
    // 2^32 x 2^32 points inside the bound: too many points per axis.
    refused(
        &[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "4.294967296,4.294967296,0",
            "--res",
            "1e-9",
            "--out",
            s(&out),
        ],
        &["points per axis"],
    );
    // 1e12 points: refused by the memory budget before anything is allocated.
    refused(
        &[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "999999,999999,0",
            "--res",
            "1",
            "--out",
            s(&out),
        ],
        &["memory budget"],
    );
    assert!(!out.exists());
}

#[test]
fn regression_allocation_aborts() {
    let d = dir("alloc");
    let lm = landmarks(&d);
    let out = d.path("f.fif");
    // 1e9 points x 210 numbers.
    refused(
        &[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "999,999,999",
            "--res",
            "1",
            "--out",
            s(&out),
        ],
        &["memory budget", "1000000000 points"],
    );
    let lout = d.path("lm_out.csv");
    refused(
        &[
            "simulate",
            "landmarks",
            "--n",
            "100000000000",
            "--out",
            s(&lout),
        ],
        &["--n"],
    );
    refused(
        &["simulate", "landmarks", "--n", "1e19", "--out", s(&lout)],
        &["1e19"],
    );
    refused(
        &[
            "--memory-budget",
            "1M",
            "simulate",
            "landmarks",
            "--n",
            "1000000",
            "--out",
            s(&lout),
        ],
        &["memory budget"],
    );
    refused(
        &["threshold", "--model", "pc", "--sets", "1000000000000"],
        &["--sets"],
    );
    refused(
        &[
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "gp:200000",
            "--min",
            "0,0,0",
            "--max",
            "1,1,1",
            "--res",
            "1",
            "--out",
            s(&out),
        ],
        &["N_s", "2000"],
    );
    assert!(!out.exists() && !lout.exists());
}

#[test]
fn regression_extreme_values_gave_nan_with_exit_0() {
    let d = dir("extreme");
    // A landmark 1e-160 m from the lattice point at the origin (and from the camera of pose 0).
    let lm = d.file(
        "lm.csv",
        "x,y,z\n1e-160,0,0\n1,0,3\n-1,0.5,3\n0,-1,2\n2,1,4\n",
    );
    let p = poses(&d);
    let out = d.path("o.csv");
    for model in ["pc", "quad:0.5", "gp:30"] {
        succeeds(&[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            model,
            "--out",
            s(&out),
        ]);
        assert!(all_finite(&out), "{model}: non-finite rows");
    }
    succeeds(&[
        "eval",
        "--landmarks",
        s(&lm),
        "--poses",
        s(&p),
        "--model",
        "gp:30",
        "--at",
        "nearest",
        "--min",
        "-1,-1,-1",
        "--max",
        "1,1,1",
        "--res",
        "0.5",
        "--out",
        s(&out),
    ]);
    assert!(all_finite(&out));
    // A landmark at 1e200 m is refused, naming the file, row and field.
    let far = d.file("far.csv", "x,y,z\n1,0,3\n1e200,0,0\n");
    refused(
        &[
            "eval",
            "--landmarks",
            s(&far),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["far.csv", "line 3", "'x'", "1e200"],
    );
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--sigma",
            "1e-170",
            "--out",
            s(&out),
        ],
        &["--sigma", "1e-170"],
    );
}

#[test]
fn regression_sigma_validated_in_every_subcommand() {
    let d = dir("sigma");
    let (lm, p) = (landmarks(&d), poses(&d));
    let out = d.path("o.csv");
    for bad in ["0", "NaN", "inf", "-1", "1e9"] {
        refused(
            &[
                "eval",
                "--landmarks",
                s(&lm),
                "--poses",
                s(&p),
                "--model",
                "pc",
                "--sigma",
                bad,
                "--out",
                s(&out),
            ],
            &["--sigma"],
        );
        let flag = format!("--sigma={bad}");
        refused(
            &[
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
                &flag,
                "--out",
                s(&out),
            ],
            &["--sigma"],
        );
    }
    assert!(!out.exists());
    succeeds(&[
        "eval",
        "--landmarks",
        s(&lm),
        "--poses",
        s(&p),
        "--model",
        "pc",
        "--sigma",
        "0.01",
        "--out",
        s(&out),
    ]);
}

/// The byte range of `needle` in `bytes`.
fn find(bytes: &[u8], needle: &[u8]) -> usize {
    bytes
        .windows(needle.len())
        .position(|w| w == needle)
        .unwrap()
}

#[test]
fn regression_field_header_outside_the_checksum() {
    let d = dir("header");
    let f = small_field(&d, "gp:30");
    let p = poses(&d);
    let good = std::fs::read(&f).unwrap();
    let out = d.path("o.csv");
    // Edits of the same length, each once: resolution, a GP length scale digit, the box, dims.
    // A header that no longer describes a valid lattice is refused by its validation; a valid
    // but different one (the length scale) by the checksum, which now covers the header.
    for (from, to, why) in [
        (&b"\"res\":0.5"[..], &b"\"res\":0.7"[..], "whole multiple"),
        (b"\"res\":0.5", b"\"res\":0.0", "resolution"),
        (b"\"length_scale\":0.", b"\"length_scale\":1.", "checksum"),
        (b"\"min\":[-1.0", b"\"min\":[-2.0", "dims"),
        (b"\"dims\":[5", b"\"dims\":[4", "dims"),
    ] {
        let mut bytes = good.clone();
        let at = find(&bytes, from);
        bytes[at..at + to.len()].copy_from_slice(to);
        let edited = d.path("edited.fif");
        std::fs::write(&edited, &bytes).unwrap();
        refused(
            &[
                "eval",
                "--field",
                s(&edited),
                "--poses",
                s(&p),
                "--out",
                s(&out),
            ],
            &["edited.fif", why],
        );
        refused(&["info", s(&edited)], &["edited.fif"]);
    }
    // A version-1 file is refused with the way out.
    let mut v1 = good.clone();
    v1[8..12].copy_from_slice(&1u32.to_le_bytes());
    let old = d.path("old.fif");
    std::fs::write(&old, &v1).unwrap();
    refused(
        &["info", s(&old)],
        &["old.fif", "version 1", "rebuild", "fif build"],
    );
    assert!(!out.exists());
}

#[test]
fn regression_csv_cell_count_unchecked() {
    let d = dir("cells");
    let p = poses(&d);
    let out = d.path("o.csv");
    let comma = d.file("comma.csv", "x,y,z\n2,311,2,734,1,5\n");
    refused(
        &[
            "eval",
            "--landmarks",
            s(&comma),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["comma.csv", "line 2", "6 cells", "header has 3"],
    );
    let dup = d.file("dup.csv", "x,x,y,z\n1,2,3,4\n");
    refused(
        &[
            "eval",
            "--landmarks",
            s(&dup),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            s(&out),
        ],
        &["dup.csv", "'x' twice"],
    );
}

#[test]
fn regression_out_equal_to_an_input_destroyed_it() {
    let d = dir("sameout");
    let (lm, p) = (landmarks(&d), poses(&d));
    let f = small_field(&d, "quad:0.5");
    let (lm0, p0, f0) = (
        std::fs::read(&lm).unwrap(),
        std::fs::read(&p).unwrap(),
        std::fs::read(&f).unwrap(),
    );
    refused(
        &[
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
            s(&lm),
        ],
        &["same file", "--landmarks"],
    );
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            s(&p),
        ],
        &["same file", "--poses"],
    );
    refused(
        &["eval", "--field", s(&f), "--poses", s(&p), "--out", s(&f)],
        &["same file", "--field"],
    );
    // Through a symlink and another spelling of the path.
    let link = d.path("link.csv");
    std::os::unix::fs::symlink(&lm, &link).unwrap();
    refused(
        &[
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
            s(&link),
        ],
        &["same file"],
    );
    let dotted = d.0.join(".").join("poses.csv");
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            s(&dotted),
        ],
        &["same file"],
    );
    assert_eq!(std::fs::read(&lm).unwrap(), lm0);
    assert_eq!(std::fs::read(&p).unwrap(), p0);
    assert_eq!(std::fs::read(&f).unwrap(), f0);
}

#[test]
fn regression_atomic_writes_renamed_over_anything() {
    use std::os::unix::fs::FileTypeExt;
    let d = dir("special");
    let (lm, p) = (landmarks(&d), poses(&d));
    let eval_to = |out: &str| {
        fif(&[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "pc",
            "--out",
            out,
        ])
    };
    // /dev/null stays a device.
    let (code, _, err) = eval_to("/dev/null");
    assert_eq!(code, Some(0), "{err}");
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // `-` is standard output.
    let (code, out, _) = eval_to("-");
    assert_eq!(code, Some(0));
    assert!(
        out.starts_with("i,f00,") && out.lines().count() == 3,
        "{out}"
    );
    // A FIFO is streamed into, not replaced.
    let fifo = d.path("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = eval_to(s(&fifo));
    assert_eq!(code, Some(0), "{err}");
    assert!(reader.join().unwrap().starts_with("i,f00,"));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // A symlinked output is written through; the link stays a link.
    let target = d.file("target.csv", "old");
    let link = d.path("out-link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, _, _) = eval_to(s(&link));
    assert_eq!(code, Some(0));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with("i,f00,")
    );
    // No temporary is left beside the outputs.
    assert!(
        d.names().iter().all(|n| !n.starts_with('.')),
        "{:?}",
        d.names()
    );
    // A missing output folder fails before any work (here: before the landmarks are read).
    refused(
        &[
            "build",
            "--landmarks",
            s(&d.path("missing.csv")),
            "--model",
            "quad:0.5",
            "--min",
            "0,0,0",
            "--max",
            "1,1,1",
            "--res",
            "1",
            "--out",
            s(&d.path("no/such/f.fif")),
        ],
        &["--out", "folder"],
    );
}

#[test]
fn regression_interrupted_write_left_a_temporary_file() {
    let d = dir("sigint");
    let lm = d.file(
        "lm.csv",
        &(0..400)
            .map(|i| {
                format!(
                    "{},{},{}\n",
                    (i % 20) as f64 * 0.5 - 5.0,
                    (i / 20) as f64 * 0.5 - 5.0,
                    3.0
                )
            })
            .fold(String::from("x,y,z\n"), |a, l| a + &l),
    );
    let out = d.path("big.fif");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fif"))
        .args([
            "build",
            "--landmarks",
            s(&lm),
            "--model",
            "gp:150",
            "--min",
            "-4,-4,-2",
            "--max",
            "4,4,2",
            "--res",
            "0.1",
            "--out",
            s(&out),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    // SIGTERM, not SIGINT: a test run started as a background job of a shell without job
    // control inherits an ignored SIGINT (POSIX shells ignore it for asynchronous commands), so
    // the build would finish. Neither signal has a handler here: both end the process as Ctrl-C.
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "the build must have been interrupted (make it larger)"
    );
    assert_eq!(
        d.names(),
        vec!["lm.csv"],
        "nothing but the input may remain"
    );
}

#[test]
fn regression_panics_on_ordinary_arguments() {
    let d = dir("panics");
    let out = d.path("x.csv");
    refused(
        &[
            "simulate",
            "landmarks",
            "--min",
            "-1e308,0,0",
            "--max",
            "1e308,1,1",
            "--out",
            s(&out),
        ],
        &["1e308"],
    );
    refused(
        &["threshold", "--model", "pc", "--d-max", "inf"],
        &["--d-max", "inf"],
    );
    let demo = d.path("demo");
    refused(&["demo", "--poses", "0", "--out", s(&demo)], &["--poses"]);
    assert!(!demo.exists() && !out.exists());
}

#[test]
fn regression_hangs_without_bounds() {
    let d = dir("hangs");
    let p = poses(&d);
    refused(
        &[
            "render",
            "--poses",
            s(&p),
            "--supersample",
            "100000",
            "--out",
            s(&d.path("v")),
        ],
        &["--supersample"],
    );
    refused(
        &["threshold", "--model", "pc", "--m", "100000000"],
        &["--m"],
    );
}

/// Issue 29, cause 3: `fif render`'s image is sized by the camera file: a 65535 x 65535 camera
/// (4.3 G pixels, about 51 GB as rendered and written) is refused by the memory budget before a
/// ray is cast or the output folder is made, and within the budget the same scene renders.
#[test]
fn regression_render_images_are_budgeted() {
    let d = dir("render-budget");
    let p = poses(&d);
    let big = d.file(
        "big.json",
        r#"{"fx":20000,"fy":20000,"cx":32767,"cy":32767,"width":65535,"height":65535}"#,
    );
    let v = d.path("v");
    refused(
        &[
            "--memory-budget",
            "1G",
            "render",
            "--poses",
            s(&p),
            "--camera",
            s(&big),
            "--out",
            s(&v),
        ],
        &["65535x65535 image", "memory budget"],
    );
    assert!(!v.exists());
    let small = d.file(
        "small.json",
        r#"{"fx":20,"fy":20,"cx":20,"cy":15,"width":40,"height":30}"#,
    );
    // 40 x 30 pixels: 14,400 bytes, refused at 14,399 and rendered at 14,400.
    let at = |budget: &str| {
        vec![
            "--memory-budget".to_string(),
            budget.to_string(),
            "render".into(),
            "--poses".into(),
            s(&p).to_string(),
            "--camera".into(),
            s(&small).to_string(),
            "--out".into(),
            s(&v).to_string(),
        ]
    };
    let args = at("14399");
    refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        &["40x30 image"],
    );
    let args = at("14400");
    succeeds(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(v.join("000000.png").exists());
}

#[test]
fn regression_simulate_accepted_min_greater_than_max() {
    let d = dir("minmax");
    let out = d.path("x.csv");
    for kind in ["landmarks", "poses"] {
        refused(
            &[
                "simulate",
                kind,
                "--min",
                "1,0,0",
                "--max",
                "0,1,1",
                "--out",
                s(&out),
            ],
            &["box axis 0", "min must be <= max"],
        );
    }
    assert!(!out.exists());
}

#[test]
fn regression_options_silently_ignored() {
    let d = dir("ignored");
    let (lm, p) = (landmarks(&d), poses(&d));
    let f = small_field(&d, "gp:30");
    let out = d.path("o.csv");
    let cam = d.file(
        "cam.json",
        r#"{"fx":320,"fy":320,"cx":320,"cy":240,"width":640,"height":480}"#,
    );
    let gp = d.path("no-such-gp.json");
    for extra in [
        vec!["--range-max", "3"],
        vec!["--sigma", "2"],
        vec!["--camera", s(&cam)],
        vec!["--landmarks", s(&lm)],
        vec!["--gp-params", s(&gp)],
        vec!["--min", "0,0,0", "--max", "1,1,1", "--res", "1"],
    ] {
        let mut args = vec!["eval", "--field", s(&f), "--poses", s(&p), "--out", s(&out)];
        args.extend(&extra);
        refused(&args, &["cannot be used with"]);
    }
    // --gp-params is opened (a missing one is an error) and applies to gp models only.
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "gp:30",
            "--gp-params",
            s(&gp),
            "--out",
            s(&out),
        ],
        &["no-such-gp.json"],
    );
    let gp30 = d.file("gp30.json", &succeeds(&["gp-params", "--samples", "30"]));
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "quad:0.5",
            "--gp-params",
            s(&gp30),
            "--out",
            s(&out),
        ],
        &[
            "--model quad:0.5 with --gp-params",
            "apply to gp models only",
        ],
    );
    // The GP's FoV must match the camera's: a 60 deg half-FoV camera is refused for gp:30.
    let wide = d.file(
        "wide.json",
        r#"{"fx":184.75,"fy":184.75,"cx":320,"cy":240,"width":640,"height":480}"#,
    );
    refused(
        &[
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--model",
            "gp:30",
            "--camera",
            s(&wide),
            "--out",
            s(&out),
        ],
        &["wide.json", "half FoV", "hfov_deg 45", "fit-gp"],
    );
    assert!(!out.exists());
    // The paper's camera given explicitly is accepted for the GP.
    succeeds(&[
        "eval",
        "--landmarks",
        s(&lm),
        "--poses",
        s(&p),
        "--model",
        "gp:30",
        "--camera",
        s(&cam),
        "--out",
        s(&out),
    ]);
}

#[test]
fn regression_implausible_parameters_accepted() {
    let d = dir("implausible");
    let (lm, p) = (landmarks(&d), poses(&d));
    let out = d.path("o.csv");
    let eval = |extra: &[&str], needles: &[&str]| {
        let mut args = vec![
            "eval",
            "--landmarks",
            s(&lm),
            "--poses",
            s(&p),
            "--out",
            s(&out),
        ];
        args.extend(extra);
        refused(&args, needles);
    };
    eval(&["--model", "quad:-1"], &["v_alpha", "(0, 1)"]);
    eval(&["--model", "quad:2"], &["v_alpha", "(0, 1)"]);
    for (name, json, needle) in [
        (
            "cx.json",
            r#"{"fx":320,"fy":320,"cx":700,"cy":240,"width":640,"height":480}"#,
            "camera.cx",
        ),
        (
            "fx.json",
            r#"{"fx":1e-300,"fy":320,"cx":320,"cy":240,"width":640,"height":480}"#,
            "camera.fx",
        ),
        (
            "w.json",
            r#"{"fx":320,"fy":320,"cx":320,"cy":240,"width":640.5,"height":480}"#,
            "camera.width",
        ),
        (
            "k1.json",
            r#"{"fx":320,"fy":320,"cx":320,"cy":240,"width":640,"height":480,"k1":0.1}"#,
            "k1",
        ),
    ] {
        let cam = d.file(name, json);
        eval(&["--model", "pc", "--camera", s(&cam)], &[name, needle]);
    }
    assert!(!out.exists());
}

/// Every file under `tests/data/malformed/<kind>/` is refused cleanly by the command that reads
/// that kind, and the message names the file.
#[test]
fn every_shipped_malformed_input_is_refused_cleanly() {
    let d = dir("malformed");
    let (lm, p) = (landmarks(&d), poses(&d));
    let out = d.path("o.out");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/malformed");
    let mut n = 0;
    for kind in ["landmarks", "poses", "cameras", "gp_params", "fields"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(kind))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for f in files {
            let fs = s(&f);
            let args: Vec<&str> = match kind {
                "landmarks" => vec![
                    "eval",
                    "--landmarks",
                    fs,
                    "--poses",
                    s(&p),
                    "--model",
                    "pc",
                    "--out",
                    s(&out),
                ],
                "poses" => vec![
                    "eval",
                    "--landmarks",
                    s(&lm),
                    "--poses",
                    fs,
                    "--model",
                    "pc",
                    "--out",
                    s(&out),
                ],
                "cameras" => vec![
                    "eval",
                    "--landmarks",
                    s(&lm),
                    "--poses",
                    s(&p),
                    "--model",
                    "quad:0.5",
                    "--camera",
                    fs,
                    "--out",
                    s(&out),
                ],
                "gp_params" => vec![
                    "eval",
                    "--landmarks",
                    s(&lm),
                    "--poses",
                    s(&p),
                    "--model",
                    "gp:30",
                    "--gp-params",
                    fs,
                    "--out",
                    s(&out),
                ],
                _ => vec!["eval", "--field", fs, "--poses", s(&p), "--out", s(&out)],
            };
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            refused(&args, &[&name]);
            n += 1;
        }
    }
    assert!(n >= 30, "only {n} malformed inputs shipped");
    assert!(!out.exists());
}

/// Issue 29, cause 2: the files a tool names itself (`fif render`'s images, `fif demo`'s four
/// files) followed a symlink planted at their name and overwrote the file outside the output
/// folder. Now the link is replaced by the output and its target is left alone.
#[test]
fn regression_tool_named_outputs_followed_planted_symlinks() {
    let d = dir("planted");
    let outside = d.file("outside.txt", "precious");
    let poses = d.file("p.csv", "tx,ty,tz,qw,qx,qy,qz\n3,2.5,1.5,1,0,0,0\n");
    let cam = d.file(
        "cam.json",
        r#"{"fx": 20, "fy": 20, "cx": 20, "cy": 15, "width": 40, "height": 30}"#,
    );
    let views = d.path("views");
    let demo = d.path("demo");
    for (folder, name) in [
        (&views, "000000.png"),
        (&demo, "eval.csv"),
        (&demo, "field.fif"),
    ] {
        std::fs::create_dir_all(folder).unwrap();
        std::os::unix::fs::symlink(&outside, folder.join(name)).unwrap();
    }
    let render = [
        "render",
        "--scene",
        "room",
        "--poses",
        s(&poses),
        "--camera",
        s(&cam),
        "--out",
        s(&views),
    ];
    succeeds(&render);
    succeeds(&[
        "demo",
        "--out",
        s(&demo),
        "--model",
        "quad:0.5",
        "--poses",
        "20",
    ]);
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
    for (folder, name) in [
        (&views, "000000.png"),
        (&demo, "eval.csv"),
        (&demo, "field.fif"),
    ] {
        let m = std::fs::symlink_metadata(folder.join(name)).unwrap();
        assert!(m.is_file(), "{name} is still a link");
    }
}

/// Issue 29, cause 7: printing to a full standard output (`> /dev/full`) or a closed one (a pipe
/// whose reader has gone) panicked with exit 101 (`println!`), and `--help` to a full device
/// exited 0. Every one is now exit 2 with one line naming standard output.
#[test]
fn regression_printing_to_a_full_or_closed_stdout_panicked() {
    let d = dir("stdout");
    let gp = d.path("gp.json");
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full");
    if full().is_err() {
        eprintln!("SKIPPED: no /dev/full");
        return;
    }
    let field = small_field(&d, "quad:0.5");
    let cases: [Vec<&str>; 4] = [
        vec!["gp-params", "--samples", "70"],
        vec!["info", s(&field)],
        vec!["simulate", "landmarks", "--n", "5", "--out", s(&gp)],
        vec!["--help"],
    ];
    for args in &cases {
        let out = Command::new(env!("CARGO_BIN_EXE_fif"))
            .args(args)
            .stdout(full().unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?} to /dev/full: {err}");
        assert!(
            !err.contains("panicked") && err.contains("standard output"),
            "{args:?}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    // A closed pipe: its reader is gone before fif starts.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_fif"))
        .args(["gp-params", "--samples", "70"])
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(2), "{err}");
}

/// Issue 29, cause 8: `fif demo` computed everything and only then found that its `--out`
/// folder could not be made. It now fails first, naming the folder, and computes nothing.
#[test]
fn regression_demo_checked_its_folder_after_the_work() {
    let d = dir("demo-out");
    let file = d.file("a-file", "x");
    let bad = file.join("demo");
    let args = [
        "demo",
        "--out",
        s(&bad),
        "--model",
        "quad:0.5",
        "--poses",
        "20",
    ];
    refused(&args, &["a-file"]);
    // The demo prints its summary lines as it computes: before the fix they came first.
    let (_, stdout, _) = fif(&args);
    assert!(
        stdout.is_empty(),
        "the demo worked before refusing: {stdout}"
    );
}
