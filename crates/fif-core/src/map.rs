//! The maps behind one interface, gathered in one place for users: the trait and its value types
//! ([`crate::information_map`]), the direct map ([`crate::direct_map`]) and lattice sampling
//! ([`crate::sampled`]). This module only re-exports; nothing in the crate imports it.

pub use crate::direct_map::DirectMap;
pub use crate::information_map::{FimWithGradient, InformationMap, MetricValue};
pub use crate::sampled::SampledAt;
