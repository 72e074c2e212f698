//! `just reproduce`: the whole pipeline, stage by stage, resumable. Each stage runs one of the
//! experiment binaries (siblings of this executable) with its config; a stage whose config,
//! binary and inputs are unchanged since its last successful run is skipped (the marker holds
//! a hash of them). Inside the stages, the mapping, field builds, planning runs and
//! localizations have caches of their own, so an interrupted stage resumes where it stopped.
//!
//! Stages: setup check, GP fit, the five simulation experiments, warehouse mapping, RRT*,
//! trajectory optimisation, localization of the planned motions, results page. Child output
//! goes to `out/reproduce/<stage>.log`; a summary table ends the run.

mod stages;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::Parser;

pub use stages::{Stage, stages};

/// Runs the full pipeline (or the CI-sized one with --quick).
#[derive(Parser, Debug)]
pub struct Args {
    /// CI-sized run of every stage (under 15 minutes on 2 cores).
    #[arg(long)]
    pub quick: bool,
    /// Run every stage even when its marker says it is up to date.
    #[arg(long)]
    pub force: bool,
    /// Only the stages named (comma separated), e.g. `--only rrt,plan_eval`.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Run only this shard of every harness stage's cases (`i/n`, see `experiments/README.md`):
    /// the stage stores its cases' markers and writes no tables, and its stage marker is not
    /// set. Use it with `--only <stage>` on each machine (sharing `out/state/`), then run
    /// `--only <stage>` once without it for the tables, stage by stage.
    #[arg(long)]
    pub shard: Option<String>,
    /// Where markers and logs go.
    #[arg(long, default_value = "out/reproduce")]
    pub state: PathBuf,
}

/// The whole `reproduce` binary: one error line and exit 2 on failure.
pub fn main() -> std::process::ExitCode {
    crate::run(|| run(&Args::parse()))
}

fn file_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_default()
}

/// One line of the closing table: stage, status, seconds.
type ReportLine = (String, String, f64);

/// Runs the stages `args` selects.
pub fn run(args: &Args) -> Result<(), String> {
    let exe_dir = std::env::current_exe()
        .map_err(|e| format!("cannot find this executable: {e}"))?
        .parent()
        .map(Path::to_path_buf)
        .ok_or("this executable has no folder")?;
    std::fs::create_dir_all(&args.state).map_err(|e| format!("{}: {e}", args.state.display()))?;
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
    let mut report: Vec<ReportLine> = Vec::new();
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
        let key = stage_key(stage, &binary);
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
        let label = format!("[{}/{n}] {}", k + 1, stage.name);
        let mut stage = stage.clone();
        let sharded = args.shard.is_some() && stage.harness;
        if let (Some(sh), true) = (&args.shard, stage.harness) {
            stage.args.extend(["--shard".to_string(), sh.clone()]);
        }
        match run_stage(&stage, &binary, &args.state, &label) {
            Ok(secs) => {
                println!("[{}/{n}] {:<18} done in {secs:.1} s", k + 1, stage.name);
                if !sharded {
                    fif_core::io::write_atomic_own(&marker, key.as_bytes())
                        .map_err(|e| e.to_string())?;
                }
                report.push((stage.name.into(), "ran".into(), secs));
            }
            Err((secs, why)) => {
                report.push((stage.name.into(), "FAILED".into(), secs));
                print_report(&report, total.elapsed().as_secs_f64());
                return Err(why);
            }
        }
    }
    print_report(&report, total.elapsed().as_secs_f64());
    Ok(())
}

/// The marker key of a stage: its arguments, config, binary and inputs.
fn stage_key(stage: &Stage, binary: &Path) -> String {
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
        file_bytes(binary),
    ];
    parts.extend(stage.inputs.iter().map(|p| file_bytes(p)));
    let refs: Vec<&[u8]> = parts.iter().map(|p| p.as_slice()).collect();
    crate::planning::content_hash(&refs)
}

/// Runs one stage with its output in `<state>/<stage>.log`; the seconds it took, or the seconds
/// and an error naming the end of the log.
fn run_stage(
    stage: &Stage,
    binary: &Path,
    state: &Path,
    label: &str,
) -> Result<f64, (f64, String)> {
    let log = state.join(format!("{}.log", stage.name));
    let spinner = indicatif::ProgressBar::new_spinner();
    spinner.set_message(format!("{label} (log: {})", log.display()));
    spinner.enable_steady_tick(std::time::Duration::from_millis(200));
    let t = Instant::now();
    let io = |e: std::io::Error| (0.0, format!("{}: {e}", log.display()));
    let log_file = std::fs::File::create(&log).map_err(io)?;
    let err_file = log_file.try_clone().map_err(io)?;
    let status = Command::new(binary)
        .args(&stage.args)
        .stdout(log_file)
        .stderr(err_file)
        .status()
        .map_err(|e| {
            (
                0.0,
                format!("{}: cannot start {}: {e}", stage.name, binary.display()),
            )
        })?;
    spinner.finish_and_clear();
    let secs = t.elapsed().as_secs_f64();
    if status.success() {
        return Ok(secs);
    }
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    let mut tail: Vec<&str> = text.lines().rev().take(5).collect();
    tail.reverse();
    Err((
        secs,
        format!(
            "stage {} failed ({status}); end of {}:\n  {}",
            stage.name,
            log.display(),
            tail.join("\n  ")
        ),
    ))
}

fn print_report(report: &[ReportLine], total: f64) {
    println!("\n| stage | status | seconds |\n|---|---|---:|");
    for (s, st, t) in report {
        println!("| {s} | {st} | {t:.1} |");
    }
    println!("| total | | {total:.1} |");
}
