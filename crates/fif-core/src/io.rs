//! The versioned field file.
//!
//! Layout of version 2 (all little-endian):
//! `b"FIFFIELD"`, `u32` format version ([`FIELD_FILE_VERSION`]), `u32` header length, the header
//! as JSON ([`FieldHeader`]: model with its hyperparameters, factor kind, lattice box and
//! resolution, precision, sigma, provenance), the factors (`n_values` numbers of the header's
//! precision), and an FNV-1a 64 checksum ([`crate::hash::fnv1a`]) of **every byte before it**:
//! magic, version, header and factors. A file is written and read in one pass (streamed: no
//! second copy of the factors in memory).
//!
//! On load, nothing in the header is trusted: the checksum must match, the lattice is rebuilt
//! from its box and resolution and must have the stored dims, the model is rebuilt from its
//! hyperparameters (a GP's kernel matrix is factorised again), sigma must be in range, the sizes
//! must agree with the model and the file length, and every factor must be finite.
//! Version 1 files (whose checksum did not cover the header) are refused with a message that says
//! how to rebuild them.

use std::io::{BufReader, Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

pub use crate::atomic::{AtomicFile, write_atomic, write_atomic_own};
use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::field::{FactorScalar, Field, FieldProvenance, Lattice};
use crate::visibility::{VisibilityApprox, VisibilityModel};

/// Magic bytes at the start of a field file.
pub const FIELD_FILE_MAGIC: &[u8; 8] = b"FIFFIELD";
/// The format version this build reads and writes.
pub const FIELD_FILE_VERSION: u32 = 2;
/// Largest accepted header (bytes): a GP header is a few hundred bytes.
pub const MAX_HEADER_BYTES: usize = 1 << 20;

/// The JSON header of a field file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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

/// A writer that hashes what passes through it.
pub(crate) struct Hashing<W> {
    pub(crate) inner: W,
    pub(crate) hash: u64,
}

impl<W> Hashing<W> {
    pub(crate) fn new(inner: W) -> Self {
        Self {
            inner,
            hash: crate::hash::fnv1a(b""),
        }
    }
    fn absorb(&mut self, bytes: &[u8]) {
        self.hash = crate::hash::fnv1a_from(self.hash, bytes);
    }
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.absorb(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl<R: Read> Hashing<R> {
    /// Reads exactly `buf.len()` bytes, hashing them.
    pub(crate) fn read_hashed(&mut self, buf: &mut [u8]) -> std::io::Result<()> {
        self.inner.read_exact(buf)?;
        self.absorb(buf);
        Ok(())
    }
}

pub(crate) fn file_err(path: &str, why: impl Into<String>) -> FifError {
    FifError::FieldFile {
        path: path.into(),
        why: why.into(),
    }
}

impl<S: FactorScalar> Field<S> {
    fn header(&self) -> FieldHeader {
        FieldHeader {
            precision: S::NAME.into(),
            kind: self.kind,
            model: self.model.clone(),
            lattice: self.lattice,
            sigma: self.sigma,
            provenance: self.provenance.clone(),
            stride: self.stride(),
            n_values: self.data.len(),
        }
    }

    /// Writes the file to `out` in one pass.
    pub fn write_to<W: Write>(&self, out: W) -> std::io::Result<()> {
        let json = serde_json::to_vec(&self.header()).map_err(std::io::Error::other)?;
        let mut w = Hashing::new(out);
        w.write_all(FIELD_FILE_MAGIC)?;
        w.write_all(&FIELD_FILE_VERSION.to_le_bytes())?;
        w.write_all(&(json.len() as u32).to_le_bytes())?;
        w.write_all(&json)?;
        let mut buf = Vec::with_capacity(8192 * S::BYTES);
        for chunk in self.data.chunks(8192) {
            buf.clear();
            for v in chunk {
                v.write_le(&mut buf);
            }
            w.write_all(&buf)?;
        }
        let sum = w.hash;
        w.inner.write_all(&sum.to_le_bytes())?;
        w.flush()
    }

    /// The file bytes of this field.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.write_to(&mut out)
            .expect("writing to memory cannot fail");
        out
    }

    /// Saves atomically to `path` (see [`AtomicFile`]).
    pub fn save(&self, path: &Path) -> Result<()> {
        let mut f = AtomicFile::create(path)?;
        self.write_to(&mut f).map_err(|e| FifError::Io {
            path: path.display().to_string(),
            why: e.to_string(),
        })?;
        f.commit()
    }

    /// Parses file bytes; `path` names the file in errors. The precision must be `S`.
    pub fn from_bytes(bytes: &[u8], path: &str) -> Result<Self> {
        Self::read_from(bytes, Some(bytes.len() as u64), path)
    }

    /// Loads from `path`, streaming (one copy of the factors in memory).
    pub fn load(path: &Path) -> Result<Self> {
        let (f, len, p) = open_input(path)?;
        Self::read_from(f, len, &p)
    }

    /// Reads and validates a field file from `input`; `len` is its total length when known.
    pub fn read_from<R: Read>(input: R, len: Option<u64>, path: &str) -> Result<Self> {
        let mut r = Hashing::new(input);
        let header = read_header(&mut r, len, path)?;
        if header.precision != S::NAME {
            return Err(file_err(
                path,
                format!("precision is {}, expected {}", header.precision, S::NAME),
            ));
        }
        let mut data: Vec<S> = Vec::new();
        data.try_reserve_exact(header.n_values)
            .map_err(|_| FifError::OutOfMemory {
                what: format!("the factors of {path}"),
                bytes: header.n_values.saturating_mul(S::BYTES),
            })?;
        let truncated = |e: std::io::Error| file_err(path, format!("truncated factors: {e}"));
        let mut buf = vec![0u8; 8192 * S::BYTES];
        let mut left = header.n_values;
        while left > 0 {
            let n = left.min(8192);
            let b = &mut buf[..n * S::BYTES];
            r.read_hashed(b).map_err(truncated)?;
            for c in b.chunks_exact(S::BYTES) {
                let v = S::read_le(c);
                if !v.to_f64().is_finite() {
                    return Err(file_err(
                        path,
                        format!("factor {} is not finite", data.len()),
                    ));
                }
                data.push(v);
            }
            left -= n;
        }
        let want = r.hash;
        let mut sum = [0u8; 8];
        r.inner
            .read_exact(&mut sum)
            .map_err(|e| file_err(path, format!("truncated checksum: {e}")))?;
        if u64::from_le_bytes(sum) != want {
            return Err(file_err(
                path,
                "checksum mismatch (corrupted or edited file)",
            ));
        }
        let mut extra = [0u8; 1];
        if r.inner
            .read(&mut extra)
            .map_err(|e| file_err(path, e.to_string()))?
            != 0
        {
            return Err(file_err(path, "trailing bytes after the checksum"));
        }
        Ok(Field {
            lattice: header.lattice,
            model: header.model,
            kind: header.kind,
            sigma: header.sigma,
            provenance: header.provenance,
            data,
        })
    }
}

/// Reads magic, version and header, validating the header (not yet the checksum, which follows
/// the factors).
fn read_header<R: Read>(r: &mut Hashing<R>, len: Option<u64>, path: &str) -> Result<FieldHeader> {
    let (version, json) = read_preamble(r, len, path, FIELD_FILE_MAGIC, "fif field")?;
    if version == 1 {
        return Err(file_err(
            path,
            "format version 1 is no longer read (its checksum did not cover the header); rebuild the field with `fif build` (same landmarks and options)",
        ));
    }
    if version != FIELD_FILE_VERSION {
        return Err(file_err(
            path,
            format!(
                "format version {version} is not supported by this build (reads version {FIELD_FILE_VERSION}); rebuild the field"
            ),
        ));
    }
    let hlen = json.len();
    let header: FieldHeader =
        serde_json::from_slice(&json).map_err(|e| file_err(path, format!("bad header: {e}")))?;
    let width = match header.precision.as_str() {
        "f64" => 8,
        "f32" => 4,
        p => {
            return Err(file_err(
                path,
                format!("header field precision: unknown value '{p}'"),
            ));
        }
    };
    crate::limits::check_sigma(header.sigma)
        .map_err(|e| file_err(path, format!("header field sigma: {e}")))?;
    let expected_stride = header.model.len() * header.kind.width();
    let expected_values = header.lattice.len().checked_mul(expected_stride);
    if header.stride != expected_stride || Some(header.n_values) != expected_values {
        return Err(file_err(
            path,
            format!(
                "header sizes disagree with the model and lattice: stride {} (expected {expected_stride}), n_values {} (expected {})",
                header.stride,
                header.n_values,
                expected_values.map_or("an overflow".into(), |v| v.to_string())
            ),
        ));
    }
    let total = header
        .n_values
        .checked_mul(width)
        .and_then(|b| b.checked_add(16 + hlen + 8));
    if let (Some(l), Some(t)) = (len, total)
        && l != t as u64
    {
        return Err(file_err(
            path,
            format!("truncated or oversized: {l} bytes, the header describes {t}"),
        ));
    }
    if total.is_none() {
        return Err(file_err(path, "header describes more bytes than can exist"));
    }
    Ok(header)
}

/// Reads and validates the header of the field file at `path` (the factors are not read; the
/// checksum is checked only by a full load).
pub fn read_field_header(path: &Path) -> Result<FieldHeader> {
    let (f, len, p) = open_input(path)?;
    read_header(&mut Hashing::new(f), len, &p)
}

/// Opens a file for a streaming read: the buffered reader, its length when known, and its name
/// for messages.
pub(crate) fn open_input(path: &Path) -> Result<(BufReader<std::fs::File>, Option<u64>, String)> {
    let p = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| FifError::Io {
        path: p.clone(),
        why: e.to_string(),
    })?;
    // The length of a regular file only: a pipe, FIFO or device reports 0 (or nothing useful),
    // and is read until its data ends instead.
    let len = f.metadata().ok().filter(|m| m.is_file()).map(|m| m.len());
    Ok((BufReader::with_capacity(1 << 20, f), len, p))
}

/// Reads the 16-byte preamble of a file of the field family (`magic`, `u32` version, `u32`
/// header length) and then the JSON header bytes; returns the version and the header bytes. The
/// header length is checked against the file length (`len`) and [`MAX_HEADER_BYTES`]; what a
/// version means is the caller's to check.
pub(crate) fn read_preamble<R: Read>(
    r: &mut Hashing<R>,
    len: Option<u64>,
    path: &str,
    magic: &[u8; 8],
    what: &str,
) -> Result<(u32, Vec<u8>)> {
    let mut fixed = [0u8; 16];
    r.read_hashed(&mut fixed).map_err(|_| {
        file_err(
            path,
            format!("not a {what} file (too short for its magic bytes)"),
        )
    })?;
    if &fixed[..8] != magic {
        return Err(file_err(
            path,
            format!("not a {what} file (bad magic bytes)"),
        ));
    }
    let version = u32::from_le_bytes([fixed[8], fixed[9], fixed[10], fixed[11]]);
    let hlen = u32::from_le_bytes([fixed[12], fixed[13], fixed[14], fixed[15]]) as usize;
    if hlen > MAX_HEADER_BYTES || len.is_some_and(|l| (hlen as u64) + 24 > l) {
        return Err(file_err(
            path,
            format!("header length {hlen} is impossible for this file"),
        ));
    }
    let mut json = vec![0u8; hlen];
    r.read_hashed(&mut json)
        .map_err(|_| file_err(path, "truncated header"))?;
    Ok((version, json))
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
    /// Loads a field file of any precision (fully validated, checksum included).
    pub fn load(path: &Path) -> Result<Self> {
        // A pipe cannot be read twice (header, then the field): read it whole, then parse.
        if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
            let (mut f, _, p) = open_input(path)?;
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).map_err(|e| FifError::Io {
                path: p.clone(),
                why: e.to_string(),
            })?;
            return Self::from_bytes(&bytes, &p);
        }
        match read_field_header(path)?.precision.as_str() {
            "f32" => Ok(AnyField::F32(Field::load(path)?)),
            _ => Ok(AnyField::F64(Field::load(path)?)),
        }
    }

    /// Parses file bytes of any precision.
    pub fn from_bytes(bytes: &[u8], path: &str) -> Result<Self> {
        let header = read_header(&mut Hashing::new(bytes), Some(bytes.len() as u64), path)?;
        match header.precision.as_str() {
            "f32" => Ok(AnyField::F32(Field::from_bytes(bytes, path)?)),
            _ => Ok(AnyField::F64(Field::from_bytes(bytes, path)?)),
        }
    }

    /// Saves atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        match self {
            AnyField::F64(f) => f.save(path),
            AnyField::F32(f) => f.save(path),
        }
    }

    /// Writes the file to `out` in one pass.
    pub fn write_to<W: Write>(&self, out: W) -> std::io::Result<()> {
        match self {
            AnyField::F64(f) => f.write_to(out),
            AnyField::F32(f) => f.write_to(out),
        }
    }

    /// `f64` or `f32`, as the file header names it.
    pub fn precision(&self) -> &'static str {
        match self {
            AnyField::F64(_) => <f64 as FactorScalar>::NAME,
            AnyField::F32(_) => <f32 as FactorScalar>::NAME,
        }
    }
}

/// The field's accessors of either precision ([`Field`]'s of the same name).
macro_rules! any_field_accessors {
    ($($(#[$doc:meta])* $name:ident -> $ty:ty),* $(,)?) => {
        impl AnyField {
            $(
                $(#[$doc])*
                pub fn $name(&self) -> $ty {
                    match self {
                        AnyField::F64(f) => f.$name(),
                        AnyField::F32(f) => f.$name(),
                    }
                }
            )*
        }
    };
}

any_field_accessors! {
    /// The lattice.
    lattice -> &Lattice,
    /// The visibility model.
    model -> &VisibilityModel,
    /// Information or trace factors.
    kind -> FactorKind,
    /// The bearing noise sigma.
    sigma -> f64,
    /// What it was built from.
    provenance -> &FieldProvenance,
    /// Bytes of factor storage.
    factor_bytes -> usize,
    /// Bytes per lattice point.
    bytes_per_point -> usize,
}
