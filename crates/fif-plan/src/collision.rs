//! The collision potential of Oleynikova et al. (IROS 2016, RA-L 2018), as used by the paper's
//! trajectory optimisation (Sec. VI-B-2) and the original implementation: with the clearance
//! `d = sdf(p) - r` (the signed distance of the body centre to the nearest obstacle minus the
//! robot radius `r`, negative when the robot's sphere penetrates an obstacle) and the margin `m`,
//!
//! ```text
//! c(d) = -d + m / 2          for d < 0        (penetrating: linear)
//!        (d - m)^2 / (2 m)   for 0 <= d <= m  (inside the margin: quadratic)
//!        0                   for d > m        (free)
//! ```
//!
//! `c` and `c'` are continuous (`c(0) = m / 2`, `c'(0) = -1`, `c(m) = c'(m) = 0`). The original
//! evaluated `sdf` in a Voxblox ESDF; here it is the scene's exact signed distance with its
//! analytic gradient ([`fif_scene::Scene::signed_distance_gradient`]).

use fif_scene::Scene;
use nalgebra::Vector3;

use crate::error::{PlanError, Result};

/// Which branch of the potential a clearance falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// `d < 0`: the robot's sphere penetrates an obstacle.
    Penetrating,
    /// `0 <= d <= m`.
    Margin,
    /// `d > m`.
    Free,
}

/// The collision potential with robot radius `r` and margin `m` (module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionPotential {
    /// Robot radius `r` (m).
    pub robot_radius: f64,
    /// Margin `m` (m), > 0.
    pub margin: f64,
}

impl Default for CollisionPotential {
    /// The original's radius 0.5 m and margin 1.5 m.
    fn default() -> Self {
        Self {
            robot_radius: 0.5,
            margin: 1.5,
        }
    }
}

impl CollisionPotential {
    /// A potential; errors unless `robot_radius >= 0` and `margin > 0` (both finite).
    pub fn new(robot_radius: f64, margin: f64) -> Result<Self> {
        let p = Self {
            robot_radius,
            margin,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<()> {
        if !(self.robot_radius.is_finite() && self.robot_radius >= 0.0) {
            return Err(PlanError::InvalidParameter {
                what: "robot radius".into(),
                value: self.robot_radius.to_string(),
                why: "must be finite and >= 0".into(),
            });
        }
        if !(self.margin.is_finite() && self.margin > 0.0) {
            return Err(PlanError::InvalidParameter {
                what: "collision margin".into(),
                value: self.margin.to_string(),
                why: "must be finite and > 0".into(),
            });
        }
        Ok(())
    }

    /// The branch of the clearance `d`.
    pub fn branch(&self, d: f64) -> Branch {
        if d < 0.0 {
            Branch::Penetrating
        } else if d <= self.margin {
            Branch::Margin
        } else {
            Branch::Free
        }
    }

    /// `c(d)` of the clearance `d = sdf - r`.
    pub fn cost(&self, d: f64) -> f64 {
        let m = self.margin;
        match self.branch(d) {
            Branch::Penetrating => -d + 0.5 * m,
            Branch::Margin => (d - m) * (d - m) / (2.0 * m),
            Branch::Free => 0.0,
        }
    }

    /// `c'(d)`.
    pub fn derivative(&self, d: f64) -> f64 {
        match self.branch(d) {
            Branch::Penetrating => -1.0,
            Branch::Margin => (d - self.margin) / self.margin,
            Branch::Free => 0.0,
        }
    }

    /// The potential at the body centre `p` in `scene` and its gradient with respect to `p`:
    /// `c(sdf(p) - r)` and `c'(sdf(p) - r) grad sdf(p)`. An empty scene costs 0.
    pub fn at(&self, scene: &Scene, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (sdf, grad) = scene.signed_distance_gradient(p);
        if !sdf.is_finite() {
            return (0.0, Vector3::zeros());
        }
        let d = sdf - self.robot_radius;
        (self.cost(d), self.derivative(d) * grad)
    }
}
