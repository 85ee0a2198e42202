//! Equilibrium of the chain under loads and tip conditions [CZ18 §3.2–3.3, §5; design §5–7].

pub mod dense;
pub mod loads;
pub mod structured;
pub mod tangent;

pub use loads::{LoadState, Loads};
pub use structured::SingularMatrix;
pub use tangent::{joint_residual, Tangent};
