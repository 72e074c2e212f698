//! What every result records beside it: the git revision of the code and the machine (the
//! experiment harness puts them into its `run.json`).

/// `git rev-parse HEAD` of the working tree, with `-dirty` when its code has changes (the
/// generated `results/` and `figures/` do not count, so a run after another run's outputs is
/// still clean), or `unknown`.
pub fn git_revision() -> String {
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

/// The paths whose contents are the code that computes results: the crates, the experiments'
/// sources and the locked dependency versions (configs and inputs are in the results' keys).
pub const CODE_PATHS: [&str; 3] = ["crates", "experiments/src", "Cargo.lock"];

/// Whether the working tree's code ([`CODE_PATHS`]) differs from that of `commit` (a
/// [`git_revision`]): `Some(false)` when it is the same, `Some(true)` when it differs, `None`
/// when git cannot tell (no repository, an unknown commit, or a `-dirty` one, whose code was
/// never committed).
pub fn code_differs(commit: &str) -> Option<bool> {
    if commit.ends_with("-dirty") || commit == "unknown" {
        return None;
    }
    let mut args = vec!["diff", "--quiet", commit, "--"];
    args.extend(CODE_PATHS);
    let status = std::process::Command::new("git")
        .args(&args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    match status.code() {
        Some(0) => Some(false),
        Some(1) => Some(true),
        _ => None,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_of_an_unknown_or_dirty_commit_cannot_be_told_apart() {
        assert_eq!(code_differs("unknown"), None);
        assert_eq!(code_differs("0123abc-dirty"), None);
        assert_eq!(
            code_differs("0000000000000000000000000000000000000000"),
            None
        );
        // HEAD's code against the working tree: same or not, git can tell (the tests run in
        // the repository).
        if git_revision() != "unknown" {
            assert!(code_differs("HEAD").is_some());
        }
    }
}
