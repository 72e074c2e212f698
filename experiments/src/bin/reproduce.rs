//! `just reproduce`: the whole pipeline, stage by stage, resumable. Each stage runs one of the
//! experiment binaries (siblings of this executable) with its config; a stage whose config,
//! binary and inputs are unchanged since its last successful run is skipped (the marker holds
//! a hash of them). Inside the stages, the mapping, field builds, planning runs and
//! localizations have caches of their own, so an interrupted stage resumes where it stopped.
//!
//! Stages: setup check, GP fit, the five simulation experiments, warehouse mapping, RRT*,
//! trajectory optimisation, localization of the planned motions, results page. Child output
//! goes to `out/reproduce/<stage>.log`; a summary table ends the run.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::Parser;
use fif_experiments::planning::content_hash;

/// Runs the full pipeline (or the CI-sized one with --quick).
#[derive(Parser, Debug)]
struct Args {
    /// CI-sized run of every stage (under 15 minutes on 2 cores).
    #[arg(long)]
    quick: bool,
    /// Run every stage even when its marker says it is up to date.
    #[arg(long)]
    force: bool,
    /// Only the stages named (comma separated), e.g. `--only rrt,plan_eval`.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Where markers and logs go.
    #[arg(long, default_value = "out/reproduce")]
    state: PathBuf,
}

struct Stage {
    name: &'static str,
    binary: &'static str,
    args: Vec<String>,
    /// Files whose content decides whether the stage must rerun (besides its config & binary).
    inputs: Vec<PathBuf>,
    /// Cheap stages that read everything (the results page) always run.
    always: bool,
}

fn config_arg(name: &str) -> Vec<String> {
    vec!["--config".into(), format!("experiments/config/{name}.toml")]
}

fn stages(quick: bool) -> Vec<Stage> {
    let q = |mut v: Vec<String>| {
        if quick {
            v.push("--quick".into());
        }
        v
    };
    let mut s = vec![Stage {
        name: "gp_fit",
        binary: "fif",
        args: vec![
            "fit-gp".into(),
            "--samples".into(),
            "70".into(),
            "--landmarks".into(),
            if quick { "200" } else { "1000" }.into(),
            "--seed".into(),
            "0".into(),
            "--out".into(),
            "results/gp/gp_70.json".into(),
        ],
        inputs: vec![],
        always: false,
    }];
    for exp in [
        "accuracy",
        "timing",
        "optimal_views",
        "smoothness",
        "visibility_models",
    ] {
        // Harness experiments: with --quick they lay `<exp>.quick.toml` over the config and
        // write under out/quick/.
        s.push(Stage {
            name: exp,
            binary: exp,
            args: q(config_arg(exp)),
            inputs: vec![PathBuf::from(format!(
                "experiments/config/{exp}.quick.toml"
            ))],
            always: false,
        });
    }
    s.push(Stage {
        name: "map_warehouse",
        binary: "map_warehouse",
        args: q(config_arg("map_warehouse")),
        inputs: vec![],
        always: false,
    });
    let landmark_sets = vec![
        PathBuf::from("results/warehouse/r2-a20.csv"),
        PathBuf::from("results/warehouse/r1-a30.csv"),
    ];
    for planner in ["rrt", "trajopt"] {
        s.push(Stage {
            name: planner,
            binary: planner,
            args: q(config_arg(planner)),
            inputs: landmark_sets.clone(),
            always: false,
        });
    }
    s.push(Stage {
        name: "plan_eval",
        binary: "plan_eval",
        args: q(config_arg("plan_eval")),
        inputs: vec![
            PathBuf::from("results/warehouse/model.json"),
            PathBuf::from("results/planning/rrt/summary.csv"),
            PathBuf::from("results/planning/trajopt/summary.csv"),
        ],
        always: false,
    });
    s.push(Stage {
        name: "results_page",
        binary: "results_page",
        // A quick run's page goes with its results (out/quick/results/README.md).
        args: if quick {
            vec!["--results".into(), "out/quick/results".into()]
        } else {
            vec![]
        },
        inputs: vec![],
        always: true,
    });
    s
}

fn file_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_default()
}

fn main() -> std::process::ExitCode {
    fif_experiments::run(|| {
        let args = Args::parse();
        let exe_dir = std::env::current_exe()
            .map_err(|e| format!("cannot find this executable: {e}"))?
            .parent()
            .map(Path::to_path_buf)
            .ok_or("this executable has no folder")?;
        std::fs::create_dir_all(&args.state)
            .map_err(|e| format!("{}: {e}", args.state.display()))?;
        // Setup check: the COLMAP stages need the venv with pycolmap.
        fif_colmap::open(0).map_err(|e| format!("setup check: {e}"))?;
        let all = stages(args.quick);
        for o in &args.only {
            if !all.iter().any(|s| s.name == o) {
                return Err(format!(
                    "--only: no stage '{o}' (stages: {})",
                    all.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
                ));
            }
        }
        let mut report: Vec<(String, String, f64)> = Vec::new();
        let total = Instant::now();
        let n = all.len();
        for (k, stage) in all.iter().enumerate() {
            if !args.only.is_empty() && !args.only.iter().any(|o| o == stage.name) {
                continue;
            }
            let binary = exe_dir.join(stage.binary);
            if !binary.exists() {
                return Err(format!(
                    "{}: binary {} not built (run `cargo build --release --workspace`)",
                    stage.name,
                    binary.display()
                ));
            }
            let config = stage
                .args
                .iter()
                .position(|a| a == "--config")
                .and_then(|i| stage.args.get(i + 1))
                .map(|c| file_bytes(Path::new(c)))
                .unwrap_or_default();
            let mut parts: Vec<Vec<u8>> = vec![
                stage.args.join(" ").into_bytes(),
                config,
                file_bytes(&binary),
            ];
            parts.extend(stage.inputs.iter().map(|p| file_bytes(p)));
            let refs: Vec<&[u8]> = parts.iter().map(|p| p.as_slice()).collect();
            let key = content_hash(&refs);
            let tag = if args.quick { "quick" } else { "full" };
            let marker = args.state.join(format!("{}.{tag}.done", stage.name));
            if !args.force
                && !stage.always
                && std::fs::read_to_string(&marker).ok().as_deref() == Some(key.as_str())
            {
                println!("[{}/{n}] {:<18} up to date (skipped)", k + 1, stage.name);
                report.push((stage.name.into(), "cached".into(), 0.0));
                continue;
            }
            let log = args.state.join(format!("{}.log", stage.name));
            let spinner = indicatif::ProgressBar::new_spinner();
            spinner.set_message(format!(
                "[{}/{n}] {} (log: {})",
                k + 1,
                stage.name,
                log.display()
            ));
            spinner.enable_steady_tick(std::time::Duration::from_millis(200));
            let t = Instant::now();
            let log_file =
                std::fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
            let err_file = log_file
                .try_clone()
                .map_err(|e| format!("{}: {e}", log.display()))?;
            let status = Command::new(&binary)
                .args(&stage.args)
                .stdout(log_file)
                .stderr(err_file)
                .status()
                .map_err(|e| format!("{}: cannot start {}: {e}", stage.name, binary.display()))?;
            spinner.finish_and_clear();
            let secs = t.elapsed().as_secs_f64();
            if !status.success() {
                let tail: String = std::fs::read_to_string(&log)
                    .unwrap_or_default()
                    .lines()
                    .rev()
                    .take(5)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect::<Vec<_>>()
                    .join("\n  ");
                report.push((stage.name.into(), "FAILED".into(), secs));
                print_report(&report, total.elapsed().as_secs_f64());
                return Err(format!(
                    "stage {} failed ({status}); end of {}:\n  {tail}",
                    stage.name,
                    log.display()
                ));
            }
            println!("[{}/{n}] {:<18} done in {secs:.1} s", k + 1, stage.name);
            fif_core::io::write_atomic(&marker, key.as_bytes()).map_err(|e| e.to_string())?;
            report.push((stage.name.into(), "ran".into(), secs));
        }
        print_report(&report, total.elapsed().as_secs_f64());
        Ok(())
    })
}

fn print_report(report: &[(String, String, f64)], total: f64) {
    println!("\n| stage | status | seconds |\n|---|---|---:|");
    for (s, st, t) in report {
        println!("| {s} | {st} | {t:.1} |");
    }
    println!("| total | | {total:.1} |");
}
