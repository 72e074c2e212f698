//! The resume marker of one case: its result, stored so that a later run need not compute it
//! again, and checked so that it is never read when it is not that result.
//!
//! A marker holds the case's id, its key, the experiment's [`Experiment::REVISION`] and the
//! commit of the code that computed it, the seconds it took, and its rows. Its first line is a
//! checksum and the byte count of everything after it: a marker cut short or edited by hand is
//! rejected (and the case rerun), never read as a result.
//!
//! The key ([`case_key`]) is the content hash of exactly what the case reads: the config without
//! the lists that enumerate the cases ([`Experiment::CASE_LISTS`]: each case carries its own
//! entry of them), the case itself, and the contents of its input files. Adding a map to a config
//! therefore runs only the new map's cases. The revision is kept beside the key, not in it, so
//! that a marker of another revision can be told apart from a missing one: it is *stale*, and
//! the runner reruns it (or, when asked, reads it and counts it as stale in `run.json` and on
//! the results page).
//!
//! TOML writes non-finite floats as `nan`, `inf` and `-inf` and reads them back exactly, so a NaN
//! in a row never turns a resumable case into a rerun.
//!
//! [`Experiment::REVISION`]: super::Experiment::REVISION
//! [`Experiment::CASE_LISTS`]: super::Experiment::CASE_LISTS

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::error::io_error;
use super::{HarnessError, Result};
use crate::layout::Layout;

/// The first word of a marker's first line (the version of the marker format).
const MAGIC: &str = "# fif-marker 2";

/// The key of a case: the content hash of the config text it reads and the case's TOML form.
pub fn case_key<C: Serialize>(config_toml: &str, case: &C) -> Result<String> {
    let case =
        toml::to_string(&Wrapped { case }).map_err(|e| HarnessError::Table(e.to_string()))?;
    Ok(fif_core::hash::content_key(&[
        config_toml.as_bytes(),
        case.as_bytes(),
    ]))
}

/// The merged config `config_toml` without the keys `lists` (dotted paths, `planning.variants`),
/// as TOML text: what every case of the experiment reads. A listed key that the config does not
/// have is an error, so that a renamed list cannot silently fall back into (or out of) the key.
pub fn shared_config(config_toml: &str, lists: &[&str]) -> Result<String> {
    let mut table: toml::Table = config_toml
        .parse()
        .map_err(|e| HarnessError::Table(format!("the merged config: {e}")))?;
    for path in lists {
        let mut at = &mut table;
        let mut parts = path.split('.').peekable();
        while let Some(part) = parts.next() {
            let missing = || {
                HarnessError::Experiment(format!(
                    "the case list `{path}` is not a key of the config"
                ))
            };
            if parts.peek().is_none() {
                at.remove(part).ok_or_else(missing)?;
            } else {
                at = at
                    .get_mut(part)
                    .and_then(toml::Value::as_table_mut)
                    .ok_or_else(missing)?;
            }
        }
    }
    toml::to_string(&table).map_err(|e| HarnessError::Table(e.to_string()))
}

/// `config_toml` followed by the content hash of each of `inputs` (`missing` for a file that
/// does not exist), each named by [`Layout::input_name`]: the text a case key is made of when the
/// case reads other stages' outputs. The same inputs under another output root (a shard's
/// `--out`) give the same text.
pub fn with_inputs(config_toml: &str, inputs: &[PathBuf], layout: &Layout) -> String {
    let mut s = config_toml.to_string();
    for p in inputs {
        let h = std::fs::read(p).map_or_else(
            |_| "missing".to_string(),
            |b| fif_core::hash::content_key(&[&b]),
        );
        s.push_str(&format!("\n# input {}: {h}", layout.input_name(p)));
    }
    s
}

#[derive(Serialize)]
struct Wrapped<'a, C> {
    case: &'a C,
}

/// Who computed a marker's rows: the experiment's revision, the commit of the code and the run
/// (one invocation of the runner, shared by its `--workers` processes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stamp {
    /// [`super::Experiment::REVISION`] of the code that computed the rows.
    pub revision: u32,
    /// `git rev-parse HEAD` of that code (`-dirty` with uncommitted changes).
    pub commit: String,
    /// The id of the run that computed them.
    pub run: String,
    /// Compute time of the case (s), so a resumed run still reports the data's cost.
    pub seconds: f64,
}

#[derive(Serialize, Deserialize)]
struct Marker<R> {
    case: String,
    key: String,
    revision: u32,
    commit: String,
    run: String,
    seconds: f64,
    rows: Vec<R>,
}

/// The rows a marker holds and who computed them.
#[derive(Debug, Clone, PartialEq)]
pub struct Stored<R> {
    /// The case's rows.
    pub rows: Vec<R>,
    /// Revision, commit, run and seconds.
    pub stamp: Stamp,
}

/// What the marker of a case says.
#[derive(Debug, Clone, PartialEq)]
pub enum Lookup<R> {
    /// The case's result under its key, computed at the current revision.
    Current(Stored<R>),
    /// The case's result under its key, computed at another revision of the experiment.
    Stale(Stored<R>),
    /// No marker, or a marker of another key (the config, the case or an input changed).
    Missing,
    /// A marker that is not a result: unreadable, cut short, edited, of another case or of an
    /// older marker format. Why.
    Rejected(String),
}

/// A file-name form of a case id: ASCII letters, digits, `.`, `_` and `-` kept, the rest `_`.
pub fn file_stem(case_id: &str) -> String {
    case_id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The marker file of `case_id` in `dir`.
pub fn marker_path(dir: &Path, case_id: &str) -> PathBuf {
    dir.join(format!("{}.toml", file_stem(case_id)))
}

/// The first line of a marker whose body is `body`.
fn header(body: &str) -> String {
    format!(
        "{MAGIC} fnv1a={} bytes={}\n",
        fif_core::hash::content_key(&[body.as_bytes()]),
        body.len()
    )
}

/// The body of a marker's `text` when its first line matches it; why not otherwise.
fn verified(text: &str) -> std::result::Result<&str, String> {
    let (first, body) = text.split_once('\n').ok_or("no header line (cut short?)")?;
    if !first.starts_with(MAGIC) {
        return Err("no checksum line (an older marker format, or not a marker)".into());
    }
    if format!("{first}\n") != header(body) {
        return Err(format!(
            "the checksum line does not match its {} bytes (cut short or edited)",
            body.len()
        ));
    }
    Ok(body)
}

/// What the marker of `case_id` in `dir` says for `key` at `revision`.
pub fn load<R: DeserializeOwned>(dir: &Path, case_id: &str, key: &str, revision: u32) -> Lookup<R> {
    let path = marker_path(dir, case_id);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Lookup::Missing,
        Err(e) => return Lookup::Rejected(format!("{}: {e}", path.display())),
    };
    let reject = |why: String| Lookup::Rejected(format!("{}: {why}", path.display()));
    let body = match verified(&text) {
        Ok(b) => b,
        Err(why) => return reject(why),
    };
    let m: Marker<R> = match toml::from_str(body) {
        Ok(m) => m,
        Err(e) => return reject(e.to_string()),
    };
    if m.case != case_id {
        return reject(format!("holds case '{}', not '{case_id}'", m.case));
    }
    if m.key != key {
        return Lookup::Missing;
    }
    let stored = Stored {
        rows: m.rows,
        stamp: Stamp {
            revision: m.revision,
            commit: m.commit,
            run: m.run,
            seconds: m.seconds,
        },
    };
    if stored.stamp.revision == revision {
        Lookup::Current(stored)
    } else {
        Lookup::Stale(stored)
    }
}

/// Stores `rows` of `case_id` under `key`, stamped with `stamp`, atomically.
pub fn store<R: Serialize + Clone>(
    dir: &Path,
    case_id: &str,
    key: &str,
    stamp: &Stamp,
    rows: &[R],
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let path = marker_path(dir, case_id);
    let body = toml::to_string(&Marker {
        case: case_id.to_string(),
        key: key.to_string(),
        revision: stamp.revision,
        commit: stamp.commit.clone(),
        run: stamp.run.clone(),
        seconds: stamp.seconds,
        rows: rows.to_vec(),
    })
    .map_err(|e| HarnessError::Table(format!("{}: {e}", path.display())))?;
    let text = header(&body) + &body;
    fif_core::io::write_atomic_own(&path, text.as_bytes()).map_err(|e| io_error(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_input_file_changes_the_key_and_an_unchanged_one_does_not() {
        let dir = crate::testdir::TestDir::new("resume-inputs");
        let layout = Layout::under(dir.path());
        let f = dir.path().join("landmarks.csv");
        let key = || {
            case_key(
                &with_inputs("a = 1", std::slice::from_ref(&f), &layout),
                &"c",
            )
            .unwrap()
        };
        let missing = key();
        std::fs::write(&f, "x,y,z\n1,2,3\n").unwrap();
        let first = key();
        assert_ne!(missing, first);
        assert_eq!(first, key());
        std::fs::write(&f, "x,y,z\n1,2,4\n").unwrap();
        assert_ne!(first, key());
        assert_eq!(with_inputs("a = 1", &[], &layout), "a = 1");
    }

    #[test]
    fn the_same_input_under_another_output_root_gives_the_same_key() {
        // A shard under its own root reads the same landmark set as the whole run: one key.
        let dir = crate::testdir::TestDir::new("resume-roots");
        let key = |root: &Path, other: &str| {
            let layout = Layout::under(root);
            let f = layout.results_root().join("warehouse").join("r2-a20.csv");
            std::fs::create_dir_all(f.parent().unwrap()).unwrap();
            std::fs::write(&f, other).unwrap();
            let model = layout.cache("warehouse-map").join("model.json");
            std::fs::create_dir_all(model.parent().unwrap()).unwrap();
            std::fs::write(&model, "{}").unwrap();
            case_key(&with_inputs("a = 1", &[f, model], &layout), &"c").unwrap()
        };
        let whole = key(&dir.path().join("whole"), "x\n1\n");
        assert_eq!(whole, key(&dir.path().join("shard-1"), "x\n1\n"));
        // ... and a different content under it another.
        assert_ne!(whole, key(&dir.path().join("shard-2"), "x\n2\n"));
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Row {
        map: String,
        value: f64,
    }

    fn stamp(revision: u32) -> Stamp {
        Stamp {
            revision,
            commit: "abc".into(),
            run: "r1".into(),
            seconds: 1.5,
        }
    }

    fn rows() -> Vec<Row> {
        [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.1 + 0.2,
            540.732168485491,
        ]
        .iter()
        .enumerate()
        .map(|(k, &value)| Row {
            map: format!("m{k}"),
            value,
        })
        .collect()
    }

    #[test]
    fn non_finite_floats_round_trip_through_a_marker() {
        let dir = crate::testdir::TestDir::new("resume-nan");
        let rows = rows();
        store(dir.path(), "G-I-70", "k1", &stamp(3), &rows).unwrap();
        let Lookup::Current(back) = load::<Row>(dir.path(), "G-I-70", "k1", 3) else {
            panic!("the marker was not read back");
        };
        assert_eq!(back.stamp, stamp(3));
        assert!(back.rows[0].value.is_nan());
        assert_eq!(back.rows[1..], rows[1..]);
        assert_eq!(load::<Row>(dir.path(), "G-I-70", "k2", 3), Lookup::Missing);
        assert_eq!(load::<Row>(dir.path(), "G-I-30", "k1", 3), Lookup::Missing);
    }

    #[test]
    fn a_marker_of_another_revision_is_stale_not_current() {
        let dir = crate::testdir::TestDir::new("resume-stale");
        store(dir.path(), "c", "k", &stamp(1), &rows()).unwrap();
        match load::<Row>(dir.path(), "c", "k", 2) {
            Lookup::Stale(s) => assert_eq!(s.stamp.revision, 1),
            other => panic!("expected stale, got {other:?}"),
        }
    }

    /// A marker cut anywhere, or with one byte changed, or renamed to another case's file, or
    /// of the older format without a checksum, is rejected: never read as a result.
    #[test]
    fn a_cut_edited_moved_or_unchecked_marker_is_rejected() {
        let dir = crate::testdir::TestDir::new("resume-integrity");
        store(dir.path(), "c", "k", &stamp(1), &rows()).unwrap();
        let path = marker_path(dir.path(), "c");
        let good = std::fs::read_to_string(&path).unwrap();
        let rejected = |text: &str| {
            std::fs::write(&path, text).unwrap();
            matches!(load::<Row>(dir.path(), "c", "k", 1), Lookup::Rejected(_))
        };
        for cut in [
            good.len() / 2,
            good.len() - 1,
            good.find('\n').unwrap() + 1,
            3,
        ] {
            assert!(
                rejected(&good[..cut]),
                "a marker cut at byte {cut} was read"
            );
        }
        let edited = good.replacen("540.732168485491", "540.73216848549", 1);
        assert_ne!(edited, good);
        assert!(rejected(&edited), "an edited value was read");
        let body = good.split_once('\n').unwrap().1;
        assert!(
            rejected(body),
            "a marker without its checksum line was read"
        );
        std::fs::write(&path, &good).unwrap();
        assert!(matches!(
            load::<Row>(dir.path(), "c", "k", 1),
            Lookup::Current(_)
        ));
        std::fs::copy(&path, marker_path(dir.path(), "d")).unwrap();
        match load::<Row>(dir.path(), "d", "k", 1) {
            Lookup::Rejected(why) => assert!(why.contains("holds case 'c'"), "{why}"),
            other => panic!("a marker of case c was read as case d's: {other:?}"),
        }
    }

    /// The harness names markers itself: a symlink planted at a marker's name is replaced by
    /// the marker, and the file it pointed to is left alone.
    #[cfg(unix)]
    #[test]
    fn a_symlink_planted_at_a_marker_is_replaced_not_written_through() {
        let dir = crate::testdir::TestDir::new("resume-symlink");
        let outside = dir.path().join("outside.txt");
        std::fs::write(&outside, "precious").unwrap();
        let state = dir.path().join("state");
        std::fs::create_dir_all(&state).unwrap();
        std::os::unix::fs::symlink(&outside, marker_path(&state, "c")).unwrap();
        store(&state, "c", "k", &stamp(1), &rows()).unwrap();
        assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
        assert!(matches!(
            load::<Row>(&state, "c", "k", 1),
            Lookup::Current(_)
        ));
    }

    #[test]
    fn the_key_changes_with_the_config_and_the_case() {
        let k = case_key("poses = 1\n", &"G-I-70").unwrap();
        assert_eq!(k, case_key("poses = 1\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 2\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 1\n", &"G-I-30").unwrap());
        assert_eq!(file_stem("No Info/x:1"), "No_Info_x_1");
    }

    #[test]
    fn the_shared_config_leaves_out_exactly_the_case_lists() {
        let cfg = "poses = 1\nmaps = [\"a\", \"b\"]\n[planning]\nvariants = [\"x\"]\nstates = 3\n";
        let shared = shared_config(cfg, &["maps", "planning.variants"]).unwrap();
        let t: toml::Table = shared.parse().unwrap();
        assert!(t.get("maps").is_none() && t["poses"].as_integer() == Some(1));
        assert!(t["planning"].get("variants").is_none());
        assert_eq!(t["planning"]["states"].as_integer(), Some(3));
        let other = cfg.replace("[\"a\", \"b\"]", "[\"a\", \"b\", \"c\"]");
        assert_eq!(
            shared,
            shared_config(&other, &["maps", "planning.variants"]).unwrap()
        );
        for bad in ["map", "planning.variant", "poses.x"] {
            let e = shared_config(cfg, &[bad]).unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
    }
}
