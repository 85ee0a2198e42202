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
//! Loading has two phases: [`parse`] reads and checks the file into plain data,
//! [`insert`](insert()) puts it into a world and hands back every handle;
//! [`load`](load()) and [`load_str`] do both.
//!
//! The module reads top-down in layers; each uses only the layers above it in this table:
//!
//! | layer | files | holds |
//! |---|---|---|
//! | foundations | `error`, `frames` | [`UrdfError`] and the wording of messages; URDF's frame conventions in f64 |
//! | `xml` | `xml` | namespace-aware reading: [`NAMESPACE`], [`XmlSite`], one element's attributes |
//! | `extension` | `extension/` | the rodchain elements as plain data ([`Extension`]) and their readers |
//! | `robot` | `joint_type`, `robot` | what each joint type lets move ([`JointDof`]); the URDF tree in f64 |
//! | `plan` | `plan/` | the robot and its elements checked against each other: plain rod and joint descriptions |
//! | `description` | `description` | [`parse`], phase 1: text → [`UrdfDescription`] |
//! | `scene` | `scene`, `statics` | [`UrdfScene`]: the handles and the joint readouts |
//! | `insert` | `insert/` | [`insert`](insert()), phase 2: the description into a world, [`UrdfLoadOptions`] |
//! | `load` | `load` | [`load`](load()) and [`load_str`]: both phases |

mod description;
pub mod error;
pub mod extension;
mod frames;
mod insert;
mod joint_type;
mod load;
mod plan;
mod robot;
pub mod scene;
mod statics;
mod xml;

pub use description::{parse, UrdfDescription};
pub use error::{UrdfError, XmlSite};
pub use extension::{Extension, NAMESPACE};
pub use insert::{insert, UrdfLoadOptions};
pub use load::{load, load_str};
pub use scene::{within_limits, JointDof, UrdfScene};
