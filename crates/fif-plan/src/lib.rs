//! Perception-aware planning with an information map (Sec. V-B and VI-B of the paper).
//!
//! - [`mount`]: the camera-to-body extrinsic and the pull-back of metric gradients;
//! - [`collision`]: the collision potential on the scene's signed distance (Oleynikova et al.);
//! - [`esdf`]: a voxel ESDF sampled from the analytic signed distance (memory comparison);
//! - [`rrt_star`]: RRT* over `R^3 x SO(2)` with clearance and information-threshold validity;
//! - [`polynomial`]: piecewise polynomial trajectories in the unconstrained formulation of
//!   Richter et al.;
//! - [`flatness`]: the multirotor attitude from acceleration and yaw (differential flatness);
//! - [`lbfgs`]: the L-BFGS minimiser used by the trajectory optimisation;
//! - [`objective`]: the information objective of both planners (map, metric, `ln(det + 2 +
//!   5e-13)`, `eps_FIM`; value, gradient, admission);
//! - [`information_validity`]: RRT*'s state validity (clearance, then information), the
//!   localizable-heading search for starts and goals, and the exact clearance of a path;
//! - [`trajopt`]: trajectory optimisation with dynamic, collision and information costs through
//!   differential flatness.

pub mod collision;
pub mod error;
pub mod esdf;
pub mod flatness;
pub mod information_validity;
pub mod lbfgs;
pub mod mount;
pub mod objective;
pub mod polynomial;
pub mod rrt_star;
pub mod trajopt;

pub use error::{PlanError, Result};
pub use information_validity::{InformationValidity, path_clearance};
pub use mount::CameraMount;
pub use objective::{InformationObjective, LOG_DET_OFFSET, ObjectiveMap, planning_log_det};
