//! Contact between the rod and rigid obstacles: the geometry the equilibrium needs
//! \[contact.md\].
//!
//! | symbol | identifier |
//! |---|---|
//! | φ(x), n = ∇φ, ∇²φ (an obstacle's signed distance) | [`Obstacle::proximity`], [`Proximity`] |
//! | r (tube radius), the capsule of element i | [`Tube::radius`], [`Tube::capsule`] |
//! | g_i = φ(x_i) − r (a node's gap) | [`NodeProximity::gap`] |
//!
//! This module knows nalgebra alone, but for its parry3d view (`parry`, feature `parry`);
//! the query of a rapier world lives in `rapier::contact`.

mod cuboid;
mod depth;
mod environment;
mod obstacle;
#[cfg(feature = "parry")]
pub mod parry;
mod polyhedron;
mod revolved;
mod tube;

pub use depth::{allowed_depth, curve_depth, segment_depth, Depth, DEPTH_TOLERANCE};
pub use environment::Environment;
pub use obstacle::{Obstacle, Proximity};
pub use polyhedron::Polyhedron;
pub use tube::{Aabb, NodeProximity, Tube};
