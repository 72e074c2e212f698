//! Any map sampled on a lattice, as a field samples the direct map.

use crate::error::Result;
use crate::field::{Lattice, QueryAt};
use crate::information_map::{FimWithGradient, InformationMap, MetricValue};
use crate::pose::Pose;
use crate::{Matrix6, Vector3};

/// Any map sampled on a lattice with the query's rotation: `Nearest` evaluates it at the nearest
/// lattice point, `Trilinear` interpolates its FIMs at the 8 corners of the cell. For a
/// [`crate::DirectMap`] this is what a built field computes; for the point cloud it is the reference that
/// isolates the visibility model from the discretisation.
#[derive(Debug, Clone, Copy)]
pub struct SampledAt<M> {
    /// The sampled map.
    pub map: M,
    /// The lattice.
    pub lattice: Lattice,
    /// The query mode.
    pub at: QueryAt,
}

impl<M: InformationMap> SampledAt<M> {
    fn corners(&self, pose: &Pose) -> Result<Vec<(Pose, f64, Vector3)>> {
        match self.at {
            QueryAt::Nearest => {
                let i = self.lattice.nearest(&pose.translation)?;
                Ok(vec![(
                    pose.with_translation(self.lattice.point(i)),
                    1.0,
                    Vector3::zeros(),
                )])
            }
            QueryAt::Trilinear => {
                let cell = self.lattice.trilinear(&pose.translation)?;
                Ok((0..8)
                    .map(|c| {
                        let p = self.lattice.point(self.lattice.unflat(cell.index[c]));
                        (pose.with_translation(p), cell.weight[c], cell.d_weight[c])
                    })
                    .collect())
            }
        }
    }
}

impl<M: InformationMap> InformationMap for SampledAt<M> {
    fn provides_fim(&self) -> bool {
        self.map.provides_fim()
    }
    fn fim(&self, pose: &Pose) -> Result<Matrix6> {
        let mut f = Matrix6::zeros();
        for (p, w, _) in self.corners(pose)? {
            if w != 0.0 {
                f += self.map.fim(&p)? * w;
            }
        }
        Ok(f)
    }
    fn fim_with_gradient(&self, pose: &Pose) -> Result<FimWithGradient> {
        let mut out = FimWithGradient {
            fim: Matrix6::zeros(),
            dt_wc: [Matrix6::zeros(); 3],
            dtheta: [Matrix6::zeros(); 3],
        };
        for (p, w, dw) in self.corners(pose)? {
            let g = self.map.fim_with_gradient(&p)?;
            out.fim += g.fim * w;
            for j in 0..3 {
                out.dt_wc[j] += g.fim * dw[j];
                out.dtheta[j] += g.dtheta[j] * w;
            }
        }
        Ok(out)
    }
    fn trace(&self, pose: &Pose) -> Result<f64> {
        let mut t = 0.0;
        for (p, w, _) in self.corners(pose)? {
            if w != 0.0 {
                t += self.map.trace(&p)? * w;
            }
        }
        Ok(t)
    }
    fn trace_with_gradient(&self, pose: &Pose) -> Result<MetricValue> {
        let mut out = MetricValue {
            value: 0.0,
            dt_wc: Vector3::zeros(),
            dtheta: Vector3::zeros(),
        };
        for (p, w, dw) in self.corners(pose)? {
            let g = self.map.trace_with_gradient(&p)?;
            out.value += g.value * w;
            out.dt_wc += dw * g.value;
            out.dtheta += g.dtheta * w;
        }
        Ok(out)
    }
}
