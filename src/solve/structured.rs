//! The O(N) solve of K X = R for the block semiseparable Newton matrix of [`Tangent`]
//! [design §6].
//!
//! Row b of K X = R reads D_b x_b + P_bᵀ s_b + R_bᵀ t_b = r_b with the prefix sum
//! s_b = Σ_{j<b} Ξ_j x_j and the suffix sum t_b = Σ_{j>b} H_j x_j. Writing the suffix as
//! t_b = T − u_b − H_b x_b, with u_b = Σ_{j<b} H_j x_j and the unknown total T = Σ_j H_j x_j,
//! leaves only prefix sums: one forward sweep gives every x_b as an affine function of T,
//! x_b = α_b + B_b T, then the 9×9 system (I − Σ_b H_b B_b) T = Σ_b H_b α_b closes it.
//! Cost: O(N·(m + 9)·9) for m right-hand sides.

use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector3, Vector6, U9};
use thiserror::Error;

use super::tangent::Tangent;

/// The Newton matrix (or a block of it) could not be inverted.
#[derive(Clone, Copy, Debug, Error, PartialEq)]
#[error("the Newton matrix is singular at block {block} (the chain is at a bifurcation or the problem is under-constrained)")]
pub struct SingularMatrix {
    /// The block whose pivot failed, or `usize::MAX` for the closing 9×9 system.
    pub block: usize,
}

/// The factored form of K: per block, the pivot inverse and the coefficient B_b of the
/// unknown total T, and the LU of the closing 9×9 system. Independent of the right-hand side.
#[derive(Clone, Debug)]
pub struct Factored<'a> {
    tangent: &'a Tangent,
    pivots: Vec<Matrix3<f64>>,
    coupling: Vec<SMatrix<f64, 3, 9>>,
    closing: nalgebra::LU<f64, U9, U9>,
}

impl Tangent {
    /// Factors K in O(N): one forward sweep for the T-coefficients B_b.
    pub fn factor(&self) -> Result<Factored<'_>, SingularMatrix> {
        let nb = self.blocks.len();
        let mut pivots = Vec::with_capacity(nb);
        let mut coupling = Vec::with_capacity(nb);
        let mut s1 = SMatrix::<f64, 6, 9>::zeros();
        let mut u1 = SMatrix::<f64, 9, 9>::zeros();
        let eye = SMatrix::<f64, 9, 9>::identity();
        for (index, b) in self.blocks.iter().enumerate() {
            let pivot: Matrix3<f64> = b.diag - b.upper_row.transpose() * b.upper_col;
            let inv = pivot
                .try_inverse()
                .filter(|x| x.iter().all(|v| v.is_finite()))
                .ok_or(SingularMatrix { block: index })?;
            // B_b = P⁻¹(−P_bᵀ S₁ − R_bᵀ(I − U₁))
            let bb = inv * (-(b.lower_row.transpose() * s1) - b.upper_row.transpose() * (eye - u1));
            s1 += b.cols * bb;
            u1 += b.upper_col * bb;
            pivots.push(inv);
            coupling.push(bb);
        }
        let closing = (eye - u1).lu();
        if !closing.is_invertible() {
            return Err(SingularMatrix { block: usize::MAX });
        }
        Ok(Factored {
            tangent: self,
            pivots,
            coupling,
            closing,
        })
    }

    /// Solves K X = R for X (N × m) in O(N).
    pub fn solve(&self, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
        self.factor()?.solve(rhs)
    }
}

impl Factored<'_> {
    /// Solves K X = R for the factored K, one O(N) sweep per column.
    pub fn solve(&self, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
        let t = self.tangent;
        let mut out = DMatrix::zeros(t.size, rhs.ncols());
        let mut alpha = vec![Vector3::zeros(); t.blocks.len()];
        for col in 0..rhs.ncols() {
            let (mut s0, mut u0) = (Vector6::zeros(), SVector::<f64, 9>::zeros());
            for (i, b) in t.blocks.iter().enumerate() {
                let mut r = Vector3::zeros();
                for k in 0..b.dim {
                    r[k] = rhs[(b.start + k, col)];
                }
                let a = self.pivots[i]
                    * (r - b.lower_row.transpose() * s0 + b.upper_row.transpose() * u0);
                s0 += b.cols * a;
                u0 += b.upper_col * a;
                alpha[i] = a;
            }
            let total = self
                .closing
                .solve(&u0)
                .ok_or(SingularMatrix { block: usize::MAX })?;
            for (i, b) in t.blocks.iter().enumerate() {
                let x = alpha[i] + self.coupling[i] * total;
                for k in 0..b.dim {
                    out[(b.start + k, col)] = x[k];
                }
            }
        }
        if out.iter().all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(SingularMatrix { block: usize::MAX })
        }
    }
}
