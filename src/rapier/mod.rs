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

/// Whether an impulse joint is one of the springs [`Rods`] inserts to carry a rod's
/// stiffness (not a joint of the mechanism).
pub fn is_rod_spring(joint: &rapier3d::prelude::ImpulseJoint) -> bool {
    joint.data.user_data == spring::SPRING_TAG
}
