//! Configs: one TOML file is the single source of an experiment's parameters (the config types
//! have no Rust defaults), and `--quick` lays `<stem>.quick.toml`, the file next to it, over it.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use super::{HarnessError, Result};

/// A loaded config: the typed value and the merged TOML it came from (hashed into the resume
/// markers and recorded in `run.json`).
#[derive(Debug, Clone)]
pub struct Loaded<C> {
    /// The typed config.
    pub config: C,
    /// The merged TOML text (base, then the quick overlay when asked for).
    pub toml: String,
    /// The overlay file that was applied, if any.
    pub overlay: Option<PathBuf>,
}

/// The quick overlay next to `config`: `accuracy.toml` -> `accuracy.quick.toml`.
pub fn overlay_path(config: &Path) -> PathBuf {
    config.with_extension("quick.toml")
}

fn read_table(path: &Path) -> Result<toml::Table> {
    let err = |why: String| HarnessError::Config {
        path: path.display().to_string(),
        why,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    text.parse::<toml::Table>().map_err(|e| err(e.to_string()))
}

/// Lays `overlay` over `base`: tables merge key by key, every other value replaces the base's.
/// A key the base does not have is an error (a typo in the overlay would otherwise be ignored).
pub fn merge(
    base: &mut toml::Table,
    overlay: toml::Table,
    at: &str,
) -> std::result::Result<(), String> {
    for (key, value) in overlay {
        let name = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        match (base.get_mut(&key), value) {
            (None, _) => return Err(format!("overlay key `{name}` is not in the base config")),
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o, &name)?,
            (Some(slot), v) => *slot = v,
        }
    }
    Ok(())
}

/// The overlay of one `--set KEY=VALUE`: `KEY` a dotted path of the config (`rrt.time_budget_s`,
/// `worlds.conditions`), `VALUE` a TOML value (`15.0`, `["paper-like"]`, `"tracks"`).
pub fn set_overlay(set: &str) -> std::result::Result<toml::Table, String> {
    let (key, value) = set
        .split_once('=')
        .ok_or_else(|| format!("--set {set}: expected KEY=VALUE"))?;
    let parsed: toml::Table = format!("v = {}", value.trim())
        .parse()
        .map_err(|e| format!("--set {set}: the value is not TOML: {e}"))?;
    if parsed.len() != 1 {
        return Err(format!(
            "--set {set}: the value holds more than one assignment (one key per --set; a \
             value may span lines only inside brackets)"
        ));
    }
    let mut v = parsed
        .get("v")
        .cloned()
        .ok_or_else(|| format!("--set {set}: no value"))?;
    for part in key.trim().split('.').rev() {
        if part.is_empty() {
            return Err(format!("--set {set}: empty key part"));
        }
        let mut t = toml::Table::new();
        t.insert(part.to_string(), v);
        v = toml::Value::Table(t);
    }
    match v {
        toml::Value::Table(t) => Ok(t),
        _ => Err(format!("--set {set}: no key")),
    }
}

/// A path a config names (another experiment's config): as given when it exists or is absolute
/// (relative to the current folder), else under the source tree this binary was built from (as
/// [`default_path`] finds experiment configs).
pub fn resolve(p: &Path) -> PathBuf {
    if p.exists() || p.is_absolute() {
        return p.to_path_buf();
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(p)
}

/// The config file of `experiment`: `experiments/config/<experiment>.toml` under the current
/// folder, else the one of the source tree this binary was built from.
pub fn default_path(experiment: &str) -> PathBuf {
    let here = PathBuf::from(format!("experiments/config/{experiment}.toml"));
    if here.exists() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("config")
        .join(format!("{experiment}.toml"))
}

/// Reads `path` (and, when `quick`, its overlay, which must exist) into `C`, then lays each
/// `--set` of `sets` over it (recorded in the merged text, so in the resume keys and run.json).
pub fn load<C: DeserializeOwned>(path: &Path, quick: bool, sets: &[String]) -> Result<Loaded<C>> {
    let mut table = read_table(path)?;
    let overlay = if quick {
        let o = overlay_path(path);
        let over = read_table(&o)?;
        merge(&mut table, over, "").map_err(|why| HarnessError::Config {
            path: o.display().to_string(),
            why,
        })?;
        Some(o)
    } else {
        None
    };
    let files = table.clone();
    for set in sets {
        let over = set_overlay(set).map_err(HarnessError::Usage)?;
        merge(&mut table, over, "")
            .map_err(|why| HarnessError::Usage(format!("--set {set}: {why}")))?;
    }
    let text = |t: &toml::Table| {
        toml::to_string(t).map_err(|e| HarnessError::Config {
            path: path.display().to_string(),
            why: e.to_string(),
        })
    };
    let toml = text(&table)?;
    let config = toml::from_str(&toml).map_err(|e| {
        // The files alone read: the fault is in the --set values, not in the files.
        if !sets.is_empty() && toml::from_str::<C>(&text(&files).unwrap_or_default()).is_ok() {
            HarnessError::Usage(format!("--set {}: {}", sets.join(" --set "), e.message()))
        } else {
            HarnessError::Config {
                path: overlay.as_deref().unwrap_or(path).display().to_string(),
                why: e.to_string(),
            }
        }
    })?;
    Ok(Loaded {
        config,
        toml,
        overlay,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_overlay_replaces_values_merges_tables_and_refuses_new_keys() {
        let mut base: toml::Table = "poses = 200\nmaps = ['a', 'b']\n[grid]\nn = 3\nstep = 0.5\n"
            .parse()
            .unwrap();
        let over: toml::Table = "poses = 50\n[grid]\nn = 1\n".parse().unwrap();
        merge(&mut base, over, "").unwrap();
        assert_eq!(base["poses"].as_integer(), Some(50));
        assert_eq!(base["grid"]["n"].as_integer(), Some(1));
        assert_eq!(base["grid"]["step"].as_float(), Some(0.5));
        assert_eq!(base["maps"].as_array().map(|a| a.len()), Some(2));
        let typo: toml::Table = "[grid]\nnn = 1\n".parse().unwrap();
        let e = merge(&mut base, typo, "").unwrap_err();
        assert!(e.contains("grid.nn"), "{e}");
    }

    #[test]
    fn a_set_overrides_one_key_and_refuses_unknown_ones() {
        let mut base: toml::Table = "maps = ['a', 'b']\n[rrt]\nbudget = 15.0\n".parse().unwrap();
        merge(&mut base, set_overlay("rrt.budget=3.5").unwrap(), "").unwrap();
        merge(&mut base, set_overlay("maps = [\"No Info\"]").unwrap(), "").unwrap();
        assert_eq!(base["rrt"]["budget"].as_float(), Some(3.5));
        assert_eq!(base["maps"][0].as_str(), Some("No Info"));
        let e = merge(&mut base, set_overlay("rrt.budgett=1").unwrap(), "").unwrap_err();
        assert!(e.contains("rrt.budgett"), "{e}");
        assert!(set_overlay("maps").is_err() && set_overlay("maps=[").is_err());
    }

    /// Issue 29, cause 11: a `--set` holding two assignments kept the first silently, and a
    /// `--set` of the wrong type was blamed on the config file.
    #[test]
    fn a_set_with_two_assignments_is_refused_and_a_mistyped_set_is_blamed_on_the_set() {
        let e = set_overlay("poses = 5\nmaps = [\"a\"]").unwrap_err();
        assert!(e.contains("more than one assignment"), "{e}");
        let spans = set_overlay("maps = [\n\"a\",\n\"b\"]").unwrap();
        assert_eq!(spans["maps"].as_array().map(Vec::len), Some(2));
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct C {
            poses: u64,
            name: String,
        }
        let dir = crate::testdir::TestDir::new("config-set");
        let path = dir.path().join("c.toml");
        std::fs::write(&path, "poses = 5\nname = \"n\"\n").unwrap();
        let e = load::<C>(&path, false, &["poses=\"many\"".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--set poses=\"many\"") && !e.contains("c.toml"),
            "{e}"
        );
        std::fs::write(&path, "poses = 5\nname = 3\n").unwrap();
        let e = load::<C>(&path, false, &["poses=4".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("c.toml"),
            "a fault of the file is the file's: {e}"
        );
    }

    #[test]
    fn the_overlay_sits_next_to_the_config() {
        assert_eq!(
            overlay_path(Path::new("experiments/config/accuracy.toml")),
            Path::new("experiments/config/accuracy.quick.toml")
        );
    }
}
