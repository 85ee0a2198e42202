//! The rod and its discretisation into principal-axes elements \[CZ18 §2–3\].
//!
//! | symbol | identifier |
//! |---|---|
//! | E, G, ρ | [`Material::youngs_modulus`], [`Material::shear_modulus`], [`Material::density`] |
//! | A, I_xx, I_yy, I_zz | [`Section::area`], [`Section::ixx`], [`Section::iyy`], [`Section::izz`] |
//! | C_i (segment compliance, eq. 7) | [`compliance::segment_compliance`] |
//! | {P}, t_i, c_i (eqs. 3–6) | [`compliance::PrincipalAxes`] |
//! | σ = N/A + M_x y/I_xx − M_y x/I_yy, τ, σ_vM (at recovery points) | [`StressModel::stress_at`], [`SectionShape::recovery_point`] |
//! | n, δ = l/n | [`Chain::segments`], [`Chain::segment_length`] |
//! | θ (joint coordinates) | `q` in [`Chain::forward`] |
//! | ξ′_k (current joint twists, eq. 16) | [`Kinematics::columns`] |

pub mod chain;
pub mod compliance;
pub mod model;
pub mod section;
pub mod shape;
pub mod stress;

pub use chain::{Chain, Kinematics};
pub use model::{BlockKind, ElementModel};
pub use section::{Material, Rod, Section};
pub use shape::{saint_venant, RecoveryPoint, SectionShape};
pub use stress::{PointStress, StressModel, StressPeak};
