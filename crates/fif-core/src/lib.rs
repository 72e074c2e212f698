//! # fif-core: the Fisher Information Field
//!
//! A voxel map that answers "how well can a camera at this 6-DoF pose localize against the known
//! landmarks?" in constant time and differentiably (Zhang & Scaramuzza, *Fisher Information Field:
//! an Efficient and Differentiable Map for Perception-aware Planning*). Equation names below
//! (`eq:...`) are the labels of that paper.
//!
//! ## Conventions (stated once, used everywhere)
//! - **Pose** `T_wc` is camera-to-world: `p_w = R_wc p_c + t_wc`. [`Pose`] stores `R_wc` and `t_wc`.
//! - **Camera frame**: x right, y down, z along the optical axis. The optical axis in the world is
//!   `z = R_wc e_3`.
//! - **Quaternions** are Hamilton, written `qw, qx, qy, qz`. A quaternion whose norm differs from 1
//!   by more than [`pose::QUATERNION_NORM_TOLERANCE`] (1e-6) is rejected; otherwise it is divided by
//!   its norm.
//! - **Observation** is the bearing vector `f = p_c / |p_c|`.
//! - **Perturbation** is GLOBAL (left): `T <- Exp(xi) T`, ordered `xi = [delta_t; delta_theta]`
//!   (translation first). Hence the landmark Jacobian is
//!   `J = (I/n - p_c p_c^T / n^3) R_cw [-I, [p_w]x]` (eq. `jac_pose_global`) and the landmark FIM
//!   is `I_i = J^T J / sigma^2` (eq. `fim_gaussian`), sigma = 1 by default. With this choice `I_i`
//!   does not depend on the rotation (eq. `global_fim_eq`).
//! - **Metric gradients** ([`metric`]) are taken with respect to the position `t_wc` (plain
//!   derivative) and the rotation under the same left perturbation `R_wc <- Exp(delta_theta) R_wc`
//!   with `t_wc` held fixed.
//! - **Packed symmetric storage**: a symmetric 6x6 block is stored as its 21 upper-triangle entries,
//!   row-major: `(0,0) (0,1) .. (0,5) (1,1) .. (5,5)` ([`sym6`]).
//! - **Lattice**: a field over the box `[min, max]` with resolution `res` stores factors at the points
//!   `min + k res`, both ends included, `k = 0..n-1` per axis, in one flat buffer indexed
//!   `ix + nx (iy + ny iz)` ([`field::Lattice`]).
//!
//! ## Map
//! - [`fim`]: the landmark FIM and its derivative with respect to the camera position.
//! - [`visibility`]: the exact pinhole visibility (eq. `exact_vis_func`) and the separable
//!   approximations `v ~ v_r(R)^T v_p(t, p)` (eq. `general_vis_approx`): quadratic, polynomial
//!   (eq. `poly_vis_approx`) and GP (eq. `gp_vis_approx`).
//! - [`factor`]: positional information factor (eq. `general_info_pif`) and trace factor
//!   (eq. `general_trace_pif`).
//! - [`field`]: the lattice, the parallel build, nearest and trilinear queries, incremental update.
//! - [`information_map`]: one interface ([`InformationMap`]) over the point cloud, the direct
//!   (grid-free) approximation ([`direct_map`]), the field, and any of them sampled on a lattice
//!   ([`sampled`]); [`map`] gathers them. [`rotational`]: the rotational terms `v_r(z)` and their
//!   derivatives, computed once for all of them.
//! - [`metric`]: det, log det, smallest eigenvalue, trace, with analytic gradients.
//! - [`threshold`], [`potential`]: the information threshold and potential cost (Sec. V-B).
//! - [`io`]: the versioned field file.

pub mod atomic;
pub mod batch;
pub mod camera;
pub mod direct_map;
pub mod error;
pub mod factor;
pub mod fastexp;
pub mod field;
pub mod fim;
pub mod fim_rel_diff;
pub mod hash;
pub mod information_map;
pub mod io;
pub mod lattice_selection;
pub mod limits;
pub mod map;
pub mod metric;
pub mod pointcloud;
pub mod pose;
pub mod potential;
pub mod predicate;
pub mod rotational;
pub mod sampled;
pub mod scalar;
pub mod simd;
pub mod spec;
pub mod stats;
pub mod sym6;
pub mod threshold;
pub mod visibility;

pub use camera::PinholeCamera;
pub use direct_map::DirectMap;
pub use error::FifError;
pub use factor::{FactorKind, GemmPrecision};
pub use field::{Field, Lattice, QueryAt};
pub use information_map::{FimWithGradient, InformationMap};
pub use metric::{Metric, MetricValue};
pub use pointcloud::PointCloudMap;
pub use pose::Pose;
pub use predicate::{AllLandmarks, DistanceRange, LandmarkSelector, ViewCone};
pub use spec::{GP_FOV_TOLERANCE_DEG, ModelSpec, check_gp_camera};
pub use visibility::{
    GpParams, GpVisibility, PolynomialVisibility, VisibilityApprox, VisibilityModel,
};

/// A 3D point in the world frame.
pub type Point3 = nalgebra::Point3<f64>;
/// A 3-vector.
pub type Vector3 = nalgebra::Vector3<f64>;
/// A 6x6 matrix (FIM in the `[delta_t; delta_theta]` order).
pub type Matrix6 = nalgebra::Matrix6<f64>;
