//! The semismooth Newton iteration of a contact problem at one continuation parameter λ,
//! with a merit-function line search \[contact.md §3\].
//!
//! In two stages: to the equilibrium with soft contacts (`eval::path_compliance`, 10⁻⁶/κ of
//! the whole rod), then from there to the one with the local compliance (`eval::compliance`,
//! 10⁻⁶/κ_e of one element) that is the answer.
//!
//! Each iteration: the active set from min(λ_c, κ g_c), the bordered step of
//! [`super::step`], capped like the plain Newton step (no rotation coordinate moves more than
//! `SolveParams::max_joint_step`), then halved until ½‖r‖² decreases (Armijo, at most 16
//! halvings). A pair whose node crosses into an obstacle during a trial raises its
//! complementarity row, and a trial that carries a control point of the centreline through
//! an obstacle (`path::crossing`, a swept test between the two configurations) is not taken,
//! so that no step passes through an obstacle, nor, with self-contact, one element through
//! another (`self_path`); pairs that come and go between iterations
//! change the active set, not the unknowns.

use super::super::newton::{Budget, Failure};
use super::super::params::SolveParams;
use super::super::report::State;
use super::super::system::{advance, System};
use super::eval::{
    anchor_points, compliance, evaluate_with, path_compliance, ContactEval, ContactState,
};
use super::path::crossing;
use super::self_path::{self_crossing, SelfCrossing};
use super::step::step;
use crate::contact::Environment;

/// A converged contact iteration.
pub(crate) struct Reached {
    /// The equilibrium.
    pub(crate) state: ContactState,
    /// Its evaluation.
    pub(crate) eval: ContactEval,
    /// ‖r‖∞ at every iteration.
    pub(crate) history: Vec<f64>,
    /// The largest number of active pairs in a step.
    pub(crate) most_active: usize,
}

/// Full steps the iteration may take after a failed line search before it gives up.
const WATCHDOG: usize = 3;

/// x + α δx for a contact state (the anchors are x's).
pub(super) fn advance_contact(x: &ContactState, dx: &ContactState, alpha: f64) -> ContactState {
    let state: State = advance(&x.state, &dx.state, alpha);
    ContactState {
        state,
        normal_forces: x
            .normal_forces
            .iter()
            .zip(&dx.normal_forces)
            .map(|(l, d)| l + alpha * d)
            .collect(),
        friction_forces: if x.friction_forces.is_empty() && dx.friction_forces.is_empty() {
            Vec::new()
        } else {
            (0..x.normal_forces.len())
                .map(|k| x.friction(k) + dx.friction(k) * alpha)
                .collect()
        },
        anchors: x.anchors.clone(),
    }
}

/// With self-contact, the pair of elements the move from `ce` to `te` carries through each
/// other (`self_path`).
fn through_itself(
    system: &System,
    env: &Environment,
    ce: &ContactEval,
    te: &ContactEval,
) -> Option<SelfCrossing> {
    env.self_contact
        .then(|| self_crossing(&ce.ev.kin, &te.ev.kin, env.radius, system.rod.length))
        .flatten()
}

/// `x` anchored at its own configuration (`eval::anchor_points`), the start of the next
/// solve's slip.
pub(crate) fn reanchored(mut x: ContactState, ce: &ContactEval) -> ContactState {
    x.anchors = anchor_points(&ce.ev.kin);
    x
}

/// Semismooth Newton on the contact problem at λ from `start`.
pub(crate) fn newton(
    system: &System,
    env: &Environment,
    lambda: f64,
    start: ContactState,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Reached, Failure> {
    // the anchor chain: the start's own, else its configuration (fixed over the iteration).
    // Without friction nothing reads it, nor the friction forces: neither is carried through
    // the iteration (the converged state is anchored all the same)
    let mut start = start;
    if env.has_friction() {
        start = start.with_friction_stored();
        if start.anchors.len() != 2 * system.segments + 1 {
            start.anchors = anchor_points(&system.eval(&start.state, lambda).kin);
        }
    } else {
        start.anchors = Vec::new();
    }
    // the way there with the soft contacts of `path_compliance`, then from that equilibrium
    // with the local `compliance` (ε of contact.md §2)
    // (a start already in equilibrium with the local one, a settled warm start, is taken)
    let stiff = compliance(system, env);
    let mut ce = evaluate_with(system, env, &start, lambda, stiff);
    let mut eps = stiff;
    if !ce.converged(params.tolerance) {
        eps = path_compliance(system);
        ce = evaluate_with(system, env, &start, lambda, eps);
    }
    let mut x = ce.state.clone();
    let mut history = vec![ce.norm];
    let mut most_active = 0;
    let fail = |ce: &ContactEval, reason: String, budget: bool| Failure {
        residual: if ce.norm.is_finite() {
            ce.norm
        } else {
            f64::MAX
        },
        reason,
        budget,
    };
    let max_iterations = 2 * params.max_iterations;
    // the watchdog: the state to beat, its merit, and the full steps left to beat it
    let mut watchdog: Option<((ContactState, f64), usize)> = None;
    for iteration in 0..=max_iterations {
        if ce.converged(params.tolerance) && eps != stiff {
            eps = stiff;
            ce = evaluate_with(system, env, &x, lambda, eps);
            x = ce.state.clone();
            watchdog = None;
            history.push(ce.norm);
        }
        if ce.converged(params.tolerance) {
            return Ok(Reached {
                state: reanchored(x, &ce),
                eval: ce,
                history,
                most_active,
            });
        }
        if iteration == max_iterations {
            break;
        }
        if budget.exhausted() {
            return Err(fail(&ce, budget.ran_out(), true));
        }
        budget.used += 1;
        let (dx, active) = step(system, &x, &ce, lambda).map_err(|e| {
            fail(
                &ce,
                format!("{e} (with the contact rows bordered on)"),
                false,
            )
        })?;
        most_active = most_active.max(active);
        let mut alpha = system.step_cap(&x.state, &dx.state, params.max_joint_step);
        let merit = ce.merit();
        let mut accepted = None;
        for _ in 0..16 {
            let trial = advance_contact(&x, &dx, alpha);
            let te = evaluate_with(system, env, &trial, lambda, eps);
            if te.norm.is_finite()
                && te.merit() <= (1.0 - 1e-4 * alpha) * merit
                && crossing(&ce.ev.kin, &te.ev.kin, env, system.rod.length, true).is_none()
                && through_itself(system, env, &ce, &te).is_none()
            {
                accepted = Some((trial, te));
                break;
            }
            alpha *= 0.5;
        }
        let (trial, te) = match accepted {
            Some(found) => {
                watchdog = None;
                found
            }
            None => {
                if ce.norm <= params.stall_tolerance && eps != stiff {
                    // stalled on the way: on to the local compliance from here
                    eps = stiff;
                    ce = evaluate_with(system, env, &x, lambda, eps);
                    x = ce.state.clone();
                    watchdog = None;
                    history.push(ce.norm);
                    continue;
                }
                if ce.norm <= params.stall_tolerance {
                    return Ok(Reached {
                        state: reanchored(x, &ce),
                        eval: ce,
                        history,
                        most_active,
                    });
                }
                // a change of active set can make every damped step worse while the full
                // one is right (the active set is then the solution's): take it, and go back
                // to the best state if WATCHDOG steps do not beat it
                let (best, left) = match watchdog.take() {
                    None => ((x.clone(), ce.merit()), WATCHDOG),
                    Some((best, left)) => (best, left),
                };
                if left == 0 {
                    let reason = format!(
                        "the line search found no decrease of the residual ({:.1e}) with {active} contacts active",
                        ce.norm
                    );
                    return Err(fail(&ce, reason, false));
                }
                let full = advance_contact(
                    &x,
                    &dx,
                    system.step_cap(&x.state, &dx.state, params.max_joint_step),
                );
                let te = evaluate_with(system, env, &full, lambda, eps);
                if !te.norm.is_finite() {
                    return Err(fail(
                        &ce,
                        "a full step left the finite numbers".into(),
                        false,
                    ));
                }
                if let Some(c) = crossing(&ce.ev.kin, &te.ev.kin, env, system.rod.length, true) {
                    let reason = format!(
                        "every step the line search tried carried the rod through obstacle {} ({:.2e} m deep)",
                        c.obstacle, c.depth
                    );
                    return Err(fail(&ce, reason, false));
                }
                if let Some(c) = through_itself(system, env, &ce, &te) {
                    let reason = format!(
                        "every step the line search tried carried the rod through itself (elements {} and {}, {:.2e} m apart on the way)",
                        c.elements.0, c.elements.1, c.distance
                    );
                    return Err(fail(&ce, reason, false));
                }
                watchdog = Some((best, left - 1));
                (full, te)
            }
        };
        let _ = trial;
        x = te.state.clone();
        ce = te;
        if let Some(((_, best_merit), _)) = &watchdog {
            if ce.merit() < *best_merit {
                watchdog = None;
            }
        }
        history.push(ce.norm);
    }
    let reason =
        format!("no convergence in {max_iterations} Newton iterations of one contact step");
    Err(fail(&ce, reason, false))
}
