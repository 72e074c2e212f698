//! The code whose contents a case's rows depend on: the sources of the crates the experiments
//! link (their normal and build dependencies, found from the manifests; the test below checks
//! the list against them), the experiments' own sources and the locked dependency versions. A
//! marker computed by a commit whose code differs here from the working tree's is stale.
//!
//! Left out, because no case runs them: the crates the experiments do not link (`fif-cli`,
//! `fif-gp`, `fif-py`), every crate's tests, benchmarks and examples, and the results page
//! (`experiments/src/page/` and its binary), which reads the tables a run writes from its rows
//! and is made again on every run. So a change to the Python package or to the page keeps the
//! markers of the planning runs, and a change to a linked library reruns them.

/// The crates the experiments link, by folder under `crates/`.
pub const LINKED_CRATES: [&str; 7] = [
    "fif-colmap",
    "fif-core",
    "fif-plan",
    "fif-render",
    "fif-report",
    "fif-scene",
    "fif-sim",
];

/// Git pathspecs of the code ([`LINKED_CRATES`] and the rest, less what no case runs), in the
/// order `git diff` takes them.
pub fn pathspecs() -> Vec<String> {
    let mut specs: Vec<String> = [
        "Cargo.lock",
        "Cargo.toml",
        "experiments/Cargo.toml",
        "experiments/build.rs",
        "experiments/src",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    specs.extend(LINKED_CRATES.iter().map(|c| format!("crates/{c}")));
    specs.extend(
        [
            ":(exclude,glob)crates/*/tests/**",
            ":(exclude,glob)crates/*/benches/**",
            ":(exclude,glob)crates/*/examples/**",
            ":(exclude)experiments/src/page",
            ":(exclude)experiments/src/bin/results_page.rs",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    specs
}

/// The code's paths in words, for messages.
pub fn described() -> String {
    format!(
        "Cargo.lock, experiments/src (less page/) and crates/{{{}}} (less tests, benches, examples)",
        LINKED_CRATES.join(",")
    )
}

/// The commit of the working tree, `-dirty` when its code (not a README, a tool script or the
/// results) has uncommitted changes: what a marker and `run.json` record as the code that ran.
pub fn revision() -> String {
    let specs = pathspecs();
    let specs: Vec<&str> = specs.iter().map(String::as_str).collect();
    fif_report::provenance::git_revision_in(std::path::Path::new("."), &specs)
}

/// Whether the working tree's code differs from that of `commit`: `Some(false)` when it is the
/// same, `Some(true)` when it differs, `None` when git cannot tell (see
/// [`fif_report::provenance::code_differs`]).
pub fn differs(commit: &str) -> Option<bool> {
    let specs = pathspecs();
    let specs: Vec<&str> = specs.iter().map(String::as_str).collect();
    fif_report::provenance::code_differs(commit, &specs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;
    use std::path::Path;

    /// The `fif-*` crates a manifest names under `[dependencies]` or `[build-dependencies]`.
    fn fif_deps(manifest: &Path) -> BTreeSet<String> {
        let text = std::fs::read_to_string(manifest).unwrap();
        let doc: toml::Table = toml::from_str(&text).unwrap();
        ["dependencies", "build-dependencies"]
            .iter()
            .filter_map(|s| doc.get(*s).and_then(|t| t.as_table()))
            .flat_map(|t| t.keys())
            .filter(|k| k.starts_with("fif-"))
            .cloned()
            .collect()
    }

    #[test]
    fn the_linked_crates_are_the_experiments_dependency_closure() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let mut todo: Vec<String> = fif_deps(&root.join("experiments/Cargo.toml"))
            .into_iter()
            .collect();
        let mut closure = BTreeSet::new();
        while let Some(c) = todo.pop() {
            if closure.insert(c.clone()) {
                todo.extend(fif_deps(&root.join("crates").join(&c).join("Cargo.toml")));
            }
        }
        let listed: BTreeSet<String> = LINKED_CRATES.iter().map(|s| s.to_string()).collect();
        assert_eq!(closure, listed);
    }

    #[test]
    fn a_change_outside_the_code_is_not_a_change_of_the_code() {
        // In a scratch repository: a commit, then changes to the Python package, a test and the
        // page (not the code), then one to a linked library (the code).
        let dir = crate::testdir::TestDir::new("code-paths");
        let git = |args: &[&str]| {
            let ok = std::process::Command::new("git")
                .arg("-C")
                .arg(dir.path())
                .args(args)
                .output()
                .map(|o| o.status.success())
                .unwrap_or(false);
            assert!(ok, "git {args:?}");
        };
        let write = |rel: &str, text: &str| {
            let p = dir.path().join(rel);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        };
        for f in [
            "README.md",
            "crates/fif-core/src/lib.rs",
            "crates/fif-py/src/lib.rs",
            "crates/fif-core/tests/t.rs",
            "experiments/src/page/mod.rs",
            "Cargo.lock",
        ] {
            write(f, "1");
        }
        git(&["init", "-q"]);
        git(&["-c", "user.name=t", "-c", "user.email=t@t", "add", "."]);
        git(&[
            "-c",
            "user.name=t",
            "-c",
            "user.email=t@t",
            "commit",
            "-qm",
            "a",
        ]);
        let specs = pathspecs();
        let specs: Vec<&str> = specs.iter().map(String::as_str).collect();
        let differs = || fif_report::provenance::code_differs_in(dir.path(), "HEAD", &specs);
        let dirty =
            || fif_report::provenance::git_revision_in(dir.path(), &specs).ends_with("-dirty");
        assert_eq!(differs(), Some(false));
        assert!(!dirty());
        write("crates/fif-py/src/lib.rs", "2");
        write("crates/fif-core/tests/t.rs", "2");
        write("experiments/src/page/mod.rs", "2");
        write("README.md", "2");
        assert_eq!(differs(), Some(false));
        assert!(
            !dirty(),
            "an edit outside the code does not make a run dirty"
        );
        write("crates/fif-core/src/lib.rs", "2");
        assert_eq!(differs(), Some(true));
        assert!(dirty());
    }
}
