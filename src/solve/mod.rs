//! Equilibrium of the chain under loads and tip conditions \[CZ18 §3.2–3.3, §5; design §5–7\].
//!
//! | symbol | identifier |
//! |---|---|
//! | τ = K_θ θ − Jᵀ F | `tangent::joint_residual` |
//! | K = K_θ + K_J + K_F (eq. 17) | `tangent::Tangent` (O(N)), `dense::dense_tangent` (oracle) |
//! | S = J K⁻¹ Jᵀ, K_s (tip stiffness) | `Factor::compliance`, `System::tip_stiffness_with` (`docs/solver.md` §7) |
//! | F (tip wrench), f (pin force), l (effective length) | [`State::reaction`], [`State::length`] |
//! | x* = x₂ + (x₂ − x₁)/3, g* = g₂·exp(⅓ log(g₁⁻¹g₂)) (Richardson on n, 2n) | [`extrapolate`], [`solve_richardson`] |
//! | n(s), m(s) = Σ distal loads moved to p(s), in the section frame | [`SectionWrench`], [`Solution::sections`] (on demand) |
//! | n and extrapolation from a tolerance, e(x) (estimated error) | [`solve_to_tolerance`], [`Resolution::estimated_error`] |

mod arclength;
pub mod base;
mod base_outer;
pub(crate) mod block_tridiagonal;
mod boundary;
mod cold;
pub mod contact;
mod continuation;
mod crossings;
pub(crate) mod dense;
mod descent;
mod driver;
pub(crate) mod energy;
pub mod error;
pub mod estimate;
mod express;
pub(crate) mod loads;
mod newton;
pub mod params;
pub mod problem;
mod prolong;
pub mod report;
pub mod resolution;
pub mod richardson;
mod roll;
pub mod sections;
mod setup;
mod solver;
mod stability;
pub mod start;
mod stretch;
pub(crate) mod structured;
mod system;
pub(crate) mod tangent;
pub(crate) mod tip_stiffness;
mod turns;
pub mod twist;

pub use base::BaseCondition;
pub use contact::{
    solve_free_with_obstacles, solve_with_obstacles, ContactForce, ContactSolution, ContactState,
    SelfPartner, SELF_CONTACT,
};
pub use driver::solve;
pub use error::SolveError;
pub use estimate::{Estimates, ToleranceOn};
pub use params::{LinearSolver, SolveParams};
pub use problem::{LoadFrame, Problem, TipCondition};
pub use prolong::prolong;
pub use report::{Report, Solution, Stability, State};
pub use resolution::{
    solve_to_tolerance, solve_to_tolerance_on, solve_to_tolerance_with, Extrapolation, Resolution,
};
pub use richardson::{extrapolate, solve_richardson, Extrapolated};
pub use sections::{peak_stress, SectionWrench};
pub use solver::Solver;
pub use start::planar_start;
pub use structured::SingularMatrix;
pub use twist::Twisting;

/// **Not API**: the solver's internals and its dense oracle, reachable only for the tests
/// and benchmarks that check them against independent references (the dense Newton matrix
/// entry by entry, the energy and its derivatives, the loads' bookkeeping). They may change
/// or go at any time.
#[doc(hidden)]
pub mod oracle {
    pub use super::contact::{contact_newton_step, set_contact_linear_solver, ContactLinearSolver};
    pub use super::crossings::{load_crossings, Crossing};
    pub use super::dense::{dense_solve, dense_tangent};
    pub use super::energy::{body_derivatives, potential, retract};
    pub use super::loads::{point_velocity_map, LoadState, Loads};
    pub use super::system::{held_tip_residual, held_tip_step};
    pub use super::tangent::{joint_residual, Tangent};
}
