//! The block field's file, of the field file family (magic, version, JSON header, payload,
//! FNV-1a 64 checksum over every byte before it; see [`crate::io`]). Layout of version 1:
//! `b"FIFBLOCK"`, `u32` version, `u32` header length, the header ([`BlockHeader`]), the landmarks
//! (`x, y, z` as f64 and an `active` byte each), the blocks in ascending key order (the key as three
//! `i64`, then `b^3 * stride` numbers of the header's precision), the checksum. Loading trusts
//! nothing: sizes are checked against the model and the file length, keys must be unique and
//! ascending, every number finite.

use std::io::{Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{BlockField, BlockKey, FactorScalar};
use crate::atomic::AtomicFile;
use crate::error::{FifError, Result};
use crate::factor::FactorKind;
use crate::io::{Hashing, file_err, open_input, read_preamble};
use crate::visibility::VisibilityModel;
use crate::{Point3, Vector3};

/// Magic bytes of a block field file.
pub const BLOCK_FILE_MAGIC: &[u8; 8] = b"FIFBLOCK";
/// The block file version this build reads and writes.
pub const BLOCK_FILE_VERSION: u32 = 1;

/// The JSON header of a block field file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockHeader {
    /// `f64` or `f32`.
    pub precision: String,
    /// Information or trace factors.
    pub kind: FactorKind,
    /// The visibility model and its hyperparameters.
    pub model: VisibilityModel,
    /// The lattice origin (point `g = 0`).
    pub origin: [f64; 3],
    /// The lattice spacing.
    pub res: f64,
    /// Points per block side.
    pub block_size: usize,
    /// Bearing noise sigma.
    pub sigma: f64,
    /// Numbers per lattice point.
    pub stride: usize,
    /// Landmarks stored.
    pub n_landmarks: usize,
    /// Blocks stored.
    pub n_blocks: usize,
}

impl<S: FactorScalar> BlockField<S> {
    /// Writes the file to `out` in one pass.
    pub fn write_to<W: Write>(&self, out: W) -> std::io::Result<()> {
        let header = BlockHeader {
            precision: S::NAME.into(),
            kind: self.kind,
            model: self.model.clone(),
            origin: self.origin,
            res: self.res,
            block_size: self.block,
            sigma: self.sigma,
            stride: self.stride(),
            n_landmarks: self.landmarks.len(),
            n_blocks: self.blocks.len(),
        };
        let json = serde_json::to_vec(&header).map_err(std::io::Error::other)?;
        let mut w = Hashing::new(out);
        w.write_all(BLOCK_FILE_MAGIC)?;
        w.write_all(&BLOCK_FILE_VERSION.to_le_bytes())?;
        w.write_all(&(json.len() as u32).to_le_bytes())?;
        w.write_all(&json)?;
        for (p, a) in self.landmarks.iter().zip(&self.active) {
            for v in [p.x, p.y, p.z] {
                w.write_all(&v.to_le_bytes())?;
            }
            w.write_all(&[*a as u8])?;
        }
        let mut buf = Vec::new();
        for key in self.block_keys() {
            for k in key {
                w.write_all(&k.to_le_bytes())?;
            }
            buf.clear();
            for v in &self.blocks[&key] {
                v.write_le(&mut buf);
            }
            w.write_all(&buf)?;
        }
        let sum = w.hash;
        w.inner.write_all(&sum.to_le_bytes())?;
        w.flush()
    }

    /// Saves atomically to `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        let mut f = AtomicFile::create(path)?;
        self.write_to(&mut f).map_err(|e| FifError::Io {
            path: path.display().to_string(),
            why: e.to_string(),
        })?;
        f.commit()
    }

    /// Loads and validates a block field file written by [`BlockField::save`].
    pub fn load(path: &Path) -> Result<Self> {
        let (f, len, p) = open_input(path)?;
        Self::read_from(f, len, &p)
    }

    /// Reads and validates a block field file from `input` (`len`: its length when known).
    pub fn read_from<R: Read>(input: R, len: Option<u64>, path: &str) -> Result<Self> {
        let mut r = Hashing::new(input);
        let short = |what: &str| file_err(path, format!("truncated {what}"));
        let (version, json) = read_preamble(&mut r, len, path, BLOCK_FILE_MAGIC, "block field")?;
        if version != BLOCK_FILE_VERSION {
            return Err(file_err(
                path,
                format!(
                    "block file version {version} is not supported (reads {BLOCK_FILE_VERSION})"
                ),
            ));
        }
        let hlen = json.len();
        let h: BlockHeader = serde_json::from_slice(&json)
            .map_err(|e| file_err(path, format!("bad header: {e}")))?;
        if h.precision != S::NAME {
            return Err(file_err(
                path,
                format!("precision is {}, expected {}", h.precision, S::NAME),
            ));
        }
        let mut field =
            BlockField::<S>::new(h.model, h.kind, h.origin, h.res, h.block_size, h.sigma)
                .map_err(|e| file_err(path, format!("header: {e}")))?;
        if h.stride != field.stride() {
            return Err(file_err(
                path,
                format!(
                    "header stride {} does not match the model ({})",
                    h.stride,
                    field.stride()
                ),
            ));
        }
        let per_block = h.block_size.pow(3) * h.stride;
        let total = (h.n_landmarks as u128) * 25
            + (h.n_blocks as u128) * (24 + per_block as u128 * S::BYTES as u128)
            + 16
            + hlen as u128
            + 8;
        if let Some(l) = len
            && total != l as u128
        {
            return Err(file_err(
                path,
                format!("truncated or oversized: {l} bytes, the header describes {total}"),
            ));
        }
        let mut rec = [0u8; 25];
        for i in 0..h.n_landmarks {
            r.read_hashed(&mut rec).map_err(|_| short("landmarks"))?;
            let c =
                |k: usize| f64::from_le_bytes(rec[8 * k..8 * k + 8].try_into().unwrap_or([0; 8]));
            let p = Vector3::new(c(0), c(1), c(2));
            crate::limits::check_position(&format!("landmark {i}"), &p)
                .map_err(|e| file_err(path, e.to_string()))?;
            field.landmarks.push(Point3::from(p));
            field.active.push(rec[24] == 1);
            if rec[24] > 1 {
                return Err(file_err(
                    path,
                    format!("landmark {i}: bad active flag {}", rec[24]),
                ));
            }
        }
        let mut keyb = [0u8; 24];
        let mut data = vec![0u8; per_block * S::BYTES];
        let mut last: Option<BlockKey> = None;
        for _ in 0..h.n_blocks {
            r.read_hashed(&mut keyb).map_err(|_| short("blocks"))?;
            let key: BlockKey = std::array::from_fn(|k| {
                i64::from_le_bytes(keyb[8 * k..8 * k + 8].try_into().unwrap_or([0; 8]))
            });
            if last.is_some_and(|l| l >= key) {
                return Err(file_err(
                    path,
                    format!("block {key:?} is out of order or repeated"),
                ));
            }
            last = Some(key);
            r.read_hashed(&mut data).map_err(|_| short("blocks"))?;
            let values: Vec<S> = data.chunks_exact(S::BYTES).map(S::read_le).collect();
            if let Some(i) = values.iter().position(|v| !v.to_f64().is_finite()) {
                return Err(file_err(
                    path,
                    format!("factor {i} of block {key:?} is not finite"),
                ));
            }
            field.blocks.insert(key, values);
        }
        let want = r.hash;
        let mut sum = [0u8; 8];
        r.inner
            .read_exact(&mut sum)
            .map_err(|_| short("checksum"))?;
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
        Ok(field)
    }

    /// The file bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut v = Vec::new();
        self.write_to(&mut v)
            .expect("writing to memory cannot fail");
        v
    }

    /// Parses file bytes; `path` names them in errors.
    pub fn from_bytes(bytes: &[u8], path: &str) -> Result<Self> {
        Self::read_from(bytes, Some(bytes.len() as u64), path)
    }
}
