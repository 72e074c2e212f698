//! Test support for the README's quotes of generated results: a leaf module, so that any
//! experiment's tests and the page's can use it without an import running back up.

use std::path::Path;

/// Test support: asserts that the repository README quotes every line of `lines` (runs of
/// whitespace collapsed, so a line may wrap differently there).
pub(crate) fn assert_readme_quotes<S: AsRef<str>>(lines: &[S]) {
    let flat = |text: &str| text.split_whitespace().collect::<Vec<_>>().join(" ");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let readme = flat(&std::fs::read_to_string(root.join("README.md")).expect("README"));
    for l in lines {
        assert!(
            readme.contains(&flat(l.as_ref())),
            "README.md lacks (or contradicts):\n{}",
            l.as_ref()
        );
    }
}
