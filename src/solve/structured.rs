//! The O(N) solve of K X = R for the block semiseparable Newton matrix of [`Tangent`]
//! \[design §6\].
//!
//! Row b of K X = R reads D_b x_b + P_bᵀ s_b + R_bᵀ t_b = r_b with the prefix sum
//! s_b = Σ_{j<b} Ξ_j x_j and the suffix sum t_b = Σ_{j>b} H_j x_j. Writing the suffix as
//! t_b = T − u_b − H_b x_b, with u_b = Σ_{j<b} H_j x_j and the unknown total T = Σ_j H_j x_j,
//! leaves only prefix sums: one forward sweep gives every x_b as an affine function of T,
//! x_b = α_b + B_b T, then the r×r system (I − Σ_b H_b B_b) T = Σ_b H_b α_b closes it.
//!
//! Only the rows of the upper generators that a load makes non-zero take part: r = 0 for a
//! constant tip wrench (a clamped tip), 3 for dead forces or weight, 6 for a follower load,
//! 9 for both. The factorisation (B_b, independent of the right-hand side) costs
//! O(N·r·(6 + r)); each right-hand side then costs one O(N·(6 + r)) sweep.

use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3, Vector6};
use thiserror::Error;

use super::tangent::Tangent;

/// The Newton matrix (or a part of it) could not be inverted: the chain is at a bifurcation
/// or a limit point, or the problem is under-constrained there.
#[derive(Clone, Copy, Debug, Error, PartialEq, Eq)]
pub enum SingularMatrix {
    /// The pivot of one joint block of the O(N) sweep (or of the dense LU) failed.
    #[error("the Newton matrix is singular at joint block {0} (a bifurcation or limit point of the equilibrium path)")]
    Block(usize),
    /// The small closing system of the O(N) sweep is singular.
    #[error("the Newton matrix is singular (its closing low-rank system has no inverse: a bifurcation or limit point of the equilibrium path)")]
    Closing,
    /// The tip compliance seen by the constraint (pose, pin or guide) is singular: the chain
    /// cannot move its tip in some held direction (an inextensible chain held along its axis).
    #[error("the chain cannot move its tip in a held direction here (its tip compliance is singular), so the constraint force along it is indeterminate")]
    Constraint,
}

/// The factored form of K (independent of the right-hand side).
#[derive(Clone, Debug)]
pub struct Factored<'a> {
    tangent: &'a Tangent,
    sweep: Sweep,
}

/// The factorisation at the rank the loads need.
#[derive(Clone, Debug)]
enum Sweep {
    R0(Rank<0>),
    R3(Rank<3>),
    R6(Rank<6>),
    R9(Rank<9>),
}

/// Per block: the pivot inverse, the active rows of the upper generators and the
/// coefficient B_b of the unknown total T; and the LU of the closing system.
#[derive(Clone, Debug)]
struct Rank<const R: usize> {
    pivots: Vec<Matrix3<f64>>,
    upper_row: Vec<SMatrix<f64, R, 3>>,
    upper_col: Vec<SMatrix<f64, R, 3>>,
    coupling: Vec<SMatrix<f64, 3, R>>,
    closing: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl<const R: usize> Rank<R> {
    fn factor(t: &Tangent, rows: [usize; R]) -> Result<Self, SingularMatrix> {
        let nb = t.blocks.len();
        let mut out = Self {
            pivots: Vec::with_capacity(nb),
            upper_row: Vec::with_capacity(nb),
            upper_col: Vec::with_capacity(nb),
            coupling: Vec::with_capacity(nb),
            closing: DMatrix::<f64>::identity(R, R).lu(),
        };
        let mut s1 = SMatrix::<f64, 6, R>::zeros();
        let mut u1 = SMatrix::<f64, R, R>::zeros();
        let eye = SMatrix::<f64, R, R>::identity();
        for (index, b) in t.blocks.iter().enumerate() {
            let ur = SMatrix::<f64, R, 3>::from_fn(|i, j| b.upper_row[(rows[i], j)]);
            let uc = SMatrix::<f64, R, 3>::from_fn(|i, j| b.upper_col[(rows[i], j)]);
            let pivot: Matrix3<f64> = b.diag - ur.transpose() * uc;
            let inv = pivot
                .try_inverse()
                .filter(|x| x.iter().all(|v| v.is_finite()))
                .ok_or(SingularMatrix::Block(index))?;
            // B_b = P⁻¹(−P_bᵀ S₁ − R_bᵀ(I − U₁))
            let bb = inv * (-(b.lower_row.transpose() * s1) - ur.transpose() * (eye - u1));
            s1 += b.cols * bb;
            u1 += uc * bb;
            out.pivots.push(inv);
            out.upper_row.push(ur);
            out.upper_col.push(uc);
            out.coupling.push(bb);
        }
        let closing = DMatrix::from_fn(R, R, |i, j| eye[(i, j)] - u1[(i, j)]).lu();
        if R > 0 && !closing.is_invertible() {
            return Err(SingularMatrix::Closing);
        }
        out.closing = closing;
        Ok(out)
    }

    fn solve_into(
        &self,
        t: &Tangent,
        rhs: &DMatrix<f64>,
        out: &mut DMatrix<f64>,
    ) -> Result<(), SingularMatrix> {
        let mut alpha = vec![Vector3::zeros(); t.blocks.len()];
        for col in 0..rhs.ncols() {
            let (mut s0, mut u0) = (Vector6::zeros(), SVector::<f64, R>::zeros());
            for (i, b) in t.blocks.iter().enumerate() {
                let mut r = Vector3::zeros();
                for k in 0..b.dim {
                    r[k] = rhs[(b.start + k, col)];
                }
                let a = self.pivots[i]
                    * (r - b.lower_row.transpose() * s0 + self.upper_row[i].transpose() * u0);
                s0 += b.cols * a;
                u0 += self.upper_col[i] * a;
                alpha[i] = a;
            }
            let total = if R > 0 {
                let t = self
                    .closing
                    .solve(&DVector::from_column_slice(u0.as_slice()))
                    .ok_or(SingularMatrix::Closing)?;
                SVector::<f64, R>::from_column_slice(t.as_slice())
            } else {
                SVector::<f64, R>::zeros()
            };
            for (i, b) in t.blocks.iter().enumerate() {
                let x = alpha[i] + self.coupling[i] * total;
                for k in 0..b.dim {
                    out[(b.start + k, col)] = x[k];
                }
            }
        }
        Ok(())
    }
}

impl Tangent {
    /// Factors K in O(N·r²): one forward sweep for the T-coefficients B_b.
    pub fn factor(&self) -> Result<Factored<'_>, SingularMatrix> {
        let (follower, dead) = self.upper_parts;
        let sweep = match (follower, dead) {
            (false, false) => Sweep::R0(Rank::factor(self, [])?),
            (false, true) => Sweep::R3(Rank::factor(self, [6, 7, 8])?),
            (true, false) => Sweep::R6(Rank::factor(self, [0, 1, 2, 3, 4, 5])?),
            (true, true) => Sweep::R9(Rank::factor(self, [0, 1, 2, 3, 4, 5, 6, 7, 8])?),
        };
        Ok(Factored {
            tangent: self,
            sweep,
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
        match &self.sweep {
            Sweep::R0(r) => r.solve_into(t, rhs, &mut out)?,
            Sweep::R3(r) => r.solve_into(t, rhs, &mut out)?,
            Sweep::R6(r) => r.solve_into(t, rhs, &mut out)?,
            Sweep::R9(r) => r.solve_into(t, rhs, &mut out)?,
        }
        if out.iter().all(|v| v.is_finite()) {
            Ok(out)
        } else {
            Err(SingularMatrix::Closing)
        }
    }
}
