//! A block-sparse field that grows (Sec. VI-C, "incremental update"): lattice points
//! `origin + res * g` for integer `g`, stored in blocks of `b x b x b` points allocated on demand
//! and kept in a hash map by block key `floor(g / b)` (the authors used voxblox blocks of 8). Inside
//! a block the factors are one flat buffer (local index `x + b (y + b z)`); a query looks its block
//! up once (at most 8 times for a trilinear cell on a block border).
//!
//! The field owns its landmarks, so that a block allocated later holds the factors of every
//! landmark known so far. Selector indices refer to [`BlockField::landmarks`] (landmark `k` of an
//! [`BlockField::add_landmarks`] call gets index `n + k`, `n` the count before the call), as in
//! the dense field's build. A landmark only updates the blocks within the selector's
//! [`crate::LandmarkSelector::max_distance`] of it; the selector's admission rule is applied per
//! lattice point, as in a batch build.
//!
//! Over the same points, a fully allocated block field and a dense [`Field`] hold bit-identical
//! factors; an incrementally grown one equals a batch build to rounding (sums in another order).

use std::collections::HashMap;

use rayon::prelude::*;

use super::query::{FactorSource, QueryAt, impl_information_map};
use super::{FactorScalar, Field};
use crate::error::{FifError, Result};
use crate::factor::{FactorKind, FactorScratch, positional_factor};
use crate::limits::{check_bytes, check_landmarks, check_position, check_sigma};
use crate::predicate::{LandmarkSelector, Remapped};
use crate::visibility::{VisibilityApprox, VisibilityModel};
use crate::{Point3, Vector3};

/// The voxblox block size.
pub const DEFAULT_BLOCK_SIZE: usize = 8;
/// Largest block side (points).
pub const MAX_BLOCK_SIZE: usize = 64;

/// The key of a block: `floor(g / b)` per axis of its lattice points `g`.
pub type BlockKey = [i64; 3];

/// A block-sparse Fisher Information Field (see the module docs).
#[derive(Debug, Clone)]
pub struct BlockField<S: FactorScalar = f64> {
    pub(crate) origin: [f64; 3],
    pub(crate) res: f64,
    pub(crate) block: usize,
    pub(crate) model: VisibilityModel,
    pub(crate) kind: FactorKind,
    pub(crate) sigma: f64,
    pub(crate) landmarks: Vec<Point3>,
    pub(crate) active: Vec<bool>,
    pub(crate) blocks: HashMap<BlockKey, Vec<S>>,
    pub(crate) memory_budget: Option<usize>,
}

impl<S: FactorScalar> BlockField<S> {
    /// An empty field (no blocks, no landmarks) on the lattice `origin + res * g`.
    pub fn new(
        model: VisibilityModel,
        kind: FactorKind,
        origin: [f64; 3],
        res: f64,
        block_size: usize,
        sigma: f64,
    ) -> Result<Self> {
        check_position("block field origin", &Vector3::from(origin))?;
        if !(res.is_finite() && res > 0.0) {
            return Err(FifError::InvalidParameter {
                what: "resolution".into(),
                value: res.to_string(),
                why: "must be finite and > 0".into(),
            });
        }
        if !(1..=MAX_BLOCK_SIZE).contains(&block_size) {
            return Err(FifError::InvalidParameter {
                what: "block size".into(),
                value: block_size.to_string(),
                why: format!("must be in 1..={MAX_BLOCK_SIZE}"),
            });
        }
        Ok(Self {
            origin,
            res,
            block: block_size,
            model,
            kind,
            sigma: check_sigma(sigma)?,
            landmarks: Vec::new(),
            active: Vec::new(),
            blocks: HashMap::new(),
            memory_budget: None,
        })
    }

    /// Refuses allocations that would take the factor storage above `bytes`.
    pub fn set_memory_budget(&mut self, bytes: Option<usize>) {
        self.memory_budget = bytes;
    }

    /// The visibility model.
    pub fn model(&self) -> &VisibilityModel {
        &self.model
    }
    /// Information or trace factors.
    pub fn kind(&self) -> FactorKind {
        self.kind
    }
    /// Points per block side.
    pub fn block_size(&self) -> usize {
        self.block
    }
    /// The lattice spacing.
    pub fn res(&self) -> f64 {
        self.res
    }
    /// Every landmark added (removed ones included; see [`BlockField::is_active`]).
    pub fn landmarks(&self) -> &[Point3] {
        &self.landmarks
    }
    /// Whether landmark `i` contributes (not removed).
    pub fn is_active(&self, i: usize) -> bool {
        self.active.get(i).copied().unwrap_or(false)
    }
    /// Numbers per lattice point.
    pub fn stride(&self) -> usize {
        self.model.len() * self.kind.width()
    }
    /// Bytes of one block's factors.
    pub fn block_bytes(&self) -> usize {
        self.block.pow(3) * self.stride() * S::BYTES
    }
    /// Allocated blocks.
    pub fn n_blocks(&self) -> usize {
        self.blocks.len()
    }
    /// Bytes of factor storage.
    pub fn factor_bytes(&self) -> usize {
        self.n_blocks() * self.block_bytes()
    }
    /// The keys of the allocated blocks, sorted.
    pub fn block_keys(&self) -> Vec<BlockKey> {
        let mut k: Vec<BlockKey> = self.blocks.keys().copied().collect();
        k.sort_unstable();
        k
    }

    /// The position of lattice point `g`.
    #[inline(always)]
    pub fn point(&self, g: [i64; 3]) -> Vector3 {
        Vector3::new(
            self.origin[0] + g[0] as f64 * self.res,
            self.origin[1] + g[1] as f64 * self.res,
            self.origin[2] + g[2] as f64 * self.res,
        )
    }

    #[inline(always)]
    fn split(&self, g: [i64; 3]) -> (BlockKey, usize) {
        let b = self.block as i64;
        let key = g.map(|v| v.div_euclid(b));
        let l = g.map(|v| v.rem_euclid(b) as usize);
        (key, l[0] + self.block * (l[1] + self.block * l[2]))
    }

    /// The factors of lattice point `g`, when its block is allocated.
    pub fn factors_at(&self, g: [i64; 3]) -> Option<&[S]> {
        let (key, local) = self.split(g);
        let s = self.stride();
        self.blocks
            .get(&key)
            .map(|b| &b[local * s..(local + 1) * s])
    }

    /// The continuous lattice coordinate of `p`, or an error when it is not representable.
    fn coordinate(&self, p: &Vector3) -> Result<[f64; 3]> {
        check_position("query position", p)?;
        Ok(std::array::from_fn(|a| (p[a] - self.origin[a]) / self.res))
    }

    fn not_covered(p: &Vector3) -> FifError {
        FifError::NotCovered {
            x: p.x,
            y: p.y,
            z: p.z,
        }
    }

    /// The trilinear cell `c = floor(x)` of `p` and its fractions.
    fn cell(&self, p: &Vector3) -> Result<([i64; 3], [f64; 3])> {
        let x = self.coordinate(p)?;
        let c = x.map(|v| v.floor() as i64);
        Ok((c, std::array::from_fn(|a| x[a] - c[a] as f64)))
    }

    /// Whether the trilinear cell of `position` (and so its nearest point) is allocated.
    pub fn covered(&self, position: &Vector3) -> bool {
        let Ok((c, _)) = self.cell(position) else {
            return false;
        };
        (0..8).all(|k| self.factors_at(corner(c, k)).is_some())
    }

    /// The points `[g_min, g_max]` of block `key`.
    fn block_range(&self, key: BlockKey) -> ([i64; 3], [i64; 3]) {
        let b = self.block as i64;
        (key.map(|k| k * b), key.map(|k| k * b + b - 1))
    }

    /// Distance from `p` to the box of block `key`'s points.
    fn distance_to_block(&self, key: BlockKey, p: &Vector3) -> f64 {
        let (lo, hi) = self.block_range(key);
        let (lo, hi) = (self.point(lo), self.point(hi));
        let d = Vector3::from_fn(|a, _| (lo[a] - p[a]).max(p[a] - hi[a]).max(0.0));
        d.norm()
    }

    /// Allocates every block with a point within `radius` of `position`, computing its factors
    /// from the active landmarks; returns how many blocks were new.
    pub fn allocate_around<P: LandmarkSelector + ?Sized>(
        &mut self,
        position: &Vector3,
        radius: f64,
        selector: &P,
    ) -> Result<usize> {
        check_position("allocation centre", position)?;
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(FifError::InvalidParameter {
                what: "allocation radius".into(),
                value: radius.to_string(),
                why: "must be finite and >= 0".into(),
            });
        }
        let keys = self.keys_around(position, radius);
        self.allocate(&keys, selector)
    }

    /// The keys of every block with a point within `radius` of `position` (allocated or not):
    /// what [`BlockField::allocate_around`] allocates. `position` and `radius` must be finite.
    pub fn keys_around(&self, position: &Vector3, radius: f64) -> Vec<BlockKey> {
        let span = self.res * self.block as f64;
        let lo = std::array::from_fn(|a| {
            ((position[a] - radius - self.origin[a]) / span).floor() as i64
        });
        let hi = std::array::from_fn(|a| {
            ((position[a] + radius - self.origin[a]) / span).floor() as i64
        });
        keys_in(lo, hi)
            .filter(|k| self.distance_to_block(*k, position) <= radius)
            .collect()
    }

    /// The positions of block `key`'s first and last lattice points (its points' box).
    pub fn block_bounds(&self, key: BlockKey) -> (Vector3, Vector3) {
        let (lo, hi) = self.block_range(key);
        (self.point(lo), self.point(hi))
    }

    /// Bytes a dense box field would need over the bounding box of the allocated blocks' points
    /// (0 when none is allocated): what the same extent costs without blocks.
    pub fn dense_extent_bytes(&self) -> usize {
        let keys = self.block_keys();
        let Some(first) = keys.first() else {
            return 0;
        };
        let (mut lo, mut hi) = self.block_range(*first);
        for k in &keys {
            let (a, b) = self.block_range(*k);
            for i in 0..3 {
                lo[i] = lo[i].min(a[i]);
                hi[i] = hi[i].max(b[i]);
            }
        }
        let points: usize = (0..3).map(|i| (hi[i] - lo[i] + 1) as usize).product();
        points * self.stride() * S::BYTES
    }

    /// Allocates every block with a point in the box `[min, max]`; returns how many were new.
    pub fn allocate_box<P: LandmarkSelector + ?Sized>(
        &mut self,
        min: [f64; 3],
        max: [f64; 3],
        selector: &P,
    ) -> Result<usize> {
        crate::limits::check_box(min, max)?;
        // Blocks holding a point with g in [ceil((min - o)/res), floor((max - o)/res)].
        let g_lo: [i64; 3] =
            std::array::from_fn(|a| ((min[a] - self.origin[a]) / self.res - 1e-9).ceil() as i64);
        let g_hi: [i64; 3] =
            std::array::from_fn(|a| ((max[a] - self.origin[a]) / self.res + 1e-9).floor() as i64);
        let b = self.block as i64;
        let keys: Vec<BlockKey> =
            keys_in(g_lo.map(|g| g.div_euclid(b)), g_hi.map(|g| g.div_euclid(b))).collect();
        self.allocate(&keys, selector)
    }

    /// Allocates the missing blocks of `keys` and computes their factors.
    pub fn allocate<P: LandmarkSelector + ?Sized>(
        &mut self,
        keys: &[BlockKey],
        selector: &P,
    ) -> Result<usize> {
        let mut new: Vec<BlockKey> = keys
            .iter()
            .filter(|k| !self.blocks.contains_key(*k))
            .copied()
            .collect();
        new.sort_unstable();
        new.dedup();
        if new.is_empty() {
            return Ok(0);
        }
        let total = self.n_blocks() + new.len();
        check_bytes(
            "the block field's factors",
            total,
            self.block_bytes(),
            self.memory_budget,
        )?;
        let ids: Vec<usize> = (0..self.landmarks.len())
            .filter(|&i| self.active[i])
            .collect();
        let computed: Vec<(BlockKey, Vec<S>)> = new
            .par_iter()
            .map(|&key| {
                let mut data = vec![S::default(); self.block.pow(3) * self.stride()];
                self.accumulate_block(key, &ids, selector, 1.0, &mut data);
                (key, data)
            })
            .collect();
        for (key, data) in computed {
            check_finite_block(key, &data)?;
            self.blocks.insert(key, data);
        }
        Ok(new.len())
    }

    /// Adds `sign *` the factors of landmarks `ids` (those within reach of the block) to `data`,
    /// point by point.
    fn accumulate_block<P: LandmarkSelector + ?Sized>(
        &self,
        key: BlockKey,
        ids: &[usize],
        selector: &P,
        sign: f64,
        data: &mut [S],
    ) {
        let reach = selector.max_distance();
        let (lo, hi) = self.block_range(key);
        let (plo, phi) = (self.point(lo), self.point(hi));
        let centre = (plo + phi) / 2.0;
        let half = (phi - plo).norm() / 2.0;
        let near: Vec<usize> = ids
            .iter()
            .copied()
            .filter(|&i| (self.landmarks[i].coords - centre).norm() <= reach + half)
            .collect();
        if near.is_empty() {
            return;
        }
        let pts: Vec<Point3> = near.iter().map(|&i| self.landmarks[i]).collect();
        let remapped = Remapped {
            inner: selector,
            ids: &near,
        };
        let stride = self.stride();
        let inv_sigma2 = 1.0 / (self.sigma * self.sigma);
        let mut scratch = FactorScratch::new(&self.model, pts.len());
        let mut buf = vec![0.0; stride];
        let b = self.block;
        for (local, out) in data.chunks_mut(stride).enumerate() {
            let l = [local % b, (local / b) % b, local / (b * b)];
            let g = std::array::from_fn(|a| lo[a] + l[a] as i64);
            let t = self.point(g);
            positional_factor(
                &self.model,
                self.kind,
                &t,
                &pts,
                &remapped,
                inv_sigma2,
                &mut scratch,
                &mut buf,
            );
            if sign == 1.0 && out.iter().all(|v| v.to_f64() == 0.0) {
                // A fresh point: written, not added (bit-identical to a batch build).
                for (o, v) in out.iter_mut().zip(&buf) {
                    *o = S::from_f64(*v);
                }
            } else {
                for (o, v) in out.iter_mut().zip(&buf) {
                    *o = S::from_f64(o.to_f64() + sign * v);
                }
            }
        }
    }

    /// Adds landmarks (indices `n..n + new.len()` for the selector) and updates the allocated
    /// blocks within the selector's reach of them.
    pub fn add_landmarks<P: LandmarkSelector + ?Sized>(
        &mut self,
        new: &[Point3],
        selector: &P,
    ) -> Result<()> {
        check_landmarks(new)?;
        let start = self.landmarks.len();
        self.landmarks.extend_from_slice(new);
        self.active.resize(self.landmarks.len(), true);
        let ids: Vec<usize> = (start..self.landmarks.len()).collect();
        self.update(&ids, selector, 1.0)
    }

    /// Removes landmarks by index (their contribution is subtracted; later blocks skip them).
    /// The selector must decide as it did when they were added.
    pub fn remove_landmarks<P: LandmarkSelector + ?Sized>(
        &mut self,
        indices: &[usize],
        selector: &P,
    ) -> Result<()> {
        for &i in indices {
            if !self.is_active(i) {
                return Err(FifError::InvalidParameter {
                    what: "landmark index".into(),
                    value: i.to_string(),
                    why: "not an active landmark of this field".into(),
                });
            }
        }
        self.update(indices, selector, -1.0)?;
        for &i in indices {
            self.active[i] = false;
        }
        Ok(())
    }

    fn update<P: LandmarkSelector + ?Sized>(
        &mut self,
        ids: &[usize],
        selector: &P,
        sign: f64,
    ) -> Result<()> {
        let reach = selector.max_distance();
        let keys: Vec<BlockKey> = self
            .block_keys()
            .into_iter()
            .filter(|k| {
                ids.iter()
                    .any(|&i| self.distance_to_block(*k, &self.landmarks[i].coords) <= reach)
            })
            .collect();
        let mut taken: Vec<(BlockKey, Vec<S>)> = keys
            .iter()
            .filter_map(|k| self.blocks.remove(k).map(|d| (*k, d)))
            .collect();
        let this = &*self;
        taken.par_iter_mut().for_each(|(key, data)| {
            this.accumulate_block(*key, ids, selector, sign, data);
        });
        let mut result = Ok(());
        for (key, data) in taken {
            if result.is_ok() {
                result = check_finite_block(key, &data);
            }
            self.blocks.insert(key, data);
        }
        result
    }

    /// This field queried `at` nearest or trilinear.
    pub fn at(&self, at: QueryAt) -> BlockFieldQuery<'_, S> {
        BlockFieldQuery { field: self, at }
    }

    /// The block field over exactly the blocks that cover a dense field's lattice, with the dense
    /// field's origin and resolution: a reference for tests and conversions (landmarks are not
    /// carried over; the factors are).
    pub fn from_dense(dense: &Field<S>, block_size: usize) -> Result<Self> {
        let l = dense.lattice();
        let mut f = Self::new(
            dense.model().clone(),
            dense.kind(),
            l.min,
            l.res,
            block_size,
            dense.sigma(),
        )?;
        let stride = f.stride();
        for k in 0..l.len() {
            let i = l.unflat(k);
            let g = i.map(|v| v as i64);
            let (key, local) = f.split(g);
            let len = block_size.pow(3) * stride;
            let block = f
                .blocks
                .entry(key)
                .or_insert_with(|| vec![S::default(); len]);
            block[local * stride..(local + 1) * stride].copy_from_slice(dense.factors_at(k));
        }
        Ok(f)
    }
}

/// The 8 trilinear corners of cell `c`, x fastest (as the dense lattice orders them).
#[inline(always)]
fn corner(c: [i64; 3], k: usize) -> [i64; 3] {
    [
        c[0] + (k & 1) as i64,
        c[1] + ((k >> 1) & 1) as i64,
        c[2] + ((k >> 2) & 1) as i64,
    ]
}

fn keys_in(lo: [i64; 3], hi: [i64; 3]) -> impl Iterator<Item = BlockKey> {
    (lo[2]..=hi[2]).flat_map(move |z| {
        (lo[1]..=hi[1]).flat_map(move |y| (lo[0]..=hi[0]).map(move |x| [x, y, z]))
    })
}

fn check_finite_block<S: FactorScalar>(key: BlockKey, data: &[S]) -> Result<()> {
    match data.iter().position(|v| !v.to_f64().is_finite()) {
        None => Ok(()),
        Some(i) => Err(FifError::NotFinite {
            what: format!("factor {i} of block {key:?}"),
            value: data[i].to_f64(),
        }),
    }
}

impl<S: FactorScalar> FactorSource<S> for BlockField<S> {
    fn model(&self) -> &VisibilityModel {
        &self.model
    }
    fn kind(&self) -> FactorKind {
        self.kind
    }
    fn nearest_factors(&self, p: &Vector3) -> Result<&[S]> {
        let x = self.coordinate(p)?;
        let g = x.map(|v| (v + 0.5).floor() as i64);
        self.factors_at(g).ok_or_else(|| Self::not_covered(p))
    }
    fn trilinear_factors(&self, p: &Vector3) -> Result<([&[S]; 8], [f64; 8])> {
        let (c, w, _) = self.trilinear_factors_with_gradient(p)?;
        Ok((c, w))
    }
    fn trilinear_factors_with_gradient(
        &self,
        p: &Vector3,
    ) -> Result<super::query::CornerFactors<'_, S>> {
        let (c, f) = self.cell(p)?;
        let inv = 1.0 / self.res;
        let mut corners: [&[S]; 8] = [&[]; 8];
        let mut weight = [0.0; 8];
        let mut d_weight = [Vector3::zeros(); 8];
        for k in 0..8 {
            corners[k] = self
                .factors_at(corner(c, k))
                .ok_or_else(|| Self::not_covered(p))?;
            let bits = [k & 1, (k >> 1) & 1, (k >> 2) & 1];
            let w1: [f64; 3] =
                std::array::from_fn(|a| if bits[a] == 1 { f[a] } else { 1.0 - f[a] });
            let dw1: [f64; 3] = std::array::from_fn(|a| if bits[a] == 1 { inv } else { -inv });
            weight[k] = w1[0] * w1[1] * w1[2];
            d_weight[k] = Vector3::new(
                dw1[0] * w1[1] * w1[2],
                w1[0] * dw1[1] * w1[2],
                w1[0] * w1[1] * dw1[2],
            );
        }
        Ok((corners, weight, d_weight))
    }
}

/// A block field seen through one query mode; implements [`crate::InformationMap`].
#[derive(Debug, Clone, Copy)]
pub struct BlockFieldQuery<'a, S: FactorScalar> {
    /// The field.
    pub field: &'a BlockField<S>,
    /// The query mode.
    pub at: QueryAt,
}

impl_information_map!(BlockFieldQuery);
