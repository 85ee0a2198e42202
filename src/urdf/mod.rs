//! Flexible links declared in URDF (feature `urdf`), loaded through rapier3d-urdf.
//!
//! A namespaced element, `<rodchain:flexible link="…">` with
//! `xmlns:rodchain="https://rodchain.dev/urdf/1"` on `<robot>`, marks a link as an elastic
//! rod; `<rodchain:loop_joint>` closes loops URDF's tree cannot hold and
//! `<rodchain:motor>` drives a joint. Other URDF tools read the file as before (urdf-rs
//! drops unknown elements). The syntax and the rules are in `docs/urdf-extension.md`.
//!
//! | URDF | rodchain |
//! |---|---|
//! | flexible link's parent joint origin (a `fixed` joint) | [`crate::rapier::RodLinkDesc::base`] |
//! | `<cylinder radius length>` or `<rodchain:section>`, `length` | [`crate::rod::Rod`] |
//! | `youngs_modulus`, `shear_modulus`, `density` | [`crate::rod::Material`] |
//! | `<rodchain:tip type="free/clamp/pin/guide">` | [`crate::rapier::LinkTip`] |
//! | `segments`, `tolerance` | [`crate::rapier::RodResolution`] |
//! | `<rodchain:loop_joint>` | an impulse joint, in [`UrdfScene::joints`] |
//! | `<rodchain:motor>` | a ForceBased motor, in [`UrdfScene::motors`] |
//!
//! Loading has two phases: [`parse`] reads and checks the file into plain data, [`insert`]
//! puts it into a world and hands back every handle; [`load`] and [`load_str`] do both.

pub mod error;
pub mod extension;
mod frames;
mod joint_type;
mod joints;
mod loader;
mod plan;
mod robot;
mod rod_links;
pub mod scene;
mod statics;
mod xml;

pub use error::{UrdfError, XmlSite};
pub use extension::{Extension, NAMESPACE};
pub use loader::{insert, load, load_str, parse, UrdfDescription, UrdfLoadOptions};
pub use scene::{JointDof, UrdfScene};
