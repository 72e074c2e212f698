//! The resume marker of one case: a TOML file holding the key of the case (a hash of the merged
//! config and the case itself) and the rows it produced. A case whose marker has the same key is
//! not run again; its rows are read back. TOML writes non-finite floats as `nan`, `inf` and
//! `-inf` and reads them back exactly, so a NaN in a row never turns a resumable case into a rerun
//! (the one handling of non-finite floats in resume files).

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::error::io_error;
use super::{HarnessError, Result};

/// The key of a case: the content hash of the merged config text and the case's TOML form.
pub fn case_key<C: Serialize>(config_toml: &str, case: &C) -> Result<String> {
    let case =
        toml::to_string(&Wrapped { case }).map_err(|e| HarnessError::Table(e.to_string()))?;
    Ok(fif_core::hash::content_key(&[
        config_toml.as_bytes(),
        case.as_bytes(),
    ]))
}

/// `config_toml` followed by the content hash of each of `inputs` (`missing` for a file that
/// does not exist): the text a case key is made of when the case reads other stages' outputs.
pub fn with_inputs(config_toml: &str, inputs: &[PathBuf]) -> String {
    let mut s = config_toml.to_string();
    for p in inputs {
        let h = std::fs::read(p).map_or_else(
            |_| "missing".to_string(),
            |b| fif_core::hash::content_key(&[&b]),
        );
        s.push_str(&format!("\n# input {}: {h}", p.display()));
    }
    s
}

#[derive(Serialize)]
struct Wrapped<'a, C> {
    case: &'a C,
}

#[derive(Serialize, Deserialize)]
struct Marker<R> {
    key: String,
    /// Seconds the case took to compute (so a resumed run still reports the data's cost).
    seconds: f64,
    /// Where a marker taken over from another config came from ([`adopt`]); None when the
    /// case was computed under this key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    adopted: Option<String>,
    rows: Vec<R>,
}

/// The rows a marker holds and the seconds they took.
#[derive(Debug, Clone, PartialEq)]
pub struct Stored<R> {
    /// The case's rows.
    pub rows: Vec<R>,
    /// Compute time of the case (s).
    pub seconds: f64,
    /// Set when the marker was adopted from another config ([`adopt`]): which.
    pub adopted: Option<String>,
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

/// The rows stored for `case_id` when its marker has `key`; None when there is no marker, it is
/// unreadable or its key differs (the case must run).
pub fn load<R: DeserializeOwned>(dir: &Path, case_id: &str, key: &str) -> Option<Stored<R>> {
    let text = std::fs::read_to_string(marker_path(dir, case_id)).ok()?;
    let m: Marker<R> = toml::from_str(&text).ok()?;
    (m.key == key).then_some(Stored {
        rows: m.rows,
        seconds: m.seconds,
        adopted: m.adopted,
    })
}

/// What [`adopt`] did with one case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Adoption {
    /// A marker under the current key exists: nothing to do.
    Current,
    /// The marker under the old key now holds the current key (its rows and seconds kept).
    Adopted,
    /// No marker under either key: the case will run.
    Missing,
}

/// Takes the marker of `case_id` stored under `old_key` (a run of another config) as the
/// result of the current config's `new_key`, recording `note` (which config it came from).
///
/// For a config change that the caller knows does not touch this case (which conditions run
/// in the same invocation, a stride of another planner): the harness cannot tell, so this runs
/// only on request (`--adopt-config`), and the marker and `run.json` say it happened.
pub fn adopt(
    dir: &Path,
    case_id: &str,
    old_key: &str,
    new_key: &str,
    note: &str,
) -> Result<Adoption> {
    let path = marker_path(dir, case_id);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Adoption::Missing);
    };
    let Ok(mut m) = toml::from_str::<Marker<toml::Value>>(&text) else {
        return Ok(Adoption::Missing);
    };
    if m.key == new_key {
        return Ok(Adoption::Current);
    }
    if m.key != old_key {
        return Ok(Adoption::Missing);
    }
    m.key = new_key.to_string();
    m.adopted = Some(note.to_string());
    let text =
        toml::to_string(&m).map_err(|e| HarnessError::Table(format!("{}: {e}", path.display())))?;
    fif_core::io::write_atomic(&path, text.as_bytes()).map_err(|e| io_error(&path, e))?;
    Ok(Adoption::Adopted)
}

/// Stores `rows` (computed in `seconds`) under `key` for `case_id`, atomically.
pub fn store<R: Serialize + Clone>(
    dir: &Path,
    case_id: &str,
    key: &str,
    seconds: f64,
    rows: &[R],
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, e))?;
    let path = marker_path(dir, case_id);
    let text = toml::to_string(&Marker {
        key: key.to_string(),
        seconds,
        adopted: None,
        rows: rows.to_vec(),
    })
    .map_err(|e| HarnessError::Table(format!("{}: {e}", path.display())))?;
    fif_core::io::write_atomic(&path, text.as_bytes()).map_err(|e| io_error(&path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_input_file_changes_the_key_and_an_unchanged_one_does_not() {
        let dir = crate::testdir::TestDir::new("resume-inputs");
        let f = dir.path().join("landmarks.csv");
        let key = || case_key(&with_inputs("a = 1", std::slice::from_ref(&f)), &"c").unwrap();
        let missing = key();
        std::fs::write(&f, "x,y,z\n1,2,3\n").unwrap();
        let first = key();
        assert_ne!(missing, first);
        assert_eq!(first, key());
        std::fs::write(&f, "x,y,z\n1,2,4\n").unwrap();
        assert_ne!(first, key());
        assert_eq!(with_inputs("a = 1", &[]), "a = 1");
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Row {
        map: String,
        value: f64,
    }

    #[test]
    fn non_finite_floats_round_trip_through_a_marker() {
        let dir = crate::testdir::TestDir::new("resume-nan");
        let rows = vec![
            Row {
                map: "a".into(),
                value: f64::NAN,
            },
            Row {
                map: "b".into(),
                value: f64::INFINITY,
            },
            Row {
                map: "c".into(),
                value: f64::NEG_INFINITY,
            },
            Row {
                map: "d".into(),
                value: 0.1 + 0.2,
            },
        ];
        store(dir.path(), "G-I-70", "k1", 1.5, &rows).unwrap();
        let back: Stored<Row> = load(dir.path(), "G-I-70", "k1").unwrap();
        assert_eq!(back.seconds, 1.5);
        let back = back.rows;
        assert!(back[0].value.is_nan());
        assert_eq!(back[1..], rows[1..]);
        assert!(load::<Row>(dir.path(), "G-I-70", "k2").is_none());
        assert!(load::<Row>(dir.path(), "G-I-30", "k1").is_none());
    }

    #[test]
    fn an_adopted_marker_keeps_its_rows_under_the_new_key_and_says_so() {
        let dir = crate::testdir::TestDir::new("resume-adopt");
        let rows = vec![Row {
            map: "a".into(),
            value: f64::NAN,
        }];
        store(dir.path(), "c", "old", 2.5, &rows).unwrap();
        assert_eq!(
            adopt(dir.path(), "c", "other", "new", "n").unwrap(),
            Adoption::Missing
        );
        assert!(load::<Row>(dir.path(), "c", "new").is_none());
        assert_eq!(
            adopt(dir.path(), "c", "old", "new", "from x.toml").unwrap(),
            Adoption::Adopted
        );
        let back: Stored<Row> = load(dir.path(), "c", "new").unwrap();
        assert_eq!(
            (back.seconds, back.adopted.as_deref()),
            (2.5, Some("from x.toml"))
        );
        assert!(back.rows[0].value.is_nan() && back.rows[0].map == "a");
        assert!(load::<Row>(dir.path(), "c", "old").is_none());
        assert_eq!(
            adopt(dir.path(), "c", "old", "new", "again").unwrap(),
            Adoption::Current
        );
        assert_eq!(
            adopt(dir.path(), "d", "old", "new", "n").unwrap(),
            Adoption::Missing
        );
        store(dir.path(), "c", "new", 1.0, &rows).unwrap();
        assert!(
            load::<Row>(dir.path(), "c", "new")
                .unwrap()
                .adopted
                .is_none()
        );
    }

    #[test]
    fn the_key_changes_with_the_config_and_the_case() {
        let k = case_key("poses = 1\n", &"G-I-70").unwrap();
        assert_eq!(k, case_key("poses = 1\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 2\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 1\n", &"G-I-30").unwrap());
        assert_eq!(file_stem("No Info/x:1"), "No_Info_x_1");
    }
}
