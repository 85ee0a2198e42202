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

use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x6, Matrix6, SMatrix, SVector, Vector3, Vector6};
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

/// The factored form of K (independent of the right-hand side), borrowing the generators.
#[derive(Clone, Debug)]
pub struct Factored<'a> {
    tangent: &'a Tangent,
    factor: Factor,
}

/// The factorisation of a [`Tangent`] in storage of its own, refactored in place (no
/// allocation once it has held a factorisation of this size and rank): what a
/// [`crate::solve::Solver`] keeps between Newton steps and engine steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct Factor {
    sweep: Option<Sweep>,
    /// The sweep's α_b, one per block (scratch of [`Factor::solve_into`]).
    alpha: Vec<Vector3<f64>>,
}

/// The factorisation at the rank the loads need.
#[allow(
    clippy::large_enum_variant,
    reason = "one per solver, refactored in place: its size is not worth a box (an allocation)"
)]
#[derive(Clone, Debug)]
enum Sweep {
    R0(Rank<0>),
    R3(Rank<3>),
    R6(Rank<6>),
    R9(Rank<9>),
}

/// Per block: the pivot inverse, the active rows of the upper generators and the
/// coefficient B_b of the unknown total T; and the inverse of the closing system.
#[derive(Clone, Debug)]
struct Rank<const R: usize> {
    pivots: Vec<Matrix3<f64>>,
    upper_row: Vec<SMatrix<f64, R, 3>>,
    upper_col: Vec<SMatrix<f64, R, 3>>,
    coupling: Vec<SMatrix<f64, 3, R>>,
    closing: SMatrix<f64, R, R>,
    /// Σ_b Ξ_b B_b: how J x depends on the unknown total T.
    reach: SMatrix<f64, 6, R>,
    /// The compliance sweep's α_b for the right-hand sides Jᵀ (3 × 6 per block) and its
    /// total T = (I − Σ H_b B_b)⁻¹ Σ H_b α_b (R × 6): K⁻¹Jᵀw = α_b w + B_b T w without a
    /// sweep (empty until [`Rank::compliance`] has run on this factorisation).
    jt_alpha: Vec<Matrix3x6<f64>>,
    jt_total: SMatrix<f64, R, 6>,
}

impl<const R: usize> Default for Rank<R> {
    fn default() -> Self {
        Self {
            pivots: Vec::new(),
            upper_row: Vec::new(),
            upper_col: Vec::new(),
            coupling: Vec::new(),
            closing: SMatrix::identity(),
            reach: SMatrix::zeros(),
            jt_alpha: Vec::new(),
            jt_total: SMatrix::zeros(),
        }
    }
}

impl<const R: usize> Rank<R> {
    /// Factors `t` into `self`, reusing its storage.
    fn factor_into(&mut self, t: &Tangent, rows: [usize; R]) -> Result<(), SingularMatrix> {
        self.pivots.clear();
        self.upper_row.clear();
        self.upper_col.clear();
        self.coupling.clear();
        self.jt_alpha.clear();
        let mut s1 = SMatrix::<f64, 6, R>::zeros();
        let mut u1 = SMatrix::<f64, R, R>::zeros();
        let eye = SMatrix::<f64, R, R>::identity();
        for (index, b) in t.blocks.iter().enumerate() {
            let ur = SMatrix::<f64, R, 3>::from_fn(|i, j| b.upper_row[(rows[i], j)]);
            let uc = SMatrix::<f64, R, 3>::from_fn(|i, j| b.upper_col[(rows[i], j)]);
            if b.dim == 1 {
                // a scalar joint (a planar chain's, an axial strain): the 3 × 3 pivot is
                // diag(p, 1, 1) and B_b has one non-zero row, so only column 0 takes part
                let (urc, ucc) = (ur.column(0), uc.column(0));
                let p = b.diag[(0, 0)] - urc.dot(&ucc);
                let inv = 1.0 / p;
                if p == 0.0 || !inv.is_finite() {
                    return Err(SingularMatrix::Block(index));
                }
                let row = (-(b.lower_row.column(0).transpose() * s1)
                    - urc.transpose() * (eye - u1))
                    * inv;
                s1 += b.cols.column(0) * row;
                u1 += ucc * row;
                let mut bb = SMatrix::<f64, 3, R>::zeros();
                bb.set_row(0, &row);
                self.pivots
                    .push(Matrix3::new(inv, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0));
                self.upper_row.push(ur);
                self.upper_col.push(uc);
                self.coupling.push(bb);
                continue;
            }
            let pivot: Matrix3<f64> = b.diag - ur.transpose() * uc;
            let inv = pivot
                .try_inverse()
                .filter(|x| x.iter().all(|v| v.is_finite()))
                .ok_or(SingularMatrix::Block(index))?;
            // B_b = P⁻¹(−P_bᵀ S₁ − R_bᵀ(I − U₁))
            let bb = inv * (-(b.lower_row.transpose() * s1) - ur.transpose() * (eye - u1));
            s1 += b.cols * bb;
            u1 += uc * bb;
            self.pivots.push(inv);
            self.upper_row.push(ur);
            self.upper_col.push(uc);
            self.coupling.push(bb);
        }
        self.reach = s1;
        self.closing = (eye - u1)
            .try_inverse()
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or(SingularMatrix::Closing)?;
        Ok(())
    }

    fn solve_into(
        &self,
        t: &Tangent,
        rhs: &DMatrix<f64>,
        out: &mut DMatrix<f64>,
        alpha: &mut Vec<Vector3<f64>>,
    ) {
        alpha.clear();
        alpha.resize(t.blocks.len(), Vector3::zeros());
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
            let total: SVector<f64, R> = self.closing * u0;
            for (i, b) in t.blocks.iter().enumerate() {
                let x = alpha[i] + self.coupling[i] * total;
                for k in 0..b.dim {
                    out[(b.start + k, col)] = x[k];
                }
            }
        }
    }
}

impl<const R: usize> Rank<R> {
    /// x = K⁻¹r for one right-hand side, and J x = Σ_b Ξ_b x_b (the tip twist it makes).
    fn solve_vector(
        &self,
        t: &Tangent,
        rhs: &[f64],
        out: &mut [f64],
        alpha: &mut Vec<Vector3<f64>>,
    ) -> Vector6<f64> {
        alpha.clear();
        let (mut s0, mut u0) = (Vector6::zeros(), SVector::<f64, R>::zeros());
        for (i, b) in t.blocks.iter().enumerate() {
            if b.dim == 1 {
                // a scalar joint: row 0 alone (see `factor_into`)
                let a = self.pivots[i][(0, 0)]
                    * (rhs[b.start] - b.lower_row.column(0).dot(&s0)
                        + self.upper_row[i].column(0).dot(&u0));
                s0 += b.cols.column(0) * a;
                u0 += self.upper_col[i].column(0) * a;
                alpha.push(Vector3::new(a, 0.0, 0.0));
                continue;
            }
            let mut r = Vector3::zeros();
            r.rows_mut(0, b.dim)
                .copy_from_slice(&rhs[b.start..b.start + b.dim]);
            let a = self.pivots[i]
                * (r - b.lower_row.transpose() * s0 + self.upper_row[i].transpose() * u0);
            s0 += b.cols * a;
            u0 += self.upper_col[i] * a;
            alpha.push(a);
        }
        let total: SVector<f64, R> = self.closing * u0;
        for (i, b) in t.blocks.iter().enumerate() {
            if b.dim == 1 {
                out[b.start] = alpha[i][0] + self.coupling[i].row(0).dot(&total.transpose());
                continue;
            }
            let x = alpha[i] + self.coupling[i] * total;
            out[b.start..b.start + b.dim].copy_from_slice(&x.as_slice()[..b.dim]);
        }
        s0 + self.reach * total
    }

    /// S = J K⁻¹ Jᵀ (6 × 6) in one sweep of 3 × 6 blocks: the right-hand sides are Jᵀ = Ξ
    /// itself, block b's rows Ξ_bᵀ, and S = Σ_b Ξ_b X_b is the sweep's last prefix sum
    /// plus (Σ_b Ξ_b B_b) T; K⁻¹Jᵀ itself is never stored.
    ///
    /// Each block's α_b and the total T are kept ([`Rank::solve_jacobian_transpose`]).
    fn compliance(&mut self, t: &Tangent) -> Matrix6<f64> {
        let (mut s0, mut u0) = (Matrix6::zeros(), SMatrix::<f64, R, 6>::zeros());
        self.jt_alpha.clear();
        for (i, b) in t.blocks.iter().enumerate() {
            if b.dim == 1 {
                // a scalar joint: row 0 alone (see `factor_into`)
                let c = b.cols.column(0);
                let a = (c.transpose() - b.lower_row.column(0).transpose() * s0
                    + self.upper_row[i].column(0).transpose() * u0)
                    * self.pivots[i][(0, 0)];
                s0 += c * a;
                u0 += self.upper_col[i].column(0) * a;
                let mut alpha = Matrix3x6::zeros();
                alpha.set_row(0, &a);
                self.jt_alpha.push(alpha);
                continue;
            }
            let r: Matrix3x6<f64> = b.cols.transpose();
            let a = self.pivots[i]
                * (r - b.lower_row.transpose() * s0 + self.upper_row[i].transpose() * u0);
            s0 += b.cols * a;
            u0 += self.upper_col[i] * a;
            self.jt_alpha.push(a);
        }
        self.jt_total = self.closing * u0;
        s0 + self.reach * self.jt_total
    }

    /// x = K⁻¹Jᵀw from the kept compliance sweep (linear in its right-hand side): x_b =
    /// α_b w + B_b (T w), no sweep. False if the compliance sweep has not run.
    fn solve_jacobian_transpose(&self, t: &Tangent, w: &Vector6<f64>, out: &mut [f64]) -> bool {
        if self.jt_alpha.len() != t.blocks.len() {
            return false;
        }
        let total: SVector<f64, R> = self.jt_total * w;
        for ((b, alpha), coupling) in t.blocks.iter().zip(&self.jt_alpha).zip(&self.coupling) {
            let x = alpha * w + coupling * total;
            out[b.start..b.start + b.dim].copy_from_slice(&x.as_slice()[..b.dim]);
        }
        true
    }
}

impl Factor {
    /// Factors `t` in O(N·r²) (one forward sweep for the T-coefficients B_b), into the
    /// storage of the last factorisation when it was of the same rank.
    pub(crate) fn refactor(&mut self, t: &Tangent) -> Result<(), SingularMatrix> {
        macro_rules! at_rank {
            ($variant:ident, $rows:expr) => {{
                if !matches!(self.sweep, Some(Sweep::$variant(_))) {
                    self.sweep = Some(Sweep::$variant(Rank::default()));
                }
                let Some(Sweep::$variant(r)) = &mut self.sweep else {
                    unreachable!("set just above")
                };
                let result = r.factor_into(t, $rows);
                if result.is_err() {
                    self.sweep = None;
                }
                result
            }};
        }
        match t.upper_parts {
            (false, false) => at_rank!(R0, []),
            (false, true) => at_rank!(R3, [6, 7, 8]),
            (true, false) => at_rank!(R6, [0, 1, 2, 3, 4, 5]),
            (true, true) => at_rank!(R9, [0, 1, 2, 3, 4, 5, 6, 7, 8]),
        }
    }
}

impl Factor {
    /// x = K⁻¹r into `out` for the factored K = `t`, in one O(N) sweep; returns J x.
    pub(crate) fn solve_vector(
        &mut self,
        t: &Tangent,
        rhs: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<Vector6<f64>, SingularMatrix> {
        if out.len() != t.size {
            *out = DVector::zeros(t.size);
        }
        let (r, x, alpha) = (rhs.as_slice(), out.as_mut_slice(), &mut self.alpha);
        let jx = match &self.sweep {
            Some(Sweep::R0(k)) => k.solve_vector(t, r, x, alpha),
            Some(Sweep::R3(k)) => k.solve_vector(t, r, x, alpha),
            Some(Sweep::R6(k)) => k.solve_vector(t, r, x, alpha),
            Some(Sweep::R9(k)) => k.solve_vector(t, r, x, alpha),
            None => return Err(SingularMatrix::Closing),
        };
        if out.iter().all(|v| v.is_finite()) && jx.iter().all(|v| v.is_finite()) {
            Ok(jx)
        } else {
            Err(SingularMatrix::Closing)
        }
    }

    /// x = K⁻¹Jᵀw into `out` (resized if needed) from the last [`Factor::compliance`] of
    /// this factorisation, without a sweep; `Ok(false)` if there is none.
    pub(crate) fn solve_jacobian_transpose(
        &self,
        t: &Tangent,
        w: &Vector6<f64>,
        out: &mut DVector<f64>,
    ) -> Result<bool, SingularMatrix> {
        if out.len() != t.size {
            *out = DVector::zeros(t.size);
        }
        let x = out.as_mut_slice();
        let done = match &self.sweep {
            Some(Sweep::R0(k)) => k.solve_jacobian_transpose(t, w, x),
            Some(Sweep::R3(k)) => k.solve_jacobian_transpose(t, w, x),
            Some(Sweep::R6(k)) => k.solve_jacobian_transpose(t, w, x),
            Some(Sweep::R9(k)) => k.solve_jacobian_transpose(t, w, x),
            None => return Err(SingularMatrix::Closing),
        };
        if out.iter().all(|v| v.is_finite()) {
            Ok(done)
        } else {
            Err(SingularMatrix::Closing)
        }
    }

    /// The tip compliance S = J K⁻¹ Jᵀ of the factored K = `t`, in one O(N) sweep (whose
    /// α_b it keeps for [`Factor::solve_jacobian_transpose`]).
    pub(crate) fn compliance(&mut self, t: &Tangent) -> Result<Matrix6<f64>, SingularMatrix> {
        let s = match &mut self.sweep {
            Some(Sweep::R0(k)) => k.compliance(t),
            Some(Sweep::R3(k)) => k.compliance(t),
            Some(Sweep::R6(k)) => k.compliance(t),
            Some(Sweep::R9(k)) => k.compliance(t),
            None => return Err(SingularMatrix::Closing),
        };
        if s.iter().all(|v| v.is_finite()) {
            Ok(s)
        } else {
            Err(SingularMatrix::Closing)
        }
    }
}

/// One O(N) sweep per column of `rhs` with the factorisation `sweep` of `t`, into `out`.
fn solve_sweep(
    sweep: Option<&Sweep>,
    t: &Tangent,
    rhs: &DMatrix<f64>,
    out: &mut DMatrix<f64>,
    alpha: &mut Vec<Vector3<f64>>,
) -> Result<(), SingularMatrix> {
    if out.shape() != (t.size, rhs.ncols()) {
        *out = DMatrix::zeros(t.size, rhs.ncols());
    }
    match sweep {
        Some(Sweep::R0(r)) => r.solve_into(t, rhs, out, alpha),
        Some(Sweep::R3(r)) => r.solve_into(t, rhs, out, alpha),
        Some(Sweep::R6(r)) => r.solve_into(t, rhs, out, alpha),
        Some(Sweep::R9(r)) => r.solve_into(t, rhs, out, alpha),
        None => return Err(SingularMatrix::Closing),
    }
    if out.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SingularMatrix::Closing)
    }
}

impl Tangent {
    /// Factors K in O(N·r²): one forward sweep for the T-coefficients B_b.
    pub fn factor(&self) -> Result<Factored<'_>, SingularMatrix> {
        let mut factor = Factor::default();
        factor.refactor(self)?;
        Ok(Factored {
            tangent: self,
            factor,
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
        let mut out = DMatrix::zeros(self.tangent.size, rhs.ncols());
        let sweep = self.factor.sweep.as_ref();
        solve_sweep(sweep, self.tangent, rhs, &mut out, &mut Vec::new())?;
        Ok(out)
    }
}
