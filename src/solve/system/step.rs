//! The Newton step of each problem: δθ eliminated by O(N) solves, then a small bordered
//! system for the reaction and length.

use nalgebra::{DMatrix, DVector, Matrix3x6, Vector3, Vector6};

use super::super::dense::{dense_solve, dense_tangent};
use super::super::loads::point_velocity_map;
use super::super::params::LinearSolver;
use super::super::report::State;
use super::super::structured::SingularMatrix;
use super::super::tangent::Tangent;
use super::{active_components, Eval, Kind, System};
use crate::math::se3::{split, stack};
use crate::rod::BlockKind;

impl System {
    /// Solves K Y = R with the configured linear solver.
    fn solve_k(&self, ev: &Eval, rhs: &DMatrix<f64>) -> Result<DMatrix<f64>, SingularMatrix> {
        match self.solver {
            LinearSolver::Structured => {
                Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state).solve(rhs)
            }
            LinearSolver::Dense => {
                let k = dense_tangent(&ev.stiffness, &ev.kin, &ev.loads, &ev.load_state);
                dense_solve(&k, rhs)
            }
        }
    }

    /// The Newton step δx at `ev` (the full step; the caller damps it).
    pub(crate) fn step(&self, x: &State, ev: &Eval, lambda: f64) -> Result<State, SingularMatrix> {
        let spring = self.spring(lambda);
        let n = x.q.len();
        match self.kind {
            Kind::Load => {
                let rhs = DMatrix::from_column_slice(n, 1, ev.tau.as_slice());
                let y = self.solve_k(ev, &rhs)?;
                Ok(State {
                    q: -y.column(0),
                    reaction: Vector6::zeros(),
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Pose(_) => {
                // Y = K⁻¹[Jᵀ | τ]; S = J Y_J; δF = S⁻¹(J Y_τ − e); δθ = Y_J δF − Y_τ
                // (rows and reaction components restricted to the `active` ones).
                let active = active_components(self.model);
                let a = active.len();
                let jt = DMatrix::from_fn(n, a, |i, j| ev.kin.columns[i][active[j]]);
                let e = DVector::from_fn(a, |i, _| ev.constraint[active[i]]);
                let c = DVector::from_fn(a, |i, _| spring[active[i]]);
                let (df, dq) = self.bordered_step(ev, &jt, &e, &c)?;
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Pin(_) => {
                // J_p = Λ(p) J; Y = K⁻¹[J_pᵀ | τ]; S = J_p Y_J; δf = S⁻¹(J_p Y_τ − e).
                let lam: Matrix3x6<f64> = point_velocity_map(&ev.kin.tip.position);
                let active: &[usize] = if self.model.is_planar() {
                    &[0, 2]
                } else {
                    &[0, 1, 2]
                };
                let a = active.len();
                let jpt = DMatrix::from_fn(n, a, |i, j| (lam * ev.kin.columns[i])[active[j]]);
                let e = DVector::from_fn(a, |i, _| ev.constraint[active[i]]);
                let c = DVector::from_fn(a, |i, _| spring[3 + active[i]]);
                let (df, dq) = self.bordered_step(ev, &jpt, &e, &c)?;
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[3 + c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: 0.0,
                    boundary: None,
                })
            }
            Kind::Guide(t, _) => {
                // [S, j_l − J Y_l; (0, z_g)ᵀ, 0] [δF; δl] = [J Y_τ − e; −z_gᵀ f], then
                // δθ = Y_J δF − Y_l δl − Y_τ, with Y = K⁻¹[Jᵀ | ∂τ/∂l | τ].
                let l = x.length;
                let active = active_components(self.model);
                let a = active.len();
                let jt = DMatrix::from_fn(n, a, |i, j| ev.kin.columns[i][active[j]]);
                let tau_l = self.length_derivative(x, ev);
                let mut rhs = DMatrix::zeros(n, a + 2);
                rhs.columns_mut(0, a).copy_from(&jt);
                rhs.set_column(a, &tau_l);
                rhs.set_column(a + 1, &ev.tau);
                let y = self.solve_k(ev, &rhs)?;
                let jy = jt.transpose() * &y; // a × (a + 2)
                let jl = stack(&Vector3::zeros(), &(ev.kin.tip.position / l));
                let z = t.rotation.column(2);
                let mut mat = DMatrix::zeros(a + 1, a + 1);
                let mut b = DVector::zeros(a + 1);
                for i in 0..a {
                    for j in 0..a {
                        mat[(i, j)] = jy[(i, j)];
                    }
                    mat[(i, i)] += spring[active[i]];
                    mat[(i, a)] = jl[active[i]] - jy[(i, a)];
                    b[i] = jy[(i, a + 1)] - ev.constraint[active[i]];
                    if active[i] >= 3 {
                        mat[(a, i)] = z[active[i] - 3];
                    }
                }
                b[a] = -ev.constraint[6];
                let sol = mat.lu().solve(&b).ok_or(SingularMatrix::Constraint)?;
                let df = sol.rows(0, a);
                let dl = sol[a];
                let dq = y.columns(0, a) * df - y.column(a) * dl - y.column(a + 1);
                let mut reaction = Vector6::zeros();
                for (j, &c) in active.iter().enumerate() {
                    reaction[c] = df[j];
                }
                Ok(State {
                    q: dq,
                    reaction,
                    length: dl,
                    boundary: None,
                })
            }
        }
    }

    /// The bordered step for K δθ − Aᵀ δλ = −τ, A δθ + C δλ = −e (C diagonal, the
    /// continuation spring): with Y = K⁻¹\[Aᵀ | τ\], δλ = (A Y_A + C)⁻¹ (A Y_τ − e) and
    /// δθ = Y_A δλ − Y_τ.
    fn bordered_step(
        &self,
        ev: &Eval,
        at: &DMatrix<f64>,
        e: &DVector<f64>,
        spring: &DVector<f64>,
    ) -> Result<(DVector<f64>, DVector<f64>), SingularMatrix> {
        let (n, a) = at.shape();
        let mut rhs = DMatrix::zeros(n, a + 1);
        rhs.columns_mut(0, a).copy_from(at);
        rhs.set_column(a, &ev.tau);
        let y = self.solve_k(ev, &rhs)?;
        let ay = at.transpose() * &y;
        let s = ay.columns(0, a) + DMatrix::from_diagonal(spring);
        let rhs_small = ay.column(a) - e;
        let dl = s.lu().solve(&rhs_small).ok_or(SingularMatrix::Constraint)?;
        let dq = y.columns(0, a) * &dl - y.column(a);
        Ok((dl, dq))
    }

    /// ∂τ/∂l: the chain at length l is the l-scaled copy of the unit chain, so ω′ is fixed,
    /// v′ ∝ l, the weights' moments ∝ l² and their forces ∝ l \[CZ18 appendix B, eq. 33\]:
    /// ∂τ_k/∂l = ∂k_k/∂l θ_k − v′_k·f_k/l − ξ′_kᵀ\[2 M_w/l; f_w/l\].
    pub(crate) fn length_derivative(&self, x: &State, ev: &Eval) -> DVector<f64> {
        let l = x.length;
        let mut out = ev.stiffness_dl.component_mul(&x.q);
        for block in &ev.kin.blocks {
            let (_, f) = split(&ev.load_state.joint_wrench(block.element));
            let (mw, fw) = split(&ev.load_state.distal_weight[block.element]);
            let dw = stack(&(mw * (2.0 / l)), &(fw / l));
            for i in 0..block.dim() {
                let c = ev.kin.columns[block.start + i];
                let (_, v) = split(&c);
                out[block.start + i] -= v.dot(&f) / l + c.dot(&dw);
            }
        }
        out
    }

    /// The step scaled so that no rotation coordinate moves more than `max_rot` and no
    /// strain more than 1e-2, and the length by at most 20 %.
    pub(crate) fn step_cap(&self, x: &State, dx: &State, max_rot: f64) -> f64 {
        let chain = self.chain(x.length);
        let mut scale: f64 = 1.0;
        for b in chain.blocks() {
            let limit = match b.kind {
                BlockKind::Prismatic(_) => 1e-2,
                _ => max_rot,
            };
            for i in 0..b.dim() {
                let d = dx.q[b.start + i].abs();
                if d > limit {
                    scale = scale.min(limit / d);
                }
            }
        }
        if dx.length.abs() > 0.2 * x.length {
            scale = scale.min(0.2 * x.length / dx.length.abs());
        }
        scale
    }
}

/// x + α δx.
pub(crate) fn advance_into(x: &State, dx: &State, alpha: f64, out: &mut State) {
    out.q.copy_from(&x.q);
    out.q.axpy(alpha, &dx.q, 1.0);
    out.reaction = x.reaction + dx.reaction * alpha;
    out.length = x.length + dx.length * alpha;
    out.boundary = x.boundary;
}

/// x + α δx.
pub(crate) fn advance(x: &State, dx: &State, alpha: f64) -> State {
    State {
        q: &x.q + &dx.q * alpha,
        reaction: x.reaction + dx.reaction * alpha,
        length: x.length + dx.length * alpha,
        boundary: x.boundary,
    }
}
