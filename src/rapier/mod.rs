//! Rod links in rapier3d worlds (feature `rapier`).
//!
//! A rod link joins a base body and a tip body (clamp, pin or guide) or a base body and a
//! free, loaded end: build one with [`RodLinkBuilder`] (or give a plain [`RodLinkDesc`]) and
//! [`Rods::insert`] it. [`Rods::step`] solves every rod's equilibrium under the bodies'
//! current poses (warm-started from the last step), applies the negated end wrenches to the
//! bodies, carries the rod's tangent stiffness implicitly through joint-motor springs, and
//! steps the world (`docs/coupling.md`).
//!
//! | file | holds |
//! |---|---|
//! | `builder` | [`RodLinkBuilder`] |
//! | `link` | the plain description ([`RodLinkDesc`], [`LinkTip`], [`Attachment`]) and a link's state ([`RodLink`]) |
//! | `handle` | generational [`RodHandle`]s |
//! | `problem` | the equilibrium problem a link poses at the world's poses |
//! | `rods` | [`Rods`]: insert, get, remove |
//! | `update` | one step: read poses, solve, apply, springs, substeps |
//! | `split`, `spring`, `explicit`, `substeps` | the coupling |
//! | `rider` | [`Riders`]: a body one rod holds from another dynamic body, condensed into it by a fixed joint |
//! | `awake` | the bodies a motor drives kept awake through a step |
//! | `mass` | the rod's mass lumped into its end bodies; [`QuasiStatic`], whether the quasi-static rod holds |
//! | `shape` | [`RodShape`], the deformed rod with its material frames |
//! | `contact` | the colliders near a rod, as obstacles ([`contact::nearby`]) |
//! | `collide` | a colliding rod's step: its obstacles, warm contact state, reactions on the touched bodies |
//! | `convert` | rapier's f32 types and nalgebra's f64 (re-exported from `contact::parry`) |

mod awake;
mod builder;
mod collide;
pub mod contact;
pub mod convert;
mod error;
mod explicit;
mod handle;
mod integrate;
mod link;
mod mass;
mod parallel;
mod problem;
mod rider;
mod rods;
mod shape;
pub mod split;
mod spring;
mod substeps;
mod update;

pub use builder::{IntoRodLink, RodLinkBuilder};
pub use error::{LinkError, StepError};
pub use handle::RodHandle;
pub use link::{
    Attachment, Coupling, LinkTip, RodContact, RodLink, RodLinkDesc, RodResolution, WorldContact,
};
pub use mass::QuasiStatic;
pub use rider::Riders;
pub use rods::{Rods, StepReport};
pub use shape::RodShape;

/// Whether an impulse joint is one of those [`Rods`] inserts (not a joint of the
/// mechanism): a spring that carries a rod's stiffness, or the fixed joint of a condensed
/// rider ([`Riders::Condensed`]).
pub fn is_rod_spring(joint: &rapier3d::prelude::ImpulseJoint) -> bool {
    spring::is_rods_joint(joint.data.user_data)
}
