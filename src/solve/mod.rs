//! Equilibrium of the chain under loads and tip conditions \[CZ18 §3.2–3.3, §5; design §5–7\].
//!
//! | symbol | identifier |
//! |---|---|
//! | τ = K_θ θ − Jᵀ F | [`joint_residual`] |
//! | K = K_θ + K_J + K_F (eq. 17) | [`Tangent`] (O(N)), [`dense::dense_tangent`] (oracle) |
//! | F (tip wrench), f (pin force), l (effective length) | [`State::reaction`], [`State::length`] |
//! | x* = x₂ + (x₂ − x₁)/3, g* = g₂·exp(⅓ log(g₁⁻¹g₂)) (Richardson on n, 2n) | [`extrapolate`], [`solve_richardson`] |
//! | n and extrapolation from a tolerance, e(x) (estimated error) | [`solve_to_tolerance`], [`Resolution::estimated_error`] |

pub mod block_tridiagonal;
mod boundary;
mod cold;
pub mod contact;
mod continuation;
pub mod dense;
mod descent;
mod driver;
pub mod energy;
pub mod error;
mod express;
pub mod loads;
mod newton;
pub mod params;
pub mod problem;
mod prolong;
pub mod report;
pub mod resolution;
pub mod richardson;
mod setup;
mod solver;
mod stability;
pub mod structured;
mod system;
pub mod tangent;
mod tip_stiffness;

pub use contact::{solve_with_obstacles, ContactForce, ContactSolution, ContactState};
pub use driver::solve;
pub use error::SolveError;
pub use loads::{LoadState, Loads};
pub use params::{LinearSolver, SolveParams};
pub use problem::{LoadFrame, Problem, TipCondition};
pub use prolong::prolong;
pub use report::{Report, Solution, Stability, State};
pub use resolution::{solve_to_tolerance, solve_to_tolerance_with, Extrapolation, Resolution};
pub use richardson::{extrapolate, solve_richardson, Extrapolated};
pub use solver::Solver;
pub use structured::SingularMatrix;
pub use tangent::{joint_residual, Tangent};
