//! The curvature operator of the trust-region model: H + μM with H = B + AᵀWA, B block
//! tridiagonal (the energy Hessian in body coordinates, and the metric M too) and AᵀWA a
//! term of rank m ≤ 3 (a spring on the tip position: A its Jacobian, W = C⁻¹ its stiffness)
//! (`docs/solver.md` §4.3).
//!
//! With 𝔅 = B + μM factored by block LDLᵀ, Y = 𝔅⁻¹Aᵀ and S = C + AY (m × m):
//! - (𝔅 + AᵀC⁻¹A)⁻¹ = 𝔅⁻¹ − Y S⁻¹ Yᵀ (Sherman–Morrison–Woodbury), O(N) per solve;
//! - n₋(𝔅 + AᵀC⁻¹A) = n₋(𝔅) + n₊(S) − m (Haynsworth on \[\[𝔅, Aᵀ\], \[A, −C\]\], C ≻ 0),
//!   so positive definiteness is read off the block pivots and the small S.
//!
//! The trust region's metric is the elastic one plus the same spring, M_el + AᵀWA, so that a
//! step is measured by the energy it stores in the spring too (a stiff spring then does not
//! make the region too wide for the model): H + μM = (B + μM_el) + Aᵀ(1 + μ)WA.

use nalgebra::{DVector, Matrix3};

use super::super::block_tridiagonal::{jacobi_eigen, BlockTridiagonal, Factor};

/// H = B + AᵀWA and the factor of H + μM.
pub(crate) struct Curvature<const D: usize> {
    /// B.
    pub(crate) tri: BlockTridiagonal<D>,
    /// The rows of A (none, or the three of a tip-position spring).
    pub(crate) rows: Vec<DVector<f64>>,
    /// W, the spring stiffnesses (diagonal, positive).
    pub(crate) weights: [f64; 3],
    factor: Factor<D>,
    solved: Vec<DVector<f64>>,
    schur_inverse: Matrix3<f64>,
    positive_definite: bool,
}

impl<const D: usize> Curvature<D> {
    pub(crate) fn new(segments: usize) -> Self {
        Self {
            tri: BlockTridiagonal::zeros(segments),
            rows: Vec::new(),
            weights: [0.0; 3],
            factor: Factor::default(),
            solved: Vec::new(),
            schur_inverse: Matrix3::zeros(),
            positive_definite: false,
        }
    }

    /// Sets the low-rank term to none (rows cleared) or to `rows` with `weights`.
    pub(crate) fn set_low_rank(&mut self, rows: usize, size: usize, weights: [f64; 3]) {
        self.rows.resize_with(rows, || DVector::zeros(size));
        self.solved.resize_with(rows, || DVector::zeros(size));
        self.weights = weights;
    }

    /// Factors H + μM; true when it is positive definite.
    pub(crate) fn factor(&mut self, mu: f64, metric: &BlockTridiagonal<D>) -> bool {
        self.positive_definite = false;
        if !self.tri.factor_into(mu, Some(metric), &mut self.factor) {
            return false;
        }
        let m = self.rows.len();
        if m == 0 {
            self.positive_definite = self.factor.inertia.negative == 0;
            return self.positive_definite;
        }
        for (row, y) in self.rows.iter().zip(self.solved.iter_mut()) {
            y.copy_from(row);
            self.factor.solve_in_place(y);
        }
        let mut s = Matrix3::<f64>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                s[(i, j)] = if i < m && j < m {
                    let c = if i == j {
                        1.0 / ((1.0 + mu) * self.weights[i])
                    } else {
                        0.0
                    };
                    c + 0.5
                        * (self.rows[i].dot(&self.solved[j]) + self.rows[j].dot(&self.solved[i]))
                } else if i == j {
                    -1.0
                } else {
                    0.0
                };
            }
        }
        let (values, _) = jacobi_eigen(&s);
        let positive = (0..3).filter(|&i| values[i] > 0.0).count();
        let Some(inverse) = s.try_inverse() else {
            return false;
        };
        self.schur_inverse = inverse;
        // n₋(H + μM) = n₋(𝔅) + n₊(S) − m
        self.positive_definite = self.factor.inertia.negative + positive == m;
        self.positive_definite
    }

    /// x ← (H + μM)⁻¹ x for the last factor.
    pub(crate) fn solve_in_place(&self, x: &mut DVector<f64>) {
        self.factor.solve_in_place(x);
        let m = self.rows.len();
        if m == 0 {
            return;
        }
        let mut ay = [0.0; 3];
        for (r, row) in self.rows.iter().enumerate() {
            ay[r] = row.dot(x);
        }
        for (i, y) in self.solved.iter().enumerate() {
            let c: f64 = (0..m).map(|j| self.schur_inverse[(i, j)] * ay[j]).sum();
            x.axpy(-c, y, 1.0);
        }
    }

    /// bᵀ(H + μM)⁻¹b for the last factor.
    pub(crate) fn inverse_quadratic_form(&self, b: &DVector<f64>) -> f64 {
        let mut value = self.factor.inverse_quadratic_form(b);
        let m = self.rows.len();
        let mut yb = [0.0; 3];
        for (i, y) in self.solved.iter().enumerate() {
            yb[i] = y.dot(b);
        }
        for i in 0..m {
            for j in 0..m {
                value -= yb[i] * self.schur_inverse[(i, j)] * yb[j];
            }
        }
        value
    }

    /// (M_el + AᵀWA) x, the trust region's metric applied to x.
    pub(crate) fn apply_metric(
        &self,
        metric: &BlockTridiagonal<D>,
        x: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        metric.apply(x, out);
        for (row, w) in self.rows.iter().zip(self.weights) {
            out.axpy(w * row.dot(x), row, 1.0);
        }
    }

    /// H x (without μM).
    pub(crate) fn apply(&self, x: &DVector<f64>, out: &mut DVector<f64>) {
        self.tri.apply(x, out);
        for (row, w) in self.rows.iter().zip(self.weights) {
            out.axpy(w * row.dot(x), row, 1.0);
        }
    }
}
