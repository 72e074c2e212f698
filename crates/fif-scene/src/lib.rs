//! Analytic box scenes for the Fisher Information Field reimplementation.
//!
//! * [`Aabb`]: axis-aligned boxes with exact slab ray intersection and an exact signed
//!   distance with analytic gradient.
//! * [`Scene`]: a flat list of solid boxes (plus a small BVH) with per-face procedural
//!   [`Texture`]s, ray casting ([`Scene::cast_ray`]), signed distance
//!   ([`Scene::signed_distance_gradient`]) and procedural builders ([`Scene::warehouse`],
//!   [`Scene::room`]); the warehouse in two conditions ([`Condition`]: `dense`, `paper-like`,
//!   [`Scene::warehouse_with`], module [`warehouse`]) and a paper-like survey ([`survey()`]).
//!
//! Conventions: world frame z up, metres.

pub mod geometry;
pub mod occlusion;
pub mod scene;
pub mod survey;
pub mod texture;
pub mod warehouse;

pub use geometry::{Aabb, BoxEntry, Vec3, face_axes};
pub use occlusion::LineOfSight;
pub use scene::{Hit, Scene, SceneBuilder, SurfaceId};
pub use survey::{SurveyConfig, SurveyView, survey, survey_poses};
pub use texture::{Texture, TextureKind, fbm, value_noise};
pub use warehouse::{Condition, PaperLikeParams, WAREHOUSE_INTERIOR};
