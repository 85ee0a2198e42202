//! The elastic metric of the trust region (`docs/solver.md` §4.1): M is the energy Hessian of
//! the unloaded straight rod in body coordinates, so ‖s‖²_M = Σ_e δφ_eᵀK_e δφ_e + Σ k_ε δε²
//! (to first order) is twice the elastic energy of the step's change of shape. A step is
//! sized by how much it changes the chain's curvature and strains, not by how far each
//! body turns: a rigid turn about the base costs only the first joint's stiffness.

use nalgebra::{Matrix6, SMatrix};

use super::super::block_tridiagonal::BlockTridiagonal;
use super::super::energy::body_coordinates;
use crate::rod::Chain;

/// M for `chain` (δφ_e = ψ_e − ψ_{e−1} at the straight rod, ψ₋₁ = 0).
pub(crate) fn elastic<const D: usize>(chain: &Chain) -> BlockTridiagonal<D> {
    let (k, _) = chain.stiffness();
    let n = chain.segments;
    let coords = body_coordinates(chain.model);
    let mut m = BlockTridiagonal::<D>::zeros(n);
    let joint = |e: usize| -> Matrix6<f64> {
        let mut full = Matrix6::zeros();
        for (i, &c) in coords.iter().enumerate() {
            if c < 3 {
                full[(c, c)] = k[e * D + i];
            }
        }
        full
    };
    let pick =
        |full: &Matrix6<f64>| SMatrix::<f64, D, D>::from_fn(|i, j| full[(coords[i], coords[j])]);
    for e in 0..n {
        let mut diag = joint(e);
        if e + 1 < n {
            diag += joint(e + 1);
        }
        for (i, &c) in coords.iter().enumerate() {
            if c >= 3 {
                diag[(c, c)] = k[e * D + i];
            }
        }
        m.diagonal[e] = pick(&diag);
        if e > 0 {
            m.lower[e] = -pick(&joint(e));
        }
    }
    m
}

/// The first trust radius: the metric norm of bending the whole rod by one radian,
/// √(EI/L) (EI the larger bending stiffness).
pub(crate) fn initial_radius(chain: &Chain) -> f64 {
    let ei = chain
        .rod
        .bending_stiffness_x()
        .max(chain.rod.bending_stiffness_y());
    (ei / chain.length).sqrt()
}
