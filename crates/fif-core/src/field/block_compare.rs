//! How far two block fields over the same blocks are apart: the check that an incrementally
//! grown field equals a batch build over the same blocks and landmarks (Sec. VI-C).

use super::{BlockField, FactorScalar};
use crate::error::{FifError, Result};

impl<S: FactorScalar> BlockField<S> {
    /// The largest relative difference between this field's factors and `reference`'s, over
    /// every lattice point of their (identical) block sets: per point, the largest absolute
    /// difference of its factor entries divided by the largest magnitude among `reference`'s
    /// entries at that point (a point where `reference` is all zero compares absolutely).
    /// An error when the two fields hold different blocks or factor layouts.
    pub fn max_relative_difference(&self, reference: &BlockField<S>) -> Result<f64> {
        let keys = self.block_keys();
        if keys != reference.block_keys()
            || self.block_size() != reference.block_size()
            || self.stride() != reference.stride()
        {
            return Err(FifError::InvalidParameter {
                what: "block field comparison".into(),
                value: format!("{} vs {} blocks", keys.len(), reference.n_blocks()),
                why: "the fields must hold the same blocks with the same layout".into(),
            });
        }
        let (b, stride) = (self.block_size() as i64, self.stride());
        let mut worst = 0.0f64;
        for key in keys {
            for local in 0..b * b * b {
                let g = [
                    key[0] * b + local % b,
                    key[1] * b + (local / b) % b,
                    key[2] * b + local / (b * b),
                ];
                let (Some(a), Some(r)) = (self.factors_at(g), reference.factors_at(g)) else {
                    continue;
                };
                debug_assert_eq!(a.len(), stride);
                let scale = r.iter().fold(0.0f64, |m, v| m.max(v.to_f64().abs()));
                let diff = a
                    .iter()
                    .zip(r)
                    .fold(0.0f64, |m, (x, y)| m.max((x.to_f64() - y.to_f64()).abs()));
                let rel = if scale > 0.0 { diff / scale } else { diff };
                worst = worst.max(rel);
            }
        }
        Ok(worst)
    }
}
