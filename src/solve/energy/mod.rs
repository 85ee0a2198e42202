//! The chain's potential energy in body coordinates: its gradient, its block-tridiagonal
//! Hessian and the tip's constraint Jacobian (`docs/solver.md` §2).
//!
//! | symbol | identifier |
//! |---|---|
//! | E(θ) = ½ θᵀK_θθ − W(θ) | [`potential`] |
//! | θ ⊕ (ψ, ε) | [`retract`] |
//! | g_ψ = Tᵀτ, H_ψ | [`BodyDerivatives`] |
//! | A = ∂(tip rotation, tip position)/∂(ψ, ε) | [`BodyDerivatives::tip_jacobian`] |
//!
//! The dense forms here are for tests and inspection; the solver works on the block form.

mod assemble;
pub(crate) mod joint;
mod retract;

pub(crate) use assemble::{
    add_rotation_block, assemble_hessian, body_coordinates, body_gradient, tip_jacobian,
};
pub(crate) use retract::{potential_energy, retract_into};

use nalgebra::{DMatrix, DVector};

use super::block_tridiagonal::{BlockTridiagonal, Factor, Inertia};
use super::loads::{LoadState, Loads};
use super::tangent::joint_residual;
use crate::rod::Chain;

/// Runs `$body` with the const `$d` set to a model's coordinates per element.
macro_rules! with_block_size {
    ($model:expr, $d:ident => $body:expr) => {
        match $model.dofs() {
            1 => {
                const $d: usize = 1;
                $body
            }
            2 => {
                const $d: usize = 2;
                $body
            }
            3 => {
                const $d: usize = 3;
                $body
            }
            4 => {
                const $d: usize = 4;
                $body
            }
            _ => {
                const $d: usize = 6;
                $body
            }
        }
    };
}
pub(crate) use with_block_size;

/// The energy and its first two derivatives in body coordinates at one configuration.
#[derive(Clone, Debug)]
pub struct BodyDerivatives {
    /// E, the potential energy (see [`potential`]) \[J\].
    pub energy: f64,
    /// g_ψ = ∂E/∂(ψ, ε), in the layout of the joint coordinates.
    pub gradient: DVector<f64>,
    /// H_ψ = ∂²E/∂(ψ, ε)², block tridiagonal, as a dense matrix.
    pub hessian: DMatrix<f64>,
    /// 6 × N: rows 0–2 the tip rotation in the tip frame, rows 3–5 the tip position in B.
    pub tip_jacobian: DMatrix<f64>,
    /// The inertia of H_ψ from its block LDLᵀ factorisation.
    pub inertia: Inertia,
}

/// E(q): ½ qᵀK_θq minus the work of the loads that derive from a potential (dead tip force,
/// weight, and a planar chain's tip couple about y) from the straight rod.
pub fn potential(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> f64 {
    let (stiffness, _) = chain.stiffness();
    let kin = chain.forward(q);
    potential_energy(chain, &kin, &stiffness, q, loads)
}

/// q ⊕ step: the joint coordinates after turning body e by exp(ψ̂_e) on the right and
/// adding ε_e to its strains, for every e.
pub fn retract(chain: &Chain, q: &DVector<f64>, step: &DVector<f64>) -> DVector<f64> {
    let mut out = q.clone();
    retract_into(chain.model, q, step, &mut out);
    out
}

/// The energy, gradient, Hessian and tip Jacobian in body coordinates at q, under the
/// force parts of `loads` (couples enter the energy and gradient of a planar chain only).
pub fn body_derivatives(chain: &Chain, loads: &Loads, q: &DVector<f64>) -> BodyDerivatives {
    let (stiffness, _) = chain.stiffness();
    let kin = chain.forward(q);
    let state = LoadState::new(loads, &kin, chain.segment_length());
    let tau = joint_residual(&stiffness, q, &kin, &state);
    let mut gradient = DVector::zeros(q.len());
    body_gradient(chain.model, q, &tau, &mut gradient);
    let energy = potential_energy(chain, &kin, &stiffness, q, loads);
    with_block_size!(chain.model, D => {
        let mut h = BlockTridiagonal::<D>::zeros(chain.segments);
        assemble_hessian::<D>(chain, &kin, &stiffness, &state, q, &mut h);
        let mut jac = Vec::new();
        tip_jacobian::<D>(chain, &kin, q, &mut jac);
        let mut a = DMatrix::zeros(6, q.len());
        for (e, block) in jac.iter().enumerate() {
            a.fixed_view_mut::<6, D>(0, e * D).copy_from(block);
        }
        let mut factor = Factor::<D>::default();
        h.factor_into(0.0, None, &mut factor);
        BodyDerivatives {
            energy,
            gradient,
            hessian: h.to_dense(),
            tip_jacobian: a,
            inertia: factor.inertia,
        }
    })
}
