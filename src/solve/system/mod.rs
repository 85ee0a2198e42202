//! The four equilibrium problems as residuals r(x) and Newton steps, in the base frame B
//! \[CZ18 eqs. 19–27; design §5–6\].
//!
//! | problem | unknowns x | residual r(x) |
//! |---|---|---|
//! | load | θ | τ = K_θ θ − Jᵀ F(θ) |
//! | pose | θ, F | τ, e = log(g g_t⁻¹)∨ |
//! | pin | θ, f | τ (F = \[p × f; f\]), p − p_t |
//! | guide | θ, F, l | τ, e, z_gᵀ f |
//!
//! The spatial pose error e has Jacobian J + O(|e|), so Newton stays quadratic (design §5).
//! Each step eliminates δθ with Y = K⁻¹\[Jᵀ … τ\] (one O(N) solve with a few right-hand sides)
//! and solves a 3×3, 6×6 or 7×7 system for the reaction and length.

mod block_lu;
mod body;
mod definition;
mod equivalent;
mod eval;
mod kfactor;
pub(crate) mod kkt;
mod predictor;
mod step;

pub use body::{held_tip_residual, held_tip_step};
pub(crate) use definition::{active_components, Kind, System, Target};
pub(crate) use eval::{rows_converged, Eval};
pub(crate) use step::{advance, advance_into, Work};

#[cfg(test)]
mod body_tests;
#[cfg(test)]
mod tests;
