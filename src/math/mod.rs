//! Screw algebra on SO(3) and SE(3), in `f64` with nalgebra static types.
//!
//! | symbol | identifier |
//! |---|---|
//! | φ̂ (hat of a 3-vector) | [`so3::hat`] |
//! | exp, log on SO(3) | [`so3::exp`], [`so3::log`] |
//! | J_l(φ), J_l⁻¹(φ) (left Jacobians of SO(3)) | [`so3::left_jacobian`], [`so3::left_jacobian_inv`] |
//! | ξ = \[ω; v\] | [`Twist`] |
//! | F = \[m; f\] | [`Wrench`] |
//! | Ad_g, Ad_g⁻ᵀ, ad_ξ | [`adjoint`], [`coadjoint_inv_t`], [`ad`] |
//!
//! Conventions follow Murray, Li & Sastry (1994) and the paper \[CZ18\]: twists are angular
//! first, wrenches moment first, and a twist ξ and a wrench F pair as ξᵀF (power).

pub mod se3;
pub mod so3;

pub use se3::{ad, adjoint, coadjoint_inv_t, exp, log, Twist, Wrench};
