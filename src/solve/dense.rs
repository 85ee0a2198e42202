//! The plain dense Newton matrix, entry by entry, as in the paper (O(N²) to build, O(N³)
//! to factor): the test oracle and the benchmark baseline for [`Tangent`](super::Tangent).
//!
//! K\[k\]\[j\] = K_θ δ_kj − (∂ξ′_k/∂θ_j)ᵀ F_k − ξ′_kᵀ ∂F_k/∂θ_j  \[CZ18 eqs. 17, 18, 28–31\], with
//! ∂ξ′_k/∂θ_j = ad_{ξ′_j} ξ′_k for j before k (appendix A), the spherical joint's own
//! derivative of J_l(φ), and ∂F_k/∂θ_j summed over each point force (x, w) that loads k and
//! that j moves: \[(Λ(x) ξ′_j) × w; 0\], plus −ad_{ξ′_j}ᵀ F^f for the follower wrench.

use nalgebra::{DMatrix, Vector3};

use super::loads::{point_velocity_map, LoadState, Loads};
use super::structured::SingularMatrix;
use crate::math::se3::{ad, split};
use crate::math::so3;
use crate::rod::chain::Kinematics;
use crate::rod::model::BlockKind;

/// The dense N×N Newton matrix.
pub fn dense_tangent(
    stiffness: &nalgebra::DVector<f64>,
    kin: &Kinematics,
    loads: &Loads,
    state: &LoadState,
) -> DMatrix<f64> {
    let n = stiffness.len();
    let mut k = DMatrix::from_diagonal(stiffness);
    // (block index, element) of every coordinate
    let mut owner = vec![(0usize, 0usize); n];
    for (bi, b) in kin.blocks.iter().enumerate() {
        for i in 0..b.dim() {
            owner[b.start + i] = (bi, b.element);
        }
    }
    let weight = loads.gravity * state.element_mass;
    let tip = kin.tip.position;
    for row in 0..n {
        let (brow, erow) = owner[row];
        let xi_k = kin.columns[row];
        let (w_k, _) = split(&xi_k);
        let f_k = state.joint_wrench(erow);
        for col in 0..n {
            let (bcol, ecol) = owner[col];
            let xi_j = kin.columns[col];
            // K_J: −(ad_{ξ′_j} ξ′_k)ᵀ F_k for joints j proximal to k
            if bcol < brow {
                k[(row, col)] -= (ad(&xi_j) * xi_k).dot(&f_k);
            }
            // K_F, dead point forces: −ω′_k · ((Λ(x) ξ′_j) × w)
            let mut df = Vector3::zeros();
            df += (point_velocity_map(&tip) * xi_j).cross(&loads.tip_force);
            for (i, frame) in kin.joint_frames.iter().enumerate() {
                if i > erow && i > ecol {
                    df += (point_velocity_map(&frame.position) * xi_j).cross(&weight);
                }
            }
            k[(row, col)] -= w_k.dot(&df);
            // K_F, follower: ∂F^f/∂θ_j = −ad_{ξ′_j}ᵀ F^f
            k[(row, col)] += xi_k.dot(&(ad(&xi_j).transpose() * state.follower));
        }
    }
    // K_J inside each spherical joint: −∂(J_l(φ)ᵀ μ)/∂φ
    for b in &kin.blocks {
        if b.kind == BlockKind::Spherical {
            let frame = &kin.joint_frames[b.element];
            let (m, f) = split(&state.joint_wrench(b.element));
            let mu = frame.rotation.transpose() * (m - frame.position.cross(&f));
            let d = so3::left_jacobian_t_derivative(&kin.rotation_vectors[b.element], &mu);
            for i in 0..3 {
                for j in 0..3 {
                    k[(b.start + i, b.start + j)] -= d[(i, j)];
                }
            }
        }
    }
    k
}

/// Solves K X = R by dense LU with partial pivoting.
pub fn dense_solve(k: &DMatrix<f64>, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
    let x = k.clone().lu().solve(rhs).ok_or(SingularMatrix::Block(0))?;
    if x.iter().all(|v| v.is_finite()) {
        Ok(x)
    } else {
        Err(SingularMatrix::Block(0))
    }
}
