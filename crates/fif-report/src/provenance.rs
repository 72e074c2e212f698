//! What every result records beside it: the config, the seed, the git revision and the machine.

use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::Serialize;

use crate::Result;

/// The `run.json` written next to an experiment's results.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    /// Experiment name.
    pub experiment: String,
    /// The full configuration used (serialised config struct).
    pub config: serde_json::Value,
    /// The master seed.
    pub seed: u64,
    /// `git rev-parse HEAD` of the working tree (with `-dirty` when its code has changes; the
    /// generated `results/` and `figures/` do not count, so a run after another run's outputs is
    /// still clean), or `unknown`.
    pub git_revision: String,
    /// CPU model, logical CPU count and OS.
    pub machine: String,
    /// Unix time at the start.
    pub started_unix: u64,
    /// Wall time of the run (s).
    pub duration_s: f64,
    /// Quick (CI) run?
    pub quick: bool,
}

fn git_revision() -> String {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
    };
    match run(&["rev-parse", "HEAD"]) {
        Some(o) => {
            let rev = String::from_utf8_lossy(&o.stdout).trim().to_string();
            let dirty = run(&[
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                ".",
                ":(exclude)results",
                ":(exclude)figures",
            ])
            .map(|o| !o.stdout.is_empty())
            .unwrap_or(false);
            if dirty { format!("{rev}-dirty") } else { rev }
        }
        None => "unknown".into(),
    }
}

/// A description of this machine: CPU model, logical CPUs, OS.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let n = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!("{cpu}, {n} logical CPUs, {}", std::env::consts::OS)
}

impl RunInfo {
    /// Starts a record now.
    pub fn start<C: Serialize>(experiment: &str, config: &C, seed: u64, quick: bool) -> Self {
        Self {
            experiment: experiment.into(),
            config: serde_json::to_value(config).unwrap_or(serde_json::Value::Null),
            seed,
            git_revision: git_revision(),
            machine: machine(),
            started_unix: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
            duration_s: 0.0,
            quick,
        }
    }

    /// Stamps the duration and writes `dir/run.json` atomically.
    pub fn finish(mut self, dir: &Path, started: std::time::Instant) -> Result<()> {
        self.duration_s = started.elapsed().as_secs_f64();
        let text = serde_json::to_string_pretty(&self).unwrap_or_default();
        crate::table::write_atomic(&dir.join("run.json"), text.as_bytes())
    }
}
