//! The scalar a field stores its factors in, and the dot product of stored factors with `f64`
//! weights (a leaf module: used by the factor computation and the field alike).

/// The scalar a field stores its factors in: `f64` (default) or `f32` (half the memory).
pub trait FactorScalar: Copy + Send + Sync + Default + 'static + std::fmt::Debug {
    /// Name recorded in field files: `f64` or `f32`.
    const NAME: &'static str;
    /// Size in bytes.
    const BYTES: usize;
    /// Widen.
    fn to_f64(self) -> f64;
    /// Narrow (round to nearest).
    fn from_f64(v: f64) -> Self;
    /// Little-endian bytes.
    fn write_le(self, out: &mut Vec<u8>);
    /// From little-endian bytes (`BYTES` long).
    fn read_le(b: &[u8]) -> Self;
}

impl FactorScalar for f64 {
    const NAME: &'static str = "f64";
    const BYTES: usize = 8;
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v
    }
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn read_le(b: &[u8]) -> Self {
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        f64::from_le_bytes(a)
    }
}

impl FactorScalar for f32 {
    const NAME: &'static str = "f32";
    const BYTES: usize = 4;
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn read_le(b: &[u8]) -> Self {
        let mut a = [0u8; 4];
        a.copy_from_slice(b);
        f32::from_le_bytes(a)
    }
}

/// `sum_i a_i b_i` with four independent partial sums in a fixed order (a single running sum is
/// bound by the add latency); deterministic.
#[inline(always)]
pub fn dot<S: FactorScalar>(a: &[S], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let chunks = n / 4;
    for i in 0..chunks {
        for l in 0..4 {
            acc[l] += a[4 * i + l].to_f64() * b[4 * i + l];
        }
    }
    for i in 4 * chunks..n {
        acc[i % 4] += a[i].to_f64() * b[i];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}
