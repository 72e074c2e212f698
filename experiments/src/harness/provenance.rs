//! `run.json`: the record of one whole run of an experiment, written by the runner beside the
//! tables and read by the results page through the same type (a renamed field is a compile
//! error on both sides, never a silently empty line).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::io_error;
use super::{HarnessError, Result};

/// What a run records. Fields added after the first harness runs are optional on reading, so
/// that the committed records of earlier runs still read (and say less).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The experiment.
    pub experiment: String,
    /// The merged config (serialised config type).
    pub config: serde_json::Value,
    /// The commit of the code that made the tables (`-dirty` with uncommitted changes to the
    /// code, [`super::code`]).
    pub git_revision: String,
    /// CPU model, logical CPU count and OS.
    pub machine: String,
    /// Unix time at the start.
    pub started_unix: u64,
    /// Wall time of this invocation (s).
    pub duration_s: f64,
    /// A quick (CI) run?
    pub quick: bool,
    /// The config file.
    #[serde(default)]
    pub config_file: String,
    /// The quick overlay laid over it, if any.
    #[serde(default)]
    pub quick_overlay: Option<String>,
    /// The experiment's revision when the tables were made.
    #[serde(default)]
    pub revision: Option<u32>,
    /// Cases of the config.
    #[serde(default)]
    pub cases: usize,
    /// Cases computed by this run (in this process or its workers).
    #[serde(default)]
    pub cases_computed: usize,
    /// Cases read from markers of earlier runs at the current revision.
    #[serde(default)]
    pub cases_resumed: usize,
    /// Cases read from markers of another revision (`--keep-stale`).
    #[serde(default)]
    pub cases_stale: usize,
    /// Cases taken over from a run of another config by the `--adopt-config` of earlier
    /// versions (only in records made before it was removed).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub cases_adopted: usize,
    /// Every commit that computed a row, with its number of cases.
    #[serde(default)]
    pub commits: BTreeMap<String, usize>,
    /// The output roots whose markers were merged (`--merge`).
    #[serde(default)]
    pub merged_from: Vec<String>,
    /// The compute time of the data (s): the sum over cases as measured when each ran.
    #[serde(default)]
    pub compute_s: Option<f64>,
    /// The manifest: every file this run wrote into its results folder, with the content hash
    /// of what it wrote. `run.json` is written last, so a results folder whose files do not
    /// match its manifest holds parts of different runs (an interrupted or interleaved one).
    #[serde(default)]
    pub files: BTreeMap<String, String>,
}

/// The content hash of each of `names` in `dir`, as the manifest records it.
pub fn manifest(dir: &Path, names: &[String]) -> Result<BTreeMap<String, String>> {
    names
        .iter()
        .map(|n| {
            let p = dir.join(n);
            let bytes = std::fs::read(&p).map_err(|e| io_error(&p, e))?;
            Ok((n.clone(), fif_core::hash::content_key(&[&bytes])))
        })
        .collect()
}

/// Checks the results folder `dir` against its `run.json`'s manifest: an error names the first
/// file whose contents are not the ones its run wrote (none for a folder without a manifest).
pub fn verify(dir: &Path) -> std::result::Result<(), String> {
    let Some(record) = RunRecord::read(&dir.join(crate::layout::RUN_JSON)) else {
        return Ok(());
    };
    let stored = manifest(dir, &record.files.keys().cloned().collect::<Vec<_>>());
    let stored = stored.map_err(|e| format!("{e} (listed in {}'s run.json)", dir.display()))?;
    match stored.iter().find(|(n, h)| record.files.get(*n) != Some(h)) {
        Some((n, _)) => Err(format!(
            "{}: not the file its run.json records (the results of an interrupted or interleaved \
             run): rerun {}",
            dir.join(n).display(),
            record.experiment
        )),
        None => Ok(()),
    }
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl RunRecord {
    /// A record of `experiment` with `config`, started now on this machine at this commit (read
    /// now: a commit made while the cases run must not be recorded as the code that ran them).
    pub fn start<C: Serialize>(experiment: &str, config: &C, quick: bool) -> Self {
        Self {
            experiment: experiment.into(),
            config: serde_json::to_value(config).unwrap_or(serde_json::Value::Null),
            git_revision: super::code::revision(),
            machine: fif_report::provenance::machine(),
            started_unix: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            duration_s: 0.0,
            quick,
            config_file: String::new(),
            quick_overlay: None,
            revision: None,
            cases: 0,
            cases_computed: 0,
            cases_resumed: 0,
            cases_stale: 0,
            cases_adopted: 0,
            commits: BTreeMap::new(),
            merged_from: Vec::new(),
            compute_s: None,
            files: BTreeMap::new(),
        }
    }

    /// Writes the record to `path` atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let text =
            serde_json::to_string_pretty(self).map_err(|e| HarnessError::Table(e.to_string()))?;
        fif_core::io::write_atomic_own(path, text.as_bytes()).map_err(|e| io_error(path, e))
    }

    /// The record at `path`; None when there is none or it does not read as one.
    pub fn read(path: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(path).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Cases whose rows were read from markers (resumed or stale).
    pub fn cases_read(&self) -> usize {
        self.cases_resumed + self.cases_stale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_round_trips_and_an_older_one_reads_with_what_it_has() {
        let dir = crate::testdir::TestDir::new("run-record");
        let mut r = RunRecord::start("toy", &serde_json::json!({"maps": ["a"]}), true);
        r.revision = Some(3);
        r.cases = 2;
        r.cases_computed = 1;
        r.cases_resumed = 1;
        r.commits.insert("abc".into(), 2);
        let p = dir.path().join("run.json");
        r.write(&p).unwrap();
        assert_eq!(RunRecord::read(&p), Some(r));
        // A record of an earlier harness (no revision, counts or commits) still reads.
        std::fs::write(
            &p,
            r#"{"experiment": "rrt", "config": {}, "seed": 0, "git_revision": "b2ea113",
                "machine": "m", "started_unix": 1, "duration_s": 2.0, "quick": false,
                "cases": 540, "cases_resumed": 432, "cases_adopted": 432}"#,
        )
        .unwrap();
        let old = RunRecord::read(&p).unwrap();
        assert_eq!(
            (old.revision, old.cases_adopted, old.cases_read()),
            (None, 432, 432)
        );
        assert!(
            verify(dir.path()).is_ok(),
            "a record without a manifest checks nothing"
        );
    }

    /// Issue 29, cause 9: a failed run left its new summary beside the old run.json. The
    /// manifest written last tells them apart.
    #[test]
    fn a_file_that_is_not_the_one_its_run_wrote_is_named() {
        let dir = crate::testdir::TestDir::new("run-manifest");
        std::fs::write(dir.path().join("summary.csv"), "a\n1\n").unwrap();
        let mut r = RunRecord::start("toy", &serde_json::json!({}), false);
        r.files = manifest(dir.path(), &["summary.csv".into()]).unwrap();
        r.write(&dir.path().join("run.json")).unwrap();
        assert!(verify(dir.path()).is_ok());
        std::fs::write(dir.path().join("summary.csv"), "a\n2\n").unwrap();
        let e = verify(dir.path()).unwrap_err();
        assert!(e.contains("summary.csv") && e.contains("rerun toy"), "{e}");
        std::fs::remove_file(dir.path().join("summary.csv")).unwrap();
        assert!(verify(dir.path()).unwrap_err().contains("summary.csv"));
    }
}
