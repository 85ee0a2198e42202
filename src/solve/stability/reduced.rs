//! The inertia and the lowest eigenpair of the energy Hessian reduced to the constraints'
//! tangent space, in O(N) (`docs/solver.md` §3).
//!
//! | symbol | identifier |
//! |---|---|
//! | H (block tridiagonal), A (m constraint rows) | `hessian`, `rows` |
//! | Y = H⁻¹Aᵀ, S = A H⁻¹ Aᵀ | `solved`, `schur` |
//! | Zᵀ H Z (Z an orthonormal basis of null(A)) | the reduced Hessian |
//!
//! Haynsworth's inertia additivity on the bordered (KKT) matrix K = \[\[H, Aᵀ\], \[A, 0\]\]:
//! In(K) = In(H) + In(−S), and In(K) = In(ZᵀHZ) + (m, 0, m) for A of full rank m, so
//! n₋(ZᵀHZ) = n₋(H) + n₊(S) − m. Shifting H by −σI shifts ZᵀHZ by −σI (Z is orthonormal),
//! so the same count at σ is the number of reduced eigenvalues below σ (a Sturm count),
//! which brackets the lowest one by bisection; inverse iteration with the bordered solve
//! x ↦ H⁻¹(x − Aᵀy), A x = 0, then gives its eigenvector.

use nalgebra::{DVector, SMatrix};

use super::super::block_tridiagonal::{jacobi_eigen, BlockTridiagonal, Factor};

/// A Hessian and the constraint rows it is reduced by.
pub(crate) struct Reduced<const D: usize> {
    hessian: BlockTridiagonal<D>,
    rows: Vec<DVector<f64>>,
    factor: Factor<D>,
    solved: Vec<DVector<f64>>,
    /// The metric of the eigenproblem: I (`None`), or M for the pencil (ZᵀHZ, ZᵀMZ).
    metric: Option<BlockTridiagonal<D>>,
}

/// A Sturm count of the reduced Hessian.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Count {
    /// The number of reduced eigenvalues below the shift.
    Below(usize),
    /// H − σI has a singular pivot: try another shift.
    Singular,
    /// A H⁻¹ Aᵀ is singular: the constraints are not independent here (A has lost rank).
    Degenerate,
}

/// The lowest eigenvalue of the reduced Hessian and its eigenvector (in body coordinates,
/// in null(A), unit length).
pub(crate) struct Lowest {
    pub(crate) value: f64,
    pub(crate) vector: DVector<f64>,
}

impl<const D: usize> Reduced<D> {
    /// H reduced by the rows of A (none for an unconstrained problem).
    pub(crate) fn new(hessian: BlockTridiagonal<D>, rows: Vec<DVector<f64>>) -> Self {
        let n = hessian.len() * D;
        let solved = rows.iter().map(|_| DVector::zeros(n)).collect();
        Self {
            hessian,
            rows,
            factor: Factor::default(),
            solved,
            metric: None,
        }
    }

    /// The eigenproblem of the pencil (H, M) instead of H's: with M the elastic metric its
    /// lowest eigenvector is the smoothest direction of negative curvature (at a column
    /// compressed far beyond its first Euler load, its first buckling mode, where H alone
    /// favours a high mode).
    pub(crate) fn with_metric(self, metric: BlockTridiagonal<D>) -> Self {
        Self {
            metric: Some(metric),
            ..self
        }
    }

    /// The same Hessian without constraints.
    pub(crate) fn without_constraints(self) -> Self {
        Self {
            metric: self.metric,
            ..Self::new(self.hessian, Vec::new())
        }
    }

    fn size(&self) -> usize {
        self.hessian.len() * D
    }

    /// Factors H − σI and solves Y = (H − σI)⁻¹Aᵀ; false if a pivot is singular.
    fn prepare(&mut self, sigma: f64) -> bool {
        if !self
            .hessian
            .factor_into(-sigma, self.metric.as_ref(), &mut self.factor)
        {
            return false;
        }
        for (row, y) in self.rows.iter().zip(self.solved.iter_mut()) {
            y.copy_from(row);
            self.factor.solve_in_place(y);
        }
        true
    }

    /// S = A (H − σI)⁻¹ Aᵀ, padded to 6×6 with −max|Sᵢᵢ| on the unused diagonal (which
    /// adds to n₋(S) only and is never mistaken for zero).
    fn schur(&self) -> SMatrix<f64, 6, 6> {
        let m = self.rows.len();
        let mut s = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..m {
            for j in 0..m {
                s[(i, j)] =
                    0.5 * (self.rows[i].dot(&self.solved[j]) + self.rows[j].dot(&self.solved[i]));
            }
        }
        let scale = (0..m)
            .map(|i| s[(i, i)].abs())
            .fold(f64::MIN_POSITIVE, f64::max);
        for i in m..6 {
            s[(i, i)] = -scale;
        }
        s
    }

    /// n₋(Zᵀ(H − σI)Z) = n₋(H − σI) + n₊(S) − m.
    pub(crate) fn count(&mut self, sigma: f64) -> Count {
        if !self.prepare(sigma) {
            return Count::Singular;
        }
        let m = self.rows.len();
        let negative = self.factor.inertia.negative;
        if m == 0 {
            return Count::Below(negative);
        }
        let s = self.schur();
        let (values, _) = jacobi_eigen(&s);
        // S is m×m inside the padding; the 6 − m padding eigenvalues are negative
        let scale = (0..m).map(|i| s[(i, i)].abs()).fold(0.0, f64::max);
        let mut positive = 0;
        let mut near_zero = 0;
        for &v in values.iter() {
            if v.abs() <= 1e-12 * scale {
                near_zero += 1;
            } else if v > 0.0 {
                positive += 1;
            }
        }
        if near_zero > 0 {
            return Count::Degenerate;
        }
        match (negative + positive).checked_sub(m) {
            Some(below) => Count::Below(below),
            None => Count::Degenerate,
        }
    }

    /// A lower bound of H's spectrum (Gershgorin), hence of the reduced one's.
    fn spectrum_floor(&self) -> f64 {
        let n = self.hessian.len();
        let mut floor = f64::INFINITY;
        for j in 0..n {
            for i in 0..D {
                let mut radius = 0.0;
                for k in 0..D {
                    if k != i {
                        radius += self.hessian.diagonal[j][(i, k)].abs();
                    }
                    if j > 0 {
                        radius += self.hessian.lower[j][(i, k)].abs();
                    }
                    if j + 1 < n {
                        radius += self.hessian.lower[j + 1][(k, i)].abs();
                    }
                }
                floor = floor.min(self.hessian.diagonal[j][(i, i)] - radius);
            }
        }
        floor
    }

    /// The lowest reduced eigenpair. `unstable` says whether count(0) > 0: then the
    /// eigenvalue is bracketed by bisection on Sturm counts between Gershgorin's bound and
    /// 0 first (to 1e-3 of the bracket), so that inverse iteration shifted just below it
    /// converges to it rather than to the eigenvalue nearest 0. `None` when the counts or
    /// solves break down (a singular shift every time).
    pub(crate) fn lowest(&mut self, unstable: bool) -> Option<Lowest> {
        let mut shift = 0.0;
        if unstable {
            let mut lo = if self.metric.is_some() {
                // no Gershgorin bound for the pencil: double until nothing is below
                let mut lo = -1.0;
                for _ in 0..60 {
                    match self.count(lo) {
                        Count::Below(0) => break,
                        Count::Degenerate => return None,
                        _ => lo *= 2.0,
                    }
                }
                lo
            } else {
                self.spectrum_floor().min(-f64::MIN_POSITIVE)
            };
            let mut hi = 0.0;
            let width = hi - lo;
            for _ in 0..60 {
                if hi - lo <= 1e-3 * width {
                    break;
                }
                let mid = 0.5 * (lo + hi);
                match self.count(mid) {
                    Count::Below(0) => lo = mid,
                    Count::Below(_) => hi = mid,
                    Count::Singular => hi = mid, // an eigenvalue of H at mid: move on
                    Count::Degenerate => return None,
                }
            }
            shift = lo - 1e-3 * width;
        }
        let mut attempts = 0;
        while !self.prepare(shift) {
            attempts += 1;
            if attempts > 3 {
                return None;
            }
            shift -= 1e-9 * (1.0 + shift.abs());
        }
        self.inverse_iteration()
    }

    /// Inverse iteration x ← P (H − σI)⁻¹ x on null(A) (P the bordered projection), from a
    /// smooth start, until the Rayleigh quotient settles to 1e-4 (at most 40 steps): the
    /// eigenvalue is reported, not used, and its sign is settled by the count already.
    fn inverse_iteration(&mut self) -> Option<Lowest> {
        let n = self.size();
        let m = self.rows.len();
        let s = self.schur();
        let s_inv = s.fixed_view::<6, 6>(0, 0).try_inverse()?;
        let mut x = DVector::from_fn(n, |i, _| 1.0 + 0.5 * ((i as f64) * 0.37).sin());
        let mut hx = DVector::zeros(n);
        let mut mx = DVector::zeros(n);
        let mut value = f64::NAN;
        for _ in 0..40 {
            if let Some(metric) = &self.metric {
                metric.apply(&x, &mut mx);
                x.copy_from(&mx);
            }
            self.factor.solve_in_place(&mut x);
            if m > 0 {
                let mut ay = [0.0; 6];
                for (r, row) in self.rows.iter().enumerate() {
                    ay[r] = row.dot(&x);
                }
                for (i, y) in self.solved.iter().enumerate() {
                    let yi: f64 = (0..m).map(|j| s_inv[(i, j)] * ay[j]).sum();
                    x.axpy(-yi, y, 1.0);
                }
            }
            let norm = match &self.metric {
                Some(metric) => {
                    metric.apply(&x, &mut mx);
                    x.dot(&mx).max(0.0).sqrt()
                }
                None => x.norm(),
            };
            if !(norm.is_finite() && norm > 0.0) {
                return None;
            }
            x /= norm;
            self.hessian.apply(&x, &mut hx);
            let rayleigh = x.dot(&hx);
            let settled = (rayleigh - value).abs() <= 1e-4 * rayleigh.abs().max(f64::MIN_POSITIVE);
            value = rayleigh;
            if settled {
                break;
            }
        }
        value.is_finite().then_some(Lowest { value, vector: x })
    }
}
