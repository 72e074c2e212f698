//! The Fisher Information Field: positional factors stored at lattice points in one flat,
//! contiguous buffer (Sec. V-A, eqs. `general_info_pif`, `general_trace_pif`).

mod block;
mod block_compare;
mod block_io;
mod build;
mod lattice;
mod profile;
mod query;

pub use crate::scalar::{FactorScalar, dot};
pub use block::{BlockField, BlockFieldQuery, BlockKey, DEFAULT_BLOCK_SIZE, MAX_BLOCK_SIZE};
pub use block_io::{BLOCK_FILE_MAGIC, BLOCK_FILE_VERSION, BlockHeader};
pub use build::BuildOptions;
pub use lattice::{LATTICE_TOLERANCE, Lattice, TrilinearCell};
pub use profile::{BuildProfile, profile_build};
pub use query::{CornerFactors, FactorSource, FieldQuery, QueryAt};

use serde::{Deserialize, Serialize};

use crate::factor::FactorKind;
use crate::visibility::{VisibilityApprox, VisibilityModel};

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
