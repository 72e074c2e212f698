//! Test temp folders: one per test, named after it and the process, removed when the guard is
//! dropped, so also when the test fails (the guard drops while the panic unwinds).

use std::path::{Path, PathBuf};

/// A fresh, empty folder under the system temp dir, removed on drop.
pub struct TestDir(PathBuf);

impl TestDir {
    /// Creates `fif-experiments-<name>-<pid>` (emptied first if a crashed run left it).
    pub fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("fif-experiments-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("the temp dir is writable");
        Self(p)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
