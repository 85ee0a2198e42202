//! The rodchain elements of a URDF file, read with roxmltree into plain data.
//!
//! urdf-rs drops every element it does not know, so the same text is read a second time,
//! namespace-aware, for the elements of [`NAMESPACE`]. They sit directly under `<robot>`;
//! the syntax is in `docs/urdf-extension.md`.
//!
//! The `extension` layer of `urdf`, above `xml` (how an element is read) and below `robot`
//! and `plan` (which check the elements against the robot). Each element's type and its
//! reader share a file: `flexible` (with `section` and `tip`), `loop_joint`, `motor`;
//! `document` reads them all.

mod document;
mod flexible;
mod loop_joint;
mod motor;

pub use crate::urdf::xml::NAMESPACE;
pub use document::Extension;
pub use flexible::{FlexibleLink, Tip, TipKind, DEFAULT_SEGMENTS};
pub use loop_joint::{LoopJoint, LoopJointKind};
pub use motor::{Motor, MotorKind};

pub(crate) use document::read_extension;
