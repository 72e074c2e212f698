//! Finding the venv and embedding the interpreter with the bridge module loaded.
//!
//! The venv is `$FIF_VENV` when set, else the first `.venv` in the current folder or one of its
//! parents, else the workspace's `.venv` (where `just setup` makes it). Its `site-packages` is
//! added with `site.addsitedir` (an embedded interpreter does not activate venvs by itself).

use std::ffi::CString;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyModule;

use crate::error::{ColmapError, Result};

/// The bridge module's source, embedded in the binary.
const BRIDGE_SOURCE: &str = include_str!("../python/fif_colmap_bridge.py");

/// A located venv.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PythonEnv {
    /// The venv folder.
    pub venv: PathBuf,
    /// Its `lib/python3.X/site-packages`.
    pub site_packages: PathBuf,
    /// `version` from its `pyvenv.cfg` (e.g. `3.11.7`), when present.
    pub version: Option<String>,
}

fn site_packages(venv: &Path) -> Option<PathBuf> {
    let lib = venv.join("lib");
    let mut found: Vec<PathBuf> = std::fs::read_dir(&lib)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("python3"))
        })
        .map(|p| p.join("site-packages"))
        .filter(|p| p.is_dir())
        .collect();
    found.sort();
    found.pop()
}

fn venv_version(venv: &Path) -> Option<String> {
    let text = std::fs::read_to_string(venv.join("pyvenv.cfg")).ok()?;
    text.lines().find_map(|l| {
        let (k, v) = l.split_once('=')?;
        (k.trim() == "version" || k.trim() == "version_info").then(|| v.trim().to_string())
    })
}

impl PythonEnv {
    /// The venv at `venv`, or [`ColmapError::NoVenv`] when it has no `site-packages`.
    pub fn at(venv: &Path) -> Result<Self> {
        match site_packages(venv) {
            Some(sp) => Ok(Self {
                venv: venv.to_path_buf(),
                site_packages: sp,
                version: venv_version(venv),
            }),
            None => Err(ColmapError::NoVenv {
                searched: venv.display().to_string(),
            }),
        }
    }

    /// Locates the venv (see the module docs); the error lists every place looked at.
    pub fn locate() -> Result<Self> {
        let mut candidates: Vec<PathBuf> = Vec::new();
        if let Some(v) = std::env::var_os("FIF_VENV") {
            candidates.push(PathBuf::from(v));
        } else {
            if let Ok(cwd) = std::env::current_dir() {
                candidates.extend(cwd.ancestors().map(|d| d.join(".venv")));
            }
            candidates.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.venv"));
        }
        for c in &candidates {
            if let Some(sp) = site_packages(c) {
                return Ok(Self {
                    venv: c.clone(),
                    site_packages: sp,
                    version: venv_version(c),
                });
            }
        }
        Err(ColmapError::NoVenv {
            searched: candidates
                .iter()
                .map(|c| c.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
    }
}

/// The embedded interpreter with pycolmap importable and the bridge module loaded.
#[derive(Debug)]
pub struct Bridge {
    env: PythonEnv,
    module: Py<PyModule>,
    version: String,
}

fn py_err(step: &str, e: PyErr) -> ColmapError {
    ColmapError::Python {
        step: step.into(),
        why: e.to_string(),
    }
}

impl Bridge {
    /// Starts (or attaches to) the interpreter, adds the venv, imports pycolmap, loads the bridge
    /// module and seeds COLMAP (`set_random_seed(seed)`; `quiet` silences its log).
    pub fn open(env: PythonEnv, seed: u64, quiet: bool) -> Result<Self> {
        Python::attach(|py| {
            let embedded = py.version_info();
            let embedded_s = format!("{}.{}.{}", embedded.major, embedded.minor, embedded.patch);
            if let Some(v) = &env.version {
                let mm = format!("{}.{}", embedded.major, embedded.minor);
                if !(v == &mm || v.starts_with(&format!("{mm}."))) {
                    return Err(ColmapError::VersionMismatch {
                        venv: env.venv.display().to_string(),
                        venv_version: v.clone(),
                        embedded: embedded_s,
                    });
                }
            }
            let site = py.import("site").map_err(|e| py_err("import site", e))?;
            site.call_method1("addsitedir", (env.site_packages.display().to_string(),))
                .map_err(|e| py_err("site.addsitedir", e))?;
            py.import("pycolmap").map_err(|e| ColmapError::NoPycolmap {
                venv: env.venv.display().to_string(),
                why: e.to_string(),
            })?;
            let code = CString::new(BRIDGE_SOURCE).map_err(|e| ColmapError::Python {
                step: "loading the bridge".into(),
                why: e.to_string(),
            })?;
            let module =
                PyModule::from_code(py, &code, c"fif_colmap_bridge.py", c"fif_colmap_bridge")
                    .map_err(|e| py_err("loading the bridge", e))?;
            module
                .getattr("configure")
                .and_then(|f| f.call1((seed, quiet)))
                .map_err(|e| py_err("configure", e))?;
            let version: String = module
                .getattr("version")
                .and_then(|f| f.call0())
                .and_then(|v| v.extract())
                .map_err(|e| py_err("version", e))?;
            Ok(Self {
                env,
                module: module.unbind(),
                version,
            })
        })
    }

    /// The venv in use.
    pub fn env(&self) -> &PythonEnv {
        &self.env
    }

    /// pycolmap's version.
    pub fn pycolmap_version(&self) -> &str {
        &self.version
    }

    /// Calls `function(*args)` of the bridge module; it returns a JSON string, parsed into `T`.
    pub(crate) fn call_json<T, A>(&self, step: &str, function: &str, args: A) -> Result<T>
    where
        T: serde::de::DeserializeOwned,
        A: for<'py> pyo3::call::PyCallArgs<'py>,
    {
        let text: String = Python::attach(|py| {
            self.module
                .bind(py)
                .getattr(function)
                .and_then(|f| f.call1(args))
                .and_then(|v| v.extract())
                .map_err(|e| py_err(step, e))
        })?;
        serde_json::from_str(&text).map_err(|e| ColmapError::Python {
            step: step.into(),
            why: format!("unexpected bridge output: {e}"),
        })
    }
}
