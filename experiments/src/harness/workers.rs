//! `--workers N`: run an experiment's cases in `N` processes on this machine. Each worker is
//! this binary again with the same arguments and one share of the cases (`--shard`, composed
//! with a `--shard` the user gave), so a case runs exactly once and stores its resume marker;
//! the parent then runs as usual and finds every case done. This is how a stage bound by one
//! interpreter (the COLMAP bridge holds Python's lock) uses more than one core.

use std::process::Command;

use super::shard::Shard;
use super::{HarnessError, Result};

/// The share of worker `j` (1-based) of `workers` inside `shard`: positions `k` with
/// `k % n == i - 1` (the shard) split by `(k / n) % workers`, which is the shard
/// `i + n (j - 1)` of `n workers`.
pub fn worker_shard(shard: Shard, j: usize, workers: usize) -> Shard {
    Shard {
        index: shard.index + shard.count * (j - 1),
        count: shard.count * workers,
    }
}

/// `args` (without the program name) with every `--workers`, `--shard` and `--run-id` option
/// removed.
fn strip(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip = false;
    for a in args {
        if skip {
            skip = false;
            continue;
        }
        if a == "--workers" || a == "--shard" || a == "--run-id" {
            skip = true;
        } else if !(a.starts_with("--workers=")
            || a.starts_with("--shard=")
            || a.starts_with("--run-id="))
        {
            out.push(a.clone());
        }
    }
    out
}

/// Runs `workers` copies of this binary over the shares of `shard`, each told the run's id
/// `run_id` (so that the markers they write count as computed by this run), and waits for all
/// of them; an error names the workers that failed. Each gets `OPENBLAS_NUM_THREADS` /
/// `OMP_NUM_THREADS` of its share of the cores unless they are set.
pub fn run_workers(name: &str, shard: Shard, workers: usize, run_id: &str) -> Result<()> {
    let exe = std::env::current_exe()
        .map_err(|e| HarnessError::Usage(format!("--workers: cannot find this binary: {e}")))?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let base = strip(&args);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = (cores / workers).max(1).to_string();
    let mut children = Vec::new();
    for j in 1..=workers {
        let share = worker_shard(shard, j, workers);
        let mut cmd = Command::new(&exe);
        cmd.args(&base)
            .arg("--shard")
            .arg(share.to_string())
            .arg("--run-id")
            .arg(run_id);
        for var in ["OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"] {
            if std::env::var_os(var).is_none() {
                cmd.env(var, &threads);
            }
        }
        let child = cmd
            .spawn()
            .map_err(|e| HarnessError::Usage(format!("--workers: cannot start worker {j}: {e}")))?;
        children.push((j, share, child));
    }
    let mut failed = Vec::new();
    for (j, share, mut child) in children {
        match child.wait() {
            Ok(s) if s.success() => {}
            Ok(s) => failed.push(format!("worker {j} (--shard {share}): {s}")),
            Err(e) => failed.push(format!("worker {j} (--shard {share}): {e}")),
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(HarnessError::Experiment(format!(
            "{name}: {} of {workers} workers failed: {}",
            failed.len(),
            failed.join("; ")
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workers_partition_a_shard_and_together_cover_it() {
        for count in 1..=3 {
            for index in 1..=count {
                let shard = Shard { index, count };
                for workers in 1..=4 {
                    for k in 0..50 {
                        let owners: Vec<usize> = (1..=workers)
                            .filter(|&j| worker_shard(shard, j, workers).takes(k))
                            .collect();
                        if shard.takes(k) {
                            assert_eq!(
                                owners.len(),
                                1,
                                "case {k}, shard {shard}, {workers} workers"
                            );
                        } else {
                            assert!(owners.is_empty(), "case {k} is not in shard {shard}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_worker_command_line_drops_workers_shard_and_run_id() {
        let a: Vec<String> = [
            "--config",
            "c.toml",
            "--workers",
            "2",
            "--shard=1/3",
            "--set",
            "x=1",
            "--workers=4",
            "--shard",
            "2/2",
            "--run-id",
            "r",
            "--run-id=s",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        assert_eq!(strip(&a), vec!["--config", "c.toml", "--set", "x=1"]);
    }
}
