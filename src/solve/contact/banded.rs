//! The contact step's rows in the local form of `system::kkt`: each pair's rows V_c as
//! M_c s_q + V_c,q δθ_q (the twist of element q's proximal end and element q's own joints),
//! and which linear algebra a step takes.
//!
//! A pair's rows (`pairs::pair_rows`) are Σᵢ aᵢᵀ Λ(xᵢ) ξ′_j over its material points xᵢ and
//! the joints j proximal to each (aᵢ = wᵢ for J_x, w_{u,i} for J_u, and the w row
//! (H x_u)ᵀ J_x + nᵀ J_u): the points of one pair lie in elements q and q + 1 of the
//! proximal count, so every joint before element q moves them all rigidly and
//! M_c = Σᵢ aᵢᵀ Λ(xᵢ).

use std::cell::Cell;

use nalgebra::{DMatrix, DVector, Matrix3x6, Vector3};

use super::super::error::SolveError;
use super::super::loads::point_velocity_map;
use super::super::params::SolveParams;
use super::super::problem::Problem;
use super::super::setup::system_of;
use super::super::structured::SingularMatrix;
use super::super::system::kkt::{point_torques, solve_point_step, PointRows, TipRows};
use super::super::system::System;
use super::super::tangent::Tangent;
use super::eval::{evaluate, pair_force, ContactEval, ContactState};
use super::pairs::Pair;
use super::step::{step, PairPieces, Solved, TipBorder};
use crate::contact::Environment;
use crate::rod::chain::Kinematics;

/// Which linear algebra the contact step takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactLinearSolver {
    /// The banded step where it is cheaper (many pairs carrying a force), the bordered
    /// O(N) sweep otherwise.
    Auto,
    /// Always the bordered sweep (K⁻¹ on 1 + 3|S| + a right-hand sides and a dense system
    /// of the pairs): O(N·|S| + |S|³).
    Bordered,
    /// Always the block-tridiagonal system over the elements: O(N), whatever |S|.
    Banded,
}

thread_local! {
    static CHOICE: Cell<ContactLinearSolver> = const { Cell::new(ContactLinearSolver::Auto) };
}

/// Sets this thread's choice for the contact step (benches and tests compare the two; a
/// solve otherwise takes [`ContactLinearSolver::Auto`]).
pub fn set_contact_linear_solver(choice: ContactLinearSolver) {
    CHOICE.with(|c| c.set(choice));
}

/// Pairs carried from which the banded step is taken under `Auto`. The bordered step costs
/// 1 + 3|S| sweeps of O(N) and an O((4|S|)³) dense solve, the banded one an LU of one block
/// of 10–27 + ~8|S|/n unknowns per element (docs/solver.md §5.3.1): to first order the
/// crossover is in |S| alone. On the heavy rod on a floor (`cargo bench --bench
/// contact_floor`) the two steps cost about the same at n = 50 with ~26 contacts (~50 pairs
/// carried, node and curve), and the banded one is several times faster from n = 100 (~100
/// pairs); a bordered step with 16 supports at n = 200 takes ~1 ms (`cargo bench --bench
/// contact`), a banded one there ~10 ms. So: the banded step from 48 pairs on.
const BANDED_FROM: usize = 48;

/// Whether a step with `carried` pairs takes the banded system.
pub(super) fn banded(carried: usize) -> bool {
    match CHOICE.with(Cell::get) {
        ContactLinearSolver::Auto => carried >= BANDED_FROM,
        ContactLinearSolver::Bordered => false,
        ContactLinearSolver::Banded => true,
    }
}

/// The pair's (q, M_c, V_c,q): rows as `pairs::pair_rows` (3, 4 or 7), M_c rows × 6 and
/// V_c,q rows × dofs; `None` where its points span more than two elements' proximal counts
/// (not a pair of this code: the caller then takes the bordered step).
pub(super) fn local_rows(
    kin: &Kinematics,
    pair: &Pair,
    dofs: usize,
    slide_rows: bool,
) -> Option<(usize, DMatrix<f64>, DMatrix<f64>)> {
    let rows = match (pair.sliding.is_some(), slide_rows) {
        (false, _) => 3,
        (true, false) => 4,
        (true, true) => 7,
    };
    let points = || pair.points.iter().flatten();
    let most = points().map(|w| w.proximal).max()?;
    let least = points().map(|w| w.proximal).min()?;
    if most > least + 1 {
        return None;
    }
    let q = most.saturating_sub(1);
    let first = q * dofs;
    let (mut m_x, mut m_u) = (Matrix3x6::<f64>::zeros(), Matrix3x6::<f64>::zeros());
    let (mut l_x, mut l_u) = (DMatrix::zeros(3, dofs), DMatrix::zeros(3, dofs));
    let mut xu = Vector3::zeros();
    for wp in points() {
        let lam: Matrix3x6<f64> = point_velocity_map(&wp.point);
        xu += wp.point * wp.weight_u;
        m_x += lam * wp.weight;
        m_u += lam * wp.weight_u;
        for c in first..(wp.proximal * dofs).min(first + dofs) {
            let v = lam * kin.columns[c];
            let mut col = l_x.column_mut(c - first);
            col += v * wp.weight;
            let mut col_u = l_u.column_mut(c - first);
            col_u += v * wp.weight_u;
        }
    }
    let mut twist = DMatrix::zeros(rows, 6);
    let mut local = DMatrix::zeros(rows, dofs);
    twist.rows_mut(0, 3).copy_from(&m_x);
    local.rows_mut(0, 3).copy_from(&l_x);
    if rows >= 4 {
        let hxu = pair.proximity.hessian * xu;
        let n = pair.proximity.normal;
        twist
            .row_mut(3)
            .copy_from(&(hxu.transpose() * m_x + n.transpose() * m_u));
        local
            .row_mut(3)
            .copy_from(&(hxu.transpose() * &l_x + n.transpose() * &l_u));
    }
    if rows == 7 {
        twist.rows_mut(4, 3).copy_from(&m_u);
        local.rows_mut(4, 3).copy_from(&l_u);
    }
    Some((q, twist, local))
}

/// The linear solves of one iteration of `solve_with_obstacles` (its Newton step, with the
/// active-set passes of `contact::step`) at `x` under `problem` and `environment`: the
/// active pairs, or `None` where the step is singular. For benches timing the two linear
/// algebras on one step.
pub fn contact_newton_step(
    problem: &Problem,
    environment: &Environment,
    params: &SolveParams,
    x: &ContactState,
) -> Result<Option<usize>, SolveError> {
    let system = system_of(problem, params)?;
    let env = environment.transformed(&problem.world_from_base.inverse());
    let ce = evaluate(&system, &env, x, 1.0);
    Ok(step(&system, &ce.state, &ce, 1.0).ok().map(|(_, m)| m))
}

/// The same step by the block-tridiagonal system over the elements (`system::kkt`), in
/// O(N) whatever the number of pairs; `None` where a pair's rows are not local.
pub(super) fn solve(
    system: &System,
    x: &ContactState,
    ce: &ContactEval,
    tangent: &Tangent,
    carried: &[usize],
    pieces: &[PairPieces],
    (l, e, c): TipBorder,
) -> Result<Option<Solved>, SingularMatrix> {
    let ev = &ce.ev;
    let dofs = system.model.dofs();
    let mut points = Vec::with_capacity(carried.len());
    let mut inactive = Vec::new();
    for (i, &k) in carried.iter().enumerate() {
        let Some((q, twist, local)) =
            local_rows(&ev.kin, &ce.pairs[k], dofs, ce.friction_at(k).is_some())
        else {
            return Ok(None);
        };
        let pc = &pieces[i];
        if pc.n.ncols() == 0 {
            inactive.push((i, pair_force(x, &ce.pairs[k])));
        }
        points.push(PointRows {
            element: q,
            twist,
            local,
            curvature: pc.d.clone(),
            forces: pc.n.clone(),
            row_z: pc.row_z.clone(),
            row_force: pc.row_l.clone(),
            rhs: pc.rhs.clone(),
        });
    }
    let loads: Vec<_> = inactive
        .iter()
        .map(|&(i, f)| (points[i].element, &points[i].twist, &points[i].local, f))
        .collect();
    let r = -&ev.tau - point_torques(&ev.kin, dofs, &loads);
    let tip = TipRows {
        map: l.clone(),
        spring: c.clone(),
        residual: e.clone(),
    };
    let step = solve_point_step(
        tangent,
        &ev.kin,
        dofs,
        system.model.is_planar(),
        &r,
        &points,
        &tip,
    )?;
    let m: usize = pieces.iter().map(|p| p.n.ncols()).sum();
    let mut dl = DVector::zeros(m);
    let mut col = 0;
    for f in &step.forces {
        dl.rows_mut(col, f.len()).copy_from(f);
        col += f.len();
    }
    Ok(Some((step.dq, dl, step.reaction)))
}
