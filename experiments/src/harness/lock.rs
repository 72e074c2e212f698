//! One whole run of an experiment at a time per output root: the run that writes the tables holds
//! a lock file in the experiment's state folder, so that two runs into the same `--out` cannot
//! interleave their `summary.csv`, `raw.csv` and `run.json` (issue 29, cause 9). Shards and
//! `--only` runs store markers only (each written atomically) and take no lock, so shards may
//! share a state folder as documented.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::error::io_error;
use super::{HarnessError, Result};

/// The lock file's name in a state folder.
const LOCK: &str = ".run.lock";

/// A held lock; dropping it releases it.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
}

impl RunLock {
    /// Takes the lock of `experiment` in `state` (its state folder), or explains who holds it. A
    /// lock left by a process that no longer runs (killed) is taken over where that can be told
    /// (Linux: `/proc/<pid>`).
    pub fn take(state: &Path, experiment: &str) -> Result<Self> {
        std::fs::create_dir_all(state).map_err(|e| io_error(state, e))?;
        let path = state.join(LOCK);
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    write!(f, "{}", std::process::id()).map_err(|e| io_error(&path, e))?;
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path)
                        .ok()
                        .and_then(|t| t.trim().parse::<u32>().ok());
                    match holder {
                        Some(pid) if !alive(pid) => {
                            // A lock of a process that is gone: take it over.
                            let _ = std::fs::remove_file(&path);
                        }
                        _ => {
                            return Err(HarnessError::Usage(format!(
                                "another run of {experiment} ({}) is writing this output root: \
                                 wait for it, or remove {} if none is running",
                                holder.map_or("process unknown".into(), |p| format!("process {p}")),
                                path.display()
                            )));
                        }
                    }
                }
                Err(e) => return Err(io_error(&path, e)),
            }
        }
        Err(HarnessError::Usage(format!(
            "{}: the lock could not be taken",
            path.display()
        )))
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Whether process `pid` runs (true where that cannot be told, so a lock is never taken from a
/// live run).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_run_is_refused_while_the_first_holds_the_lock_and_a_dead_holder_is_replaced() {
        let dir = crate::testdir::TestDir::new("run-lock");
        let state = dir.path().join("state/toy");
        let first = RunLock::take(&state, "toy").unwrap();
        let e = RunLock::take(&state, "toy").unwrap_err().to_string();
        assert!(
            e.contains("another run of toy") && e.contains(&std::process::id().to_string()),
            "{e}"
        );
        drop(first);
        let again = RunLock::take(&state, "toy").unwrap();
        drop(again);
        assert!(!state.join(LOCK).exists());
        if cfg!(target_os = "linux") {
            // A pid that cannot be running (above the kernel's pid limit of 2^22).
            std::fs::write(state.join(LOCK), "4194305").unwrap();
            let taken = RunLock::take(&state, "toy").unwrap();
            assert_eq!(
                std::fs::read_to_string(state.join(LOCK)).unwrap(),
                std::process::id().to_string()
            );
            drop(taken);
        }
        // A lock whose holder cannot be read is never taken over.
        std::fs::write(state.join(LOCK), "garbage").unwrap();
        assert!(RunLock::take(&state, "toy").is_err());
    }
}
