//! Symmetric block-tridiagonal matrices: the energy Hessian in body coordinates
//! (`docs/solver.md` §2.1, §3.1), its block LDLᵀ factorisation, the inertia it reveals and solves.
//!
//! | symbol | identifier |
//! |---|---|
//! | H = tridiag(Cⱼ, Aⱼ, Cⱼ₊₁ᵀ) | [`BlockTridiagonal`]: `diagonal[j]` = Aⱼ, `lower[j]` = Cⱼ = H\[j\]\[j−1\] |
//! | H + μM = L 𝒟 Lᵀ | [`Factor`] |
//! | 𝒟ⱼ = Aⱼ + μMⱼⱼ − Lⱼ (Cⱼ + μMⱼ,ⱼ₋₁)ᵀ, Lⱼ = (Cⱼ + μMⱼ,ⱼ₋₁) 𝒟ⱼ₋₁⁻¹ | `pivot_inverse`, `multiplier` |
//! | (n₋, n₀, n₊) | [`Inertia`] |
//!
//! Sylvester's law of inertia: H = L𝒟Lᵀ with L unit lower triangular is a congruence, so
//! H and the block diagonal 𝒟 have the same numbers of negative, zero and positive
//! eigenvalues, and those of 𝒟 are counted block by block. The factorisation needs no
//! pivoting across blocks for that (each pivot block only has to be invertible); an
//! exactly singular pivot block stops it.

use nalgebra::{DVector, SMatrix, SVector};

/// A symmetric block-tridiagonal matrix of `len` D×D blocks.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BlockTridiagonal<const D: usize> {
    /// Aⱼ = H\[j\]\[j\], symmetric.
    pub diagonal: Vec<SMatrix<f64, D, D>>,
    /// Cⱼ = H\[j\]\[j−1\] for j ≥ 1; entry 0 is unused and zero.
    pub lower: Vec<SMatrix<f64, D, D>>,
}

/// The numbers of negative, zero and positive eigenvalues of a symmetric matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Inertia {
    /// n₋.
    pub negative: usize,
    /// n₀: eigenvalues of a pivot block within rounding of zero.
    pub zero: usize,
    /// n₊.
    pub positive: usize,
}

/// The block LDLᵀ factorisation H + μM = L𝒟Lᵀ.
#[derive(Clone, Debug, Default)]
pub(crate) struct Factor<const D: usize> {
    /// 𝒟ⱼ⁻¹ (zero for a singular pivot block).
    pivot_inverse: Vec<SMatrix<f64, D, D>>,
    /// Lⱼ, the sub-diagonal blocks of L (entry 0 unused).
    multiplier: Vec<SMatrix<f64, D, D>>,
    /// The inertia of 𝒟, hence of H + μM.
    pub inertia: Inertia,
}

/// An eigenvalue of a pivot block counts as zero below this fraction of the block's scale
/// (the largest absolute entry of Aⱼ and of the update Lⱼ Cⱼᵀ): the pivot is the difference
/// of those two, so its rounding error is ε times that scale, times a safety factor 10⁴
/// for the growth through earlier pivots.
const ZERO_PIVOT: f64 = 1e4 * f64::EPSILON;

impl<const D: usize> BlockTridiagonal<D> {
    /// The zero matrix of `len` blocks.
    pub(crate) fn zeros(len: usize) -> Self {
        Self {
            diagonal: vec![SMatrix::zeros(); len],
            lower: vec![SMatrix::zeros(); len],
        }
    }

    /// The number of blocks.
    pub(crate) fn len(&self) -> usize {
        self.diagonal.len()
    }

    /// Sets every block to zero, keeping the size.
    pub(crate) fn clear(&mut self, len: usize) {
        self.diagonal.clear();
        self.diagonal.resize(len, SMatrix::zeros());
        self.lower.clear();
        self.lower.resize(len, SMatrix::zeros());
    }

    /// H x.
    pub(crate) fn apply(&self, x: &DVector<f64>, out: &mut DVector<f64>) {
        let n = self.len();
        for j in 0..n {
            let mut y = self.diagonal[j] * block(x, j);
            if j > 0 {
                y += self.lower[j] * block(x, j - 1);
            }
            if j + 1 < n {
                y += self.lower[j + 1].transpose() * block(x, j + 1);
            }
            out.fixed_rows_mut::<D>(j * D).copy_from(&y);
        }
    }

    /// The dense matrix (for tests and small problems).
    pub(crate) fn to_dense(&self) -> nalgebra::DMatrix<f64> {
        let n = self.len() * D;
        let mut m = nalgebra::DMatrix::zeros(n, n);
        for j in 0..self.len() {
            m.fixed_view_mut::<D, D>(j * D, j * D)
                .copy_from(&self.diagonal[j]);
            if j > 0 {
                m.fixed_view_mut::<D, D>(j * D, (j - 1) * D)
                    .copy_from(&self.lower[j]);
                m.fixed_view_mut::<D, D>((j - 1) * D, j * D)
                    .copy_from(&self.lower[j].transpose());
            }
        }
        m
    }

    /// Factors H + μM (M = I when `metric` is `None`) into `out`, reusing its storage.
    /// Returns false when a pivot block is singular (then `out.inertia.zero` > 0 and the
    /// factor cannot solve).
    pub(crate) fn factor_into(&self, mu: f64, metric: Option<&Self>, out: &mut Factor<D>) -> bool {
        let n = self.len();
        out.pivot_inverse.clear();
        out.pivot_inverse.resize(n, SMatrix::zeros());
        out.multiplier.clear();
        out.multiplier.resize(n, SMatrix::zeros());
        out.inertia = Inertia::default();
        let mut regular = true;
        let eye = SMatrix::<f64, D, D>::identity();
        for j in 0..n {
            let (mut a, mut c) = (self.diagonal[j], self.lower[j]);
            match metric {
                Some(m) => {
                    a += m.diagonal[j] * mu;
                    c += m.lower[j] * mu;
                }
                None => a += eye * mu,
            }
            let mut scale = a.amax();
            if j > 0 {
                let l = c * out.pivot_inverse[j - 1];
                let update = l * c.transpose();
                scale = scale.max(update.amax());
                a -= update;
                out.multiplier[j] = l;
            }
            let pivot = (a + a.transpose()) * 0.5;
            let (inverse, inertia) = invert_symmetric(&pivot, ZERO_PIVOT * scale);
            out.inertia.negative += inertia.negative;
            out.inertia.zero += inertia.zero;
            out.inertia.positive += inertia.positive;
            if inertia.zero > 0 {
                regular = false;
            }
            out.pivot_inverse[j] = inverse;
        }
        regular
    }
}

/// The j-th D-block of a vector.
fn block<const D: usize>(x: &DVector<f64>, j: usize) -> SVector<f64, D> {
    x.fixed_rows::<D>(j * D).into_owned()
}

/// The inverse of a symmetric block and its inertia (eigenvalues within `zero` of 0 count
/// as zero and are left out of the inverse). A successful Cholesky factorisation whose
/// squared diagonal stays above `zero` settles a positive definite block; otherwise the
/// symmetric eigendecomposition counts.
fn invert_symmetric<const D: usize>(
    a: &SMatrix<f64, D, D>,
    zero: f64,
) -> (SMatrix<f64, D, D>, Inertia) {
    if D == 1 {
        let v = a[(0, 0)];
        let mut inertia = Inertia::default();
        let inverse = if v > zero {
            inertia.positive = 1;
            1.0 / v
        } else if v < -zero {
            inertia.negative = 1;
            1.0 / v
        } else {
            inertia.zero = 1;
            0.0
        };
        return (SMatrix::from_element(inverse), inertia);
    }
    if let Some(chol) = a.cholesky() {
        let l = chol.l();
        let min_diag = (0..D).map(|i| l[(i, i)]).fold(f64::INFINITY, f64::min);
        if min_diag * min_diag > zero {
            let inertia = Inertia {
                positive: D,
                ..Inertia::default()
            };
            return (chol.inverse(), inertia);
        }
    }
    let (values, vectors) = jacobi_eigen(a);
    let mut inertia = Inertia::default();
    let mut inverse = SMatrix::<f64, D, D>::zeros();
    for i in 0..D {
        let lambda = values[i];
        let v = vectors.column(i);
        if lambda > zero {
            inertia.positive += 1;
        } else if lambda < -zero {
            inertia.negative += 1;
        } else {
            inertia.zero += 1;
            continue;
        }
        inverse += v * v.transpose() / lambda;
    }
    (inverse, inertia)
}

/// The eigenvalues and eigenvectors (columns) of a small symmetric matrix by cyclic Jacobi
/// rotations (Golub & Van Loan, *Matrix Computations*, §8.5; REFERENCES.md GVL13): each sweep zeroes every
/// off-diagonal entry once; convergence is quadratic, and the loop stops when the
/// off-diagonal part is below ε of the whole (at most 30 sweeps).
pub(crate) fn jacobi_eigen<const D: usize>(
    a: &SMatrix<f64, D, D>,
) -> (SVector<f64, D>, SMatrix<f64, D, D>) {
    let mut m = *a;
    let mut v = SMatrix::<f64, D, D>::identity();
    let total = m.norm();
    for _ in 0..30 {
        let mut off = 0.0;
        for i in 0..D {
            for j in i + 1..D {
                off += m[(i, j)] * m[(i, j)];
            }
        }
        if off.sqrt() <= f64::EPSILON * total {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                let apq = m[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                // the rotation (c, s) that zeroes m[p][q]: t = tan θ from cot 2θ
                let tau = (m[(q, q)] - m[(p, p)]) / (2.0 * apq);
                let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                let t = if tau == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                for k in 0..D {
                    let (mkp, mkq) = (m[(k, p)], m[(k, q)]);
                    m[(k, p)] = c * mkp - s * mkq;
                    m[(k, q)] = s * mkp + c * mkq;
                }
                for k in 0..D {
                    let (mpk, mqk) = (m[(p, k)], m[(q, k)]);
                    m[(p, k)] = c * mpk - s * mqk;
                    m[(q, k)] = s * mpk + c * mqk;
                }
                for k in 0..D {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    (SVector::from_fn(|i, _| m[(i, i)]), v)
}

impl<const D: usize> Factor<D> {
    /// The number of blocks.
    pub(crate) fn len(&self) -> usize {
        self.pivot_inverse.len()
    }

    /// Solves (H + μM) x = b in place: L y = b forward, then x = L⁻ᵀ 𝒟⁻¹ y backward.
    pub(crate) fn solve_in_place(&self, b: &mut DVector<f64>) {
        let n = self.len();
        for j in 1..n {
            let y = block::<D>(b, j) - self.multiplier[j] * block::<D>(b, j - 1);
            b.fixed_rows_mut::<D>(j * D).copy_from(&y);
        }
        for j in (0..n).rev() {
            let mut x = self.pivot_inverse[j] * block::<D>(b, j);
            if j + 1 < n {
                x -= self.multiplier[j + 1].transpose() * block::<D>(b, j + 1);
            }
            b.fixed_rows_mut::<D>(j * D).copy_from(&x);
        }
    }

    /// bᵀ (H + μM)⁻¹ b = yᵀ 𝒟⁻¹ y with L y = b: one forward sweep.
    pub(crate) fn inverse_quadratic_form(&self, b: &DVector<f64>) -> f64 {
        let n = self.len();
        let mut previous = SVector::<f64, D>::zeros();
        let mut sum = 0.0;
        for j in 0..n {
            let mut y = block::<D>(b, j);
            if j > 0 {
                y -= self.multiplier[j] * previous;
            }
            sum += y.dot(&(self.pivot_inverse[j] * y));
            previous = y;
        }
        sum
    }
}
