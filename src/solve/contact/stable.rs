//! Stability with obstacles and the stable-branch search among them \[contact.md §2b\].
//!
//! | symbol | identifier |
//! |---|---|
//! | ∇²L = K − Σ_c Vᵀ D V: the Newton matrix with the contact forces as dead point loads, less λ_c J_xᵀ H_φ J_x, plus λ_c w wᵀ/F_uu for a contact sliding along its curve | [`lagrangian_hessian`] |
//! | A: the tip's held rows, n_cᵀ J_x per frictionless (or slipping-free) contact with λ_c > 0, J_x (three rows, a pin) per sticking one | [`lagrangian_hessian`] |
//! | the verdict on null(A) | `stability::constrained_verdict` |
//!
//! τ̃ = ∇E − Σ λ_c ∇g_c is the gradient of the Lagrangian L = E − Σ λ_c g_c at fixed forces
//! (the contact forces as dead loads at their points), and its Jacobian, the Newton step's
//! K − VᵀDV (`step`), is ∇²L in joint coordinates: the same judgement as without obstacles,
//! on the manifold where the contacts that carry a force stay closed. A sticking contact is
//! a pin (its material point held, the three rows of J_x); a slipping one is not
//! conservative (not assessed).
//!
//! The search, after an unstable equilibrium of a frictionless problem: the contact Newton
//! iteration restarted from (a) the obstacle-free problem's own answer (the plain solver,
//! which seeks the stable branch by energy descent), pushed out of the obstacles by the
//! contact rows, and (b) the unstable equilibrium moved along its most unstable direction,
//! both ways at growing amplitudes (a start that the straight move from the straight rod,
//! or from the unstable equilibrium, carries through an obstacle's core is not tried: it
//! would end on the obstacle's wrong side; the turned-normal rule of `path` is not used
//! there, as these moves are not small steps and a point may pass by an obstacle's edge on
//! the real path); among the answers left outside every obstacle, the stable
//! one of least energy. With friction the restarts would choose friction's path
//! themselves: the verdict is reported and no search is made.

use nalgebra::{DMatrix, DVector};

use super::super::newton::Budget;
use super::super::params::SolveParams;
use super::super::problem::Problem;
use super::super::report::Stability;
use super::super::stability::{constrained_verdict, Constrained};
use super::super::system::{Kind, System};
use super::super::tangent::Tangent;
use super::eval::{ContactEval, ContactState};
use super::inside::left_inside;
use super::newton::{newton, Reached};
use super::pairs::pair_rows;
use super::path::crossing;
use super::self_path::{left_through, self_crossing};
use super::step::tip_rows;
use crate::contact::Environment;

/// ∇²L at a contact equilibrium and the constraint rows A (see the module's table), or the
/// reason the problem is not conservative there. (∇²L is the Jacobian of τ̃ at fixed
/// forces: checked against its central differences in `contact::tests`.)
pub(super) fn lagrangian_hessian(
    system: &System,
    ce: &ContactEval,
) -> Result<(DMatrix<f64>, DMatrix<f64>), &'static str> {
    let ev = &ce.ev;
    let mut h = Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state).to_dense();
    let n = h.nrows();
    let dofs = system.model.dofs();
    // the tip rows on the tip twist, L; on the joints, B = L J
    let (l, _, _, _) = tip_rows(system, ce, 1.0);
    let b = l * DMatrix::from_fn(6, n, |r, c| ev.kin.columns[c][r]);
    let mut rows: Vec<DVector<f64>> = (0..b.nrows()).map(|i| b.row(i).transpose()).collect();
    for (k, p) in ce.pairs.iter().enumerate() {
        let lam = ce.state.normal_forces[p.slot];
        if !p.kept || lam <= 0.0 {
            continue;
        }
        let sticks = match ce.friction_at(k) {
            Some(f) if !f.law.sticks => {
                return Err("with obstacles: a slipping frictional contact is not conservative")
            }
            Some(_) => true,
            None => false,
        };
        let v = pair_rows(&ev.kin, p, dofs, false);
        let jx = v.rows(0, 3);
        if sticks {
            rows.extend((0..3).map(|i| jx.row(i).transpose()));
            continue;
        }
        rows.push(jx.transpose() * p.proximity.normal);
        h -= jx.transpose() * (p.proximity.hessian * lam) * jx;
        if let Some(fuu) = p.sliding {
            let w = v.row(3);
            h += w.transpose() * w * (lam / fuu);
        }
        if let (Some((_, f2)), 5) = (p.second_slide, v.nrows()) {
            let w = v.row(4);
            h += w.transpose() * w * (lam / f2);
        }
    }
    let a = DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    Ok((h, a))
}

/// The stability of the contact equilibrium `ce`, with its most unstable direction (joint
/// coordinates). Neutral within 16·D·ε·h + 10·√N·r·h of zero (h the largest diagonal entry,
/// r the scaled residual: `docs/solver.md` §3.4's rounding and residual bounds).
pub(crate) fn assess(system: &System, ce: &ContactEval, params: &SolveParams) -> Constrained {
    let not = |reason| Constrained {
        stability: Stability::NotAssessed(reason),
        direction: None,
    };
    if !params.assess_stability {
        return not("stability assessment is switched off");
    }
    if matches!(system.kind, Kind::Load) && !system.loads.is_conservative(system.model.is_planar())
    {
        return not("the load is not conservative (a follower load, or a couple on a spatial rod)");
    }
    if system.chain(system.rod.length).num_coordinates() > DENSE_LIMIT {
        return not("with obstacles: the dense stability judgement is limited to 600 joint coordinates (n = 600 planar, 200 spatial)");
    }
    let (h, a) = match lagrangian_hessian(system, ce) {
        Ok(found) => found,
        Err(reason) => return not(reason),
    };
    let scale = (0..h.nrows())
        .map(|i| h[(i, i)].abs())
        .fold(f64::MIN_POSITIVE, f64::max);
    let d = system.model.dofs() as f64;
    let threshold =
        16.0 * d * f64::EPSILON * scale + 10.0 * (h.nrows() as f64).sqrt() * ce.norm * scale;
    constrained_verdict(&h, &a, threshold)
}

/// The most joint coordinates judged (two N × N symmetric eigen-decompositions, O(N³)).
const DENSE_LIMIT: usize = 600;

/// The amplitudes of the restarts along the unstable direction \[rad, largest joint\].
const AMPLITUDES: [f64; 3] = [0.05, 0.2, 0.6];

/// The iterations the whole search may take.
const SEARCH_BUDGET: usize = 300;

/// A stable equilibrium near the unstable `reached` (see the module's notes), the stable
/// one of least energy among the restarts, with its verdict.
pub(crate) fn seek_stable(
    problem: &Problem,
    system: &System,
    env: &Environment,
    params: &SolveParams,
    reached: &Reached,
    direction: &DVector<f64>,
) -> Option<(Reached, Constrained)> {
    if env.has_friction() {
        return None;
    }
    let mut budget = Budget::new(SEARCH_BUDGET);
    let mut starts = Vec::new();
    let quiet = SolveParams {
        assess_stability: true,
        ..*params
    };
    // (with self-contact the free answer may have passed through itself: no start)
    let free = (!env.self_contact)
        .then(|| super::super::driver::solve(problem, &quiet, None))
        .and_then(Result::ok);
    if let Some(free) = free {
        if free.report.stability.is_stable_or_neutral()
            && free.state.q.len() == reached.state.state.q.len()
        {
            let mut start = ContactState::straight(system, env.obstacles.len());
            start.state.q = free.state.q.clone();
            start.state.length = free.state.length;
            start.state.reaction = reached.state.state.reaction;
            // not a state across an obstacle from the straight rod (the free answer may lie
            // through one: it would be an equilibrium on the obstacle's wrong side)
            let straight = system.eval(&system.cold_start(), 1.0).kin;
            let free_kin = system.eval(&start.state, 1.0).kin;
            if crossing(&straight, &free_kin, env, system.rod.length, false).is_none() {
                starts.push(start);
            }
        }
    }
    let scale = direction.amax().max(f64::MIN_POSITIVE);
    for amplitude in AMPLITUDES {
        for sign in [1.0, -1.0] {
            let mut start = reached.state.clone();
            start.state.q += direction * (sign * amplitude / scale);
            start.anchors.clear();
            let moved = system.eval(&start.state, 1.0).kin;
            let through = env.self_contact
                && self_crossing(&reached.eval.ev.kin, &moved, env.radius, system.rod.length)
                    .is_some();
            if !through
                && crossing(&reached.eval.ev.kin, &moved, env, system.rod.length, false).is_none()
            {
                starts.push(start);
            }
        }
    }
    let mut best: Option<(f64, Reached, Constrained)> = None;
    for start in starts {
        if budget.exhausted() {
            break;
        }
        let Ok(r) = newton(system, env, 1.0, start, params, &mut budget) else {
            continue;
        };
        if left_inside(&r.eval.ev.kin, env, system.rod.length).is_some()
            || left_through(&r.eval.ev.kin, env, system.rod.length).is_some()
        {
            continue;
        }
        let verdict = assess(system, &r.eval, &quiet);
        if !verdict.stability.is_stable_or_neutral() {
            continue;
        }
        let energy = system.energy(&r.state.state);
        if best.as_ref().is_none_or(|(e, _, _)| energy < *e) {
            best = Some((energy, r, verdict));
        }
    }
    best.map(|(_, r, v)| (r, v))
}
