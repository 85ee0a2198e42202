//! Block-tridiagonal LU with blocks of any size (the linear algebra of [`super::kkt`]).
//!
//! For the block rows A_b x_b + B_b x_{b+1} + C_{b−1} x_{b−1} = f_b (A_b on the diagonal,
//! B_b above it, C_b below it: row block b + 1, column block b) the elimination from the
//! first block is
//!
//! ```text
//! U_0 = A_0,   G_b = U_b⁻¹ B_b,   U_{b+1} = A_{b+1} − C_b G_b,
//! g_0 = U_0⁻¹ f_0,   g_{b+1} = U_{b+1}⁻¹ (f_{b+1} − C_b g_b),
//! x_last = g_last,   x_b = g_b − G_b x_{b+1}
//! ```
//!
//! (Golub and Van Loan, *Matrix Computations*, 4th ed., §4.5.1, block tridiagonal systems):
//! O(Σ_b m_b³) for blocks of size m_b, with no fill outside the three block diagonals. The
//! pivot U_b is the Schur complement of the leading blocks 0 … b − 1, so it is invertible
//! wherever the leading principal block systems are; each pivot block is factored with
//! partial pivoting.

use nalgebra::{DMatrix, DVector, Dyn, LU};

/// A factored block-tridiagonal matrix. The couplings are kept in the form their rows
/// allow: B_b = E_p B̃_b and C_b = E_q C̃_b with E the unit columns of their non-zero rows,
/// so that G_b = (U_b⁻¹ E_p) B̃_b takes p solves instead of one per column of B_b and the
/// update C_b G_b = E_q (C̃_b U_b⁻¹ E_p) B̃_b touches only q rows of A_{b+1} (in the system
/// of `kkt` p is the suffix recurrences' rows and q the prefix's: 6–15 of a block of 10–40).
pub(crate) struct BlockLu {
    pivots: Vec<LU<f64, Dyn, Dyn>>,
    /// U_b⁻¹ E_p.
    gains: Vec<DMatrix<f64>>,
    /// B̃_b.
    upper: Vec<DMatrix<f64>>,
    /// q's rows and C̃_b.
    lower: Vec<(Vec<usize>, DMatrix<f64>)>,
}

/// The pivot block that could not be inverted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SingularPivot(pub usize);

/// The indices of the rows of `m` with a non-zero entry.
fn rows_used(m: &DMatrix<f64>) -> Vec<usize> {
    (0..m.nrows())
        .filter(|&i| m.row(i).iter().any(|v| *v != 0.0))
        .collect()
}

impl BlockLu {
    /// Factors the matrix with diagonal blocks `diagonal`, upper blocks `upper` (block row
    /// b, column b + 1) and lower blocks `lower` (row b + 1, column b).
    pub(crate) fn factor(
        diagonal: Vec<DMatrix<f64>>,
        upper: &[DMatrix<f64>],
        lower: &[DMatrix<f64>],
    ) -> Result<Self, SingularPivot> {
        let count = diagonal.len();
        let mut out = Self {
            pivots: Vec::with_capacity(count),
            gains: Vec::with_capacity(count),
            upper: Vec::with_capacity(count),
            lower: Vec::with_capacity(count),
        };
        let mut carry: Option<(Vec<usize>, DMatrix<f64>)> = None;
        for (b, mut a) in diagonal.into_iter().enumerate() {
            if let Some((rows, update)) = carry.take() {
                for (i, &r) in rows.iter().enumerate() {
                    let mut row = a.row_mut(r);
                    row -= update.row(i);
                }
            }
            let size = a.nrows();
            let lu = a.lu();
            if !lu.is_invertible() {
                return Err(SingularPivot(b));
            }
            if b + 1 < count {
                let p = rows_used(&upper[b]);
                let bt = upper[b].select_rows(p.iter());
                let mut unit = DMatrix::zeros(size, p.len());
                for (j, &r) in p.iter().enumerate() {
                    unit[(r, j)] = 1.0;
                }
                let w = lu.solve(&unit).ok_or(SingularPivot(b))?;
                if w.iter().any(|v| !v.is_finite()) {
                    return Err(SingularPivot(b));
                }
                let q = rows_used(&lower[b]);
                let ct = lower[b].select_rows(q.iter());
                carry = Some((q.clone(), (&ct * &w) * &bt));
                out.gains.push(w);
                out.upper.push(bt);
                out.lower.push((q, ct));
            }
            out.pivots.push(lu);
        }
        Ok(out)
    }

    /// x with the factored matrix times x = f (one vector per block).
    pub(crate) fn solve(
        &self,
        mut f: Vec<DVector<f64>>,
    ) -> Result<Vec<DVector<f64>>, SingularPivot> {
        let count = self.pivots.len();
        for b in 0..count {
            if b > 0 {
                let (rows, ct) = &self.lower[b - 1];
                let c = ct * &f[b - 1];
                for (i, &r) in rows.iter().enumerate() {
                    f[b][r] -= c[i];
                }
            }
            f[b] = self.pivots[b].solve(&f[b]).ok_or(SingularPivot(b))?;
        }
        for b in (0..count.saturating_sub(1)).rev() {
            let next = &self.gains[b] * (&self.upper[b] * &f[b + 1]);
            f[b] -= next;
        }
        if f.iter().any(|x| x.iter().any(|v| !v.is_finite())) {
            return Err(SingularPivot(count));
        }
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random block-tridiagonal matrix with uneven block sizes, against the dense LU.
    #[test]
    fn block_lu_matches_the_dense_solve() {
        let sizes = [3usize, 5, 2, 4, 1, 6];
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let starts: Vec<usize> = sizes
            .iter()
            .scan(0, |at, s| {
                let here = *at;
                *at += s;
                Some(here)
            })
            .collect();
        let total: usize = sizes.iter().sum();
        let mut dense = DMatrix::zeros(total, total);
        let mut diagonal = Vec::new();
        let mut upper = Vec::new();
        let mut lower = Vec::new();
        for (b, &m) in sizes.iter().enumerate() {
            let a = DMatrix::from_fn(m, m, |i, j| next() + if i == j { 3.0 } else { 0.0 });
            dense.view_mut((starts[b], starts[b]), (m, m)).copy_from(&a);
            diagonal.push(a);
            if b + 1 < sizes.len() {
                let m1 = sizes[b + 1];
                let u = DMatrix::from_fn(m, m1, |_, _| next());
                let l = DMatrix::from_fn(m1, m, |_, _| next());
                dense
                    .view_mut((starts[b], starts[b + 1]), (m, m1))
                    .copy_from(&u);
                dense
                    .view_mut((starts[b + 1], starts[b]), (m1, m))
                    .copy_from(&l);
                upper.push(u);
                lower.push(l);
            }
        }
        let rhs = DVector::from_fn(total, |_, _| next());
        let expected = dense.lu().solve(&rhs).unwrap();
        let lu = BlockLu::factor(diagonal, &upper, &lower).unwrap();
        let parts = sizes
            .iter()
            .zip(&starts)
            .map(|(&m, &s)| rhs.rows(s, m).into_owned())
            .collect();
        let x = lu.solve(parts).unwrap();
        for (b, xb) in x.iter().enumerate() {
            let e = (xb - expected.rows(starts[b], sizes[b])).amax();
            // a well-conditioned 21 × 21 system: a few hundred ε
            assert!(e < 1e-13, "block {b}: {e:e}");
        }
    }
}
