#![doc = include_str!("../README.md")]
#![warn(missing_docs, unreachable_pub)]
#![warn(clippy::print_stdout, clippy::allow_attributes_without_reason)]

pub mod contact;
pub mod math;
pub mod rod;
pub mod solve;

#[cfg(feature = "cli")]
pub mod case;
#[cfg(feature = "ecs")]
pub mod ecs;
#[cfg(feature = "rapier")]
pub mod rapier;
#[cfg(feature = "urdf")]
pub mod urdf;

/// `docs/from-rust.md`, compiled and run as a doc test (the README is the crate's page).
#[cfg(doctest)]
#[doc = include_str!("../docs/from-rust.md")]
pub struct FromRustPage;
