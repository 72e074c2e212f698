//! The Fisher Information Field: positional factors stored at lattice points in one flat,
//! contiguous buffer (Sec. V-A, eqs. `general_info_pif`, `general_trace_pif`).

mod build;
mod lattice;
mod query;

pub use build::BuildOptions;
pub use lattice::{LATTICE_TOLERANCE, Lattice, TrilinearCell};
pub(crate) use query::rotational_theta_jacobian as rotational_theta_jacobian_pub;
pub use query::{FieldQuery, QueryAt};

use serde::{Deserialize, Serialize};

use crate::factor::FactorKind;
use crate::visibility::{VisibilityApprox, VisibilityModel};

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

/// What a field was built from, recorded in its file header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldProvenance {
    /// The landmark predicate used, as [`crate::LandmarkSelector::describe`] says.
    pub selector: String,
    /// Landmarks added minus landmarks removed.
    pub net_landmarks: i64,
}

/// A built Fisher Information Field over a [`Lattice`], owning its visibility model.
#[derive(Debug, Clone)]
pub struct Field<S: FactorScalar = f64> {
    pub(crate) lattice: Lattice,
    pub(crate) model: VisibilityModel,
    pub(crate) kind: FactorKind,
    pub(crate) sigma: f64,
    pub(crate) provenance: FieldProvenance,
    pub(crate) data: Vec<S>,
}

impl<S: FactorScalar> Field<S> {
    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }
    /// The visibility model.
    pub fn model(&self) -> &VisibilityModel {
        &self.model
    }
    /// Information or trace factors.
    pub fn kind(&self) -> FactorKind {
        self.kind
    }
    /// The bearing noise sigma of `I_i = J^T J / sigma^2`.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// Build provenance.
    pub fn provenance(&self) -> &FieldProvenance {
        &self.provenance
    }
    /// Numbers stored per lattice point: `N_v * 21` (information) or `N_v` (trace).
    pub fn stride(&self) -> usize {
        self.model.len() * self.kind.width()
    }
    /// Exact bytes of factor storage per lattice point.
    pub fn bytes_per_point(&self) -> usize {
        self.stride() * S::BYTES
    }
    /// Exact bytes of factor storage of the whole field (the flat buffer's payload).
    pub fn factor_bytes(&self) -> usize {
        self.data.len() * S::BYTES
    }
    /// The raw factors of lattice point `k` (row-major `N_v x width`).
    pub fn factors_at(&self, k: usize) -> &[S] {
        let s = self.stride();
        &self.data[k * s..(k + 1) * s]
    }
    /// The whole flat buffer.
    pub fn data(&self) -> &[S] {
        &self.data
    }
}
