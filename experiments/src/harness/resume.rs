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
    rows: Vec<R>,
}

/// The rows a marker holds and the seconds they took.
#[derive(Debug, Clone, PartialEq)]
pub struct Stored<R> {
    /// The case's rows.
    pub rows: Vec<R>,
    /// Compute time of the case (s).
    pub seconds: f64,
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
    })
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
    fn the_key_changes_with_the_config_and_the_case() {
        let k = case_key("poses = 1\n", &"G-I-70").unwrap();
        assert_eq!(k, case_key("poses = 1\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 2\n", &"G-I-70").unwrap());
        assert_ne!(k, case_key("poses = 1\n", &"G-I-30").unwrap());
        assert_eq!(file_stem("No Info/x:1"), "No_Info_x_1");
    }
}
