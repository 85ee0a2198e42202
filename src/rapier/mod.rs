//! Rod links in rapier3d worlds (feature `rapier`).
//!
//! A [`RodLinkDesc`] joins a base body and a tip body (clamp, pin or guide) or a base body
//! and a free, loaded end. [`Rods::step`] solves every rod's equilibrium under the bodies'
//! current poses (warm-started from the last step), applies the negated end wrenches to the
//! bodies, carries the rod's tangent stiffness implicitly through a joint-motor spring, and
//! steps the world.

pub mod convert;
mod explicit;
mod link;
mod rods;

pub mod split;
mod spring;
mod substeps;

pub use link::{Attachment, Coupling, LinkError, LinkTip, RodLink, RodLinkDesc, RodResolution};
pub use rods::{RodHandle, Rods, StepReport};
