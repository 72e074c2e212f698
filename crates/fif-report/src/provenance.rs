//! What every result records beside it: the git revision of the code and the machine (the
//! experiment harness puts them into its `run.json`).

use std::path::Path;

/// `git rev-parse HEAD` of the working tree, with `-dirty` when it has changes (the generated
/// `results/` and `figures/` do not count, so a run after another run's outputs is still clean),
/// or `unknown`.
pub fn git_revision() -> String {
    git_revision_in(
        Path::new("."),
        &[".", ":(exclude)results", ":(exclude)figures"],
    )
}

/// `git rev-parse HEAD` of the repository of the folder `repo`, with `-dirty` when a tracked
/// file under the git pathspecs `code` has uncommitted changes (the caller says which paths are
/// its code: an edit to a README does not make a run of the code dirty), or `unknown`.
pub fn git_revision_in(repo: &Path, code: &[&str]) -> String {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(repo)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
    };
    match run(&["rev-parse", "HEAD"]) {
        Some(o) => {
            let rev = String::from_utf8_lossy(&o.stdout).trim().to_string();
            let mut args = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            args.extend(code);
            let dirty = run(&args).map(|o| !o.stdout.is_empty()).unwrap_or(false);
            if dirty { format!("{rev}-dirty") } else { rev }
        }
        None => "unknown".into(),
    }
}

/// Whether the code under the git pathspecs `paths` (the caller says which paths are its code)
/// differs between `commit` (a [`git_revision`]) and the working tree: `Some(false)` when it is
/// the same, `Some(true)` when it differs, `None` when git cannot tell (no repository, an
/// unknown commit, or a `-dirty` one, whose code was never committed).
pub fn code_differs(commit: &str, paths: &[&str]) -> Option<bool> {
    code_differs_in(Path::new("."), commit, paths)
}

/// [`code_differs`] for the repository of the folder `repo`.
pub fn code_differs_in(repo: &Path, commit: &str, paths: &[&str]) -> Option<bool> {
    if commit.ends_with("-dirty") || commit == "unknown" {
        return None;
    }
    let status = std::process::Command::new("git")
        .arg("-C")
        .arg(repo)
        .args(["diff", "--quiet", commit, "--"])
        .args(paths)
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
        let code = ["crates"];
        assert_eq!(code_differs("unknown", &code), None);
        assert_eq!(code_differs("0123abc-dirty", &code), None);
        assert_eq!(
            code_differs("0000000000000000000000000000000000000000", &code),
            None
        );
        // HEAD's code against the working tree: same or not, git can tell (the tests run in
        // the repository).
        if git_revision() != "unknown" {
            assert!(code_differs("HEAD", &code).is_some());
        }
    }
}
