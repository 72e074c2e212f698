//! The versioned field file, and atomic file writing.
//!
//! Layout (all little-endian):
//! `b"FIFFIELD"`, `u32` format version ([`FIELD_FILE_VERSION`]), `u32` header length, the header
//! as JSON ([`FieldHeader`]: model with its hyperparameters, factor kind, lattice box and
//! resolution, precision, sigma, provenance), the factors (`n_values` numbers of the header's
//! precision), and an FNV-1a 64 checksum of the factor bytes.

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::field::{FactorScalar, Field, FieldProvenance, Lattice};
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// Magic bytes at the start of a field file.
pub const FIELD_FILE_MAGIC: &[u8; 8] = b"FIFFIELD";
/// The format version this build reads and writes.
pub const FIELD_FILE_VERSION: u32 = 1;

/// The JSON header of a field file.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FieldHeader {
    /// `f64` or `f32`.
    pub precision: String,
    /// Information or trace factors.
    pub kind: FactorKind,
    /// The visibility model and its hyperparameters.
    pub model: VisibilityModel,
    /// The lattice (box, resolution, dims).
    pub lattice: Lattice,
    /// Bearing noise sigma.
    pub sigma: f64,
    /// What it was built from.
    pub provenance: FieldProvenance,
    /// Numbers per lattice point.
    pub stride: usize,
    /// Numbers in the file.
    pub n_values: usize,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed and synced,
/// then renamed over `path`. An interrupted run leaves either the old file or the new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io_err = |e: std::io::Error| FifError::Io {
        path: path.display().to_string(),
        why: e.to_string(),
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

impl<S: FactorScalar> Field<S> {
    /// The file bytes of this field.
    pub fn to_bytes(&self) -> Vec<u8> {
        let header = FieldHeader {
            precision: S::NAME.into(),
            kind: self.kind,
            model: self.model.clone(),
            lattice: self.lattice,
            sigma: self.sigma,
            provenance: self.provenance.clone(),
            stride: self.stride(),
            n_values: self.data.len(),
        };
        let json = serde_json::to_vec(&header).expect("field header serialises");
        let mut out = Vec::with_capacity(24 + json.len() + self.data.len() * S::BYTES);
        out.extend_from_slice(FIELD_FILE_MAGIC);
        out.extend_from_slice(&FIELD_FILE_VERSION.to_le_bytes());
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(&json);
        let start = out.len();
        for v in &self.data {
            v.write_le(&mut out);
        }
        let sum = fnv1a(&out[start..]);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// Saves atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        write_atomic(path, &self.to_bytes())
    }

    /// Parses file bytes; `path` names the file in errors. The precision must be `S`.
    pub fn from_bytes(bytes: &[u8], path: &str) -> Result<Self> {
        let (header, payload) = parse_header(bytes, path)?;
        if header.precision != S::NAME {
            return Err(file_err(
                path,
                format!("precision is {}, expected {}", header.precision, S::NAME),
            ));
        }
        let data = payload.chunks_exact(S::BYTES).map(S::read_le).collect();
        Ok(Field {
            lattice: header.lattice,
            model: header.model,
            kind: header.kind,
            sigma: header.sigma,
            provenance: header.provenance,
            data,
        })
    }

    /// Loads from `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let p = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| FifError::Io {
            path: p.clone(),
            why: e.to_string(),
        })?;
        Self::from_bytes(&bytes, &p)
    }
}

fn file_err(path: &str, why: String) -> FifError {
    FifError::FieldFile {
        path: path.into(),
        why,
    }
}

/// Validates magic, version, header and checksum; returns the header and the factor bytes.
pub fn parse_header<'a>(bytes: &'a [u8], path: &str) -> Result<(FieldHeader, &'a [u8])> {
    if bytes.len() < 16 || &bytes[..8] != FIELD_FILE_MAGIC {
        return Err(file_err(
            path,
            "not a fif field file (bad magic bytes)".into(),
        ));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != FIELD_FILE_VERSION {
        return Err(file_err(
            path,
            format!(
                "format version {version} is not supported by this build (reads version {FIELD_FILE_VERSION}); rebuild the field"
            ),
        ));
    }
    let hlen = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
    let hend = 16usize
        .checked_add(hlen)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| file_err(path, "truncated header".into()))?;
    let header: FieldHeader = serde_json::from_slice(&bytes[16..hend])
        .map_err(|e| file_err(path, format!("bad header: {e}")))?;
    let width = match header.precision.as_str() {
        "f64" => 8,
        "f32" => 4,
        p => return Err(file_err(path, format!("unknown precision {p}"))),
    };
    let expected_stride = header.model.len() * header.kind.width();
    if header.stride != expected_stride || header.n_values != header.lattice.len() * expected_stride
    {
        return Err(file_err(
            path,
            format!(
                "header sizes disagree: stride {} n_values {}",
                header.stride, header.n_values
            ),
        ));
    }
    let dend = hend + header.n_values * width;
    if bytes.len() != dend + 8 {
        return Err(file_err(
            path,
            format!(
                "truncated or oversized: {} bytes, expected {}",
                bytes.len(),
                dend + 8
            ),
        ));
    }
    let sum = u64::from_le_bytes(bytes[dend..].try_into().expect("8 bytes"));
    if sum != fnv1a(&bytes[hend..dend]) {
        return Err(file_err(path, "checksum mismatch (corrupted file)".into()));
    }
    Ok((header, &bytes[hend..dend]))
}

/// A field of either precision, as read from a file.
#[derive(Debug, Clone)]
pub enum AnyField {
    /// f64 factors.
    F64(Field<f64>),
    /// f32 factors.
    F32(Field<f32>),
}

impl AnyField {
    /// Loads a field file of any precision.
    pub fn load(path: &Path) -> Result<Self> {
        let p = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| FifError::Io {
            path: p.clone(),
            why: e.to_string(),
        })?;
        let (header, _) = parse_header(&bytes, &p)?;
        match header.precision.as_str() {
            "f32" => Ok(AnyField::F32(Field::from_bytes(&bytes, &p)?)),
            _ => Ok(AnyField::F64(Field::from_bytes(&bytes, &p)?)),
        }
    }
}
