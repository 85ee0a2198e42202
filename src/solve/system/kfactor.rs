//! K at one evaluation, factored and kept between Newton steps (`docs/solver.md` §7.1–7.2).

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

use super::super::dense::dense_tangent;
use super::super::loads::Loads;
use super::super::params::LinearSolver;
use super::super::report::State;
use super::super::structured::{Factor, SingularMatrix};
use super::super::tangent::Tangent;
use super::Eval;

/// K at one evaluation, factored: the O(N) sweep (or, for [`LinearSolver::Dense`], the
/// dense LU of the oracle), with the tip compliance S = J K⁻¹ Jᵀ once asked for. It
/// remembers the state and loads it was made at, so that a later step at the same
/// evaluation (the next engine step's first Newton step, from the equilibrium whose tip
/// stiffness it served) reuses it.
#[derive(Clone, Debug, Default)]
pub(crate) struct KFactor {
    tangent: Tangent,
    factor: Factor,
    dense: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    compliance: Option<Matrix6<f64>>,
    /// Whether the factorisation is valid and made at `key`.
    valid: bool,
    /// (q, l, loads) of the evaluation factored, and the tip spring added to K.
    key: (DVector<f64>, f64, Loads, Option<Matrix6<f64>>),
}

impl KFactor {
    /// Factors K + JᵀMJ at `ev` (the evaluation at x; M the tip spring `spring`, none:
    /// K), unless `reuse` and it already holds the factorisation of an evaluation at the same
    /// q, l and loads with the same spring (then the matrix is the same).
    pub(super) fn factor(
        &mut self,
        solver: LinearSolver,
        x: &State,
        ev: &Eval,
        spring: Option<Matrix6<f64>>,
        reuse: bool,
    ) -> Result<(), SingularMatrix> {
        let (q, l, loads, m) = &self.key;
        if reuse && self.valid && *q == x.q && *l == x.length && *loads == ev.loads && *m == spring
        {
            return Ok(());
        }
        self.valid = false;
        self.compliance = None;
        match solver {
            LinearSolver::Structured => {
                self.tangent
                    .assemble(&ev.stiffness, &ev.kin, &ev.load_state);
                if let Some(m) = &spring {
                    self.tangent.add_tip_spring(m);
                }
                self.dense = None;
                self.factor.refactor(&self.tangent)?;
            }
            LinearSolver::Dense => {
                let mut k = dense_tangent(&ev.stiffness, &ev.kin, &ev.loads, &ev.load_state);
                if let Some(m) = &spring {
                    let n = ev.kin.columns.len();
                    let j = DMatrix::from_fn(6, n, |i, c| ev.kin.columns[c][i]);
                    k += j.transpose() * m * j;
                }
                let lu = k.lu();
                if !lu.is_invertible() {
                    return Err(SingularMatrix::Block(0));
                }
                self.dense = Some(lu);
            }
        }
        if reuse {
            let key = &mut self.key;
            if key.0.len() != x.q.len() {
                key.0 = x.q.clone();
            }
            key.0.copy_from(&x.q);
            key.1 = x.length;
            key.2 = ev.loads;
            key.3 = spring;
            self.valid = true;
        }
        Ok(())
    }

    /// x = K⁻¹r into `out` (resized if needed); returns J x, the tip twist it makes.
    pub(super) fn solve(
        &mut self,
        ev: &Eval,
        rhs: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<Vector6<f64>, SingularMatrix> {
        match &self.dense {
            Some(lu) => {
                *out = lu.solve(rhs).ok_or(SingularMatrix::Block(0))?;
                let jx = ev
                    .kin
                    .columns
                    .iter()
                    .zip(out.iter())
                    .fold(Vector6::zeros(), |s, (c, v)| s + c * *v);
                Ok(jx)
            }
            None => self.factor.solve_vector(&self.tangent, rhs, out),
        }
    }

    /// x = K⁻¹Jᵀw into `out`: from the compliance sweep's kept α when there is one (no
    /// sweep), otherwise one solve of the right-hand side Jᵀw (built in `rhs`).
    pub(super) fn solve_jacobian_transpose(
        &mut self,
        ev: &Eval,
        w: &Vector6<f64>,
        rhs: &mut DVector<f64>,
        out: &mut DVector<f64>,
    ) -> Result<(), SingularMatrix> {
        if self.dense.is_none()
            && self.compliance.is_some()
            && self
                .factor
                .solve_jacobian_transpose(&self.tangent, w, out)?
        {
            return Ok(());
        }
        let n = ev.kin.columns.len();
        if rhs.len() != n {
            *rhs = DVector::zeros(n);
        }
        for (r, c) in rhs.iter_mut().zip(ev.kin.columns.iter()) {
            *r = c.dot(w);
        }
        self.solve(ev, rhs, out)?;
        Ok(())
    }

    /// S = J K⁻¹ Jᵀ, the tip compliance (6 × 6, B's twist and wrench components).
    pub(super) fn compliance(&mut self, ev: &Eval) -> Result<Matrix6<f64>, SingularMatrix> {
        if let Some(s) = self.compliance {
            return Ok(s);
        }
        let s = match &self.dense {
            Some(lu) => {
                let n = ev.kin.columns.len();
                let jt = DMatrix::from_fn(n, 6, |i, j| ev.kin.columns[i][j]);
                let y = lu.solve(&jt).ok_or(SingularMatrix::Block(0))?;
                let s = jt.transpose() * y;
                Matrix6::from_fn(|i, j| s[(i, j)])
            }
            None => self.factor.compliance(&self.tangent)?,
        };
        self.compliance = Some(s);
        Ok(s)
    }
}
