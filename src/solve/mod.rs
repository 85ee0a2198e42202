//! Equilibrium of the chain under loads and tip conditions \[CZ18 §3.2–3.3, §5; design §5–7\].
//!
//! | symbol | identifier |
//! |---|---|
//! | τ = K_θ θ − Jᵀ F | [`joint_residual`] |
//! | K = K_θ + K_J + K_F (eq. 17) | [`Tangent`] (O(N)), [`dense::dense_tangent`] (oracle) |
//! | F (tip wrench), f (pin force), l (effective length) | [`State::reaction`], [`State::length`] |

pub mod block_tridiagonal;
mod boundary;
mod cold;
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
pub mod report;
pub mod resolution;
mod setup;
mod solver;
mod stability;
pub mod structured;
mod system;
pub mod tangent;
mod tip_stiffness;

pub use driver::solve;
pub use error::SolveError;
pub use loads::{LoadState, Loads};
pub use params::{LinearSolver, SolveParams};
pub use problem::{LoadFrame, Problem, TipCondition};
pub use report::{Report, Solution, Stability, State};
pub use resolution::{solve_to_tolerance, Resolution};
pub use solver::Solver;
pub use structured::SingularMatrix;
pub use tangent::{joint_residual, Tangent};
