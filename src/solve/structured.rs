//! The O(N) solve of K X = R for the block semiseparable Newton matrix of [`Tangent`]
//! [design §6].
//!
//! Row b of K X = R reads D_b x_b + P_bᵀ s_b + R_bᵀ t_b = r_b with the prefix sum
//! s_b = Σ_{j<b} Ξ_j x_j and the suffix sum t_b = Σ_{j>b} H_j x_j. Writing the suffix as
//! t_b = T − u_b − H_b x_b, with u_b = Σ_{j<b} H_j x_j and the unknown total T = Σ_j H_j x_j,
//! leaves only prefix sums: one forward sweep gives every x_b as an affine function of T,
//! x_b = α_b + B_b T, then the 9×9 system (I − Σ_b H_b B_b) T = Σ_b H_b α_b closes it.
//! Cost: O(N·(m + 9)·9) for m right-hand sides.

use nalgebra::{DMatrix, Dyn, Matrix3, OMatrix, U3, U6, U9};
use thiserror::Error;

use super::tangent::Tangent;

/// The Newton matrix (or a block of it) could not be inverted.
#[derive(Clone, Copy, Debug, Error, PartialEq)]
#[error("the Newton matrix is singular at block {block} (the chain is at a bifurcation or the problem is under-constrained)")]
pub struct SingularMatrix {
    /// The block whose pivot failed, or `usize::MAX` for the closing 9×9 system.
    pub block: usize,
}

impl Tangent {
    /// Solves K X = R for X (N × m) in O(N).
    pub fn solve(&self, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
        let m = rhs.ncols();
        let w = m + 9;
        let nb = self.blocks.len();
        let mut coef: Vec<OMatrix<f64, U3, Dyn>> = Vec::with_capacity(nb);
        let mut s = OMatrix::<f64, U6, Dyn>::zeros(w);
        let mut u = OMatrix::<f64, U9, Dyn>::zeros(w);
        for (index, b) in self.blocks.iter().enumerate() {
            let pivot: Matrix3<f64> = b.diag - b.upper_row.transpose() * b.upper_col;
            let inv = pivot
                .try_inverse()
                .filter(|x| x.iter().all(|v| v.is_finite()));
            let inv = inv.ok_or(SingularMatrix { block: index })?;
            let mut r = OMatrix::<f64, U3, Dyn>::zeros(w);
            r.view_mut((0, 0), (b.dim, m))
                .copy_from(&rhs.view((b.start, 0), (b.dim, m)));
            r -= b.lower_row.transpose() * &s;
            r += b.upper_row.transpose() * &u;
            let mut tcols = r.columns_mut(m, 9);
            tcols -= b.upper_row.transpose();
            let x = inv * r;
            s += b.cols * &x;
            u += b.upper_col * &x;
            coef.push(x);
        }
        // (I − U_T) T = U_0
        let closing = nalgebra::SMatrix::<f64, 9, 9>::identity() - u.columns(m, 9);
        let lu = closing.lu();
        let t = lu
            .solve(&u.columns(0, m).into_owned())
            .ok_or(SingularMatrix { block: usize::MAX })?;
        let mut out = DMatrix::zeros(self.size, m);
        for (b, x) in self.blocks.iter().zip(&coef) {
            let xb = x.columns(0, m) + x.columns(m, 9) * &t;
            out.view_mut((b.start, 0), (b.dim, m))
                .copy_from(&xb.rows(0, b.dim));
        }
        if out.iter().all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(SingularMatrix { block: usize::MAX })
        }
    }
}
