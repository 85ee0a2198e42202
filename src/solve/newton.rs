//! Damped Newton iterations on one system at one continuation parameter λ, with a
//! merit-function line search and a convergence test that knows the residual's rounding
//! floor.
//!
//! | symbol | identifier |
//! |---|---|
//! | r(x), the scaled residual | `Eval::scaled` |
//! | δx = −J⁻¹ r | `System::step` |
//! | m(x) = ½‖r‖², the merit | `Eval::merit` |
//! | α, the step length | `alpha` |

use super::params::SolveParams;
use super::report::State;
use super::system::{advance_into, Eval, System, Work};

/// Why one Newton run stopped without converging.
#[derive(Clone, Debug)]
pub(crate) struct Failure {
    /// The scaled residual where it stopped (finite; the last finite one).
    pub(crate) residual: f64,
    /// What stopped it, in words a user can act on.
    pub(crate) reason: String,
    /// Whether it stopped because the solve's iteration budget ran out.
    pub(crate) budget: bool,
}

/// A converged Newton run.
#[derive(Clone, Debug)]
pub(crate) struct Converged {
    pub(crate) state: State,
    pub(crate) iterations: usize,
    pub(crate) history: Vec<f64>,
    pub(crate) residual: f64,
}

/// The Newton iterations one solve may spend in all (every continuation step and every
/// restart together).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Budget {
    pub(crate) used: usize,
    pub(crate) limit: usize,
}

impl Budget {
    pub(crate) fn new(limit: usize) -> Self {
        Self { used: 0, limit }
    }
    pub(crate) fn exhausted(&self) -> bool {
        self.used >= self.limit
    }
    /// Why an iteration stopped when the budget ran out: the one message every iteration
    /// (Newton, energy descent, contact) gives.
    pub(crate) fn ran_out(&self) -> String {
        format!(
            "the budget of {} Newton iterations ran out (SolveParams::max_total_iterations): the way to this load or target is long or hard; raise the budget, or solve a nearer problem first and start warm from it",
            self.limit
        )
    }
}

/// Whether the Newton step is below the rounding of the state it would change: then no
/// further iteration can change x, and the residual is at its floor.
fn negligible(x: &State, dx: &State) -> bool {
    let tiny = |d: f64, v: f64| d.abs() <= 8.0 * f64::EPSILON * (1.0 + v.abs());
    x.q.iter().zip(dx.q.iter()).all(|(v, d)| tiny(*d, *v))
        && tiny(dx.length, x.length)
        && x.reaction
            .iter()
            .zip(dx.reaction.iter())
            .all(|(v, d)| d.abs() <= 8.0 * f64::EPSILON * x.reaction.amax().max(v.abs()))
}

/// The storage of one Newton run, kept by a [`super::Solver`] between its solves: the
/// evaluations at x and at the line search's trial point, the trial point and the step, the
/// step's linear-algebra storage and the residual history.
#[derive(Default)]
pub(crate) struct Workspace {
    /// The evaluation at x (on return from [`newton_in`]: at the state it returns).
    pub(crate) ev: Eval,
    trial_ev: Eval,
    trial: State,
    dx: State,
    pub(crate) work: Work,
    /// ‖r‖ after each iteration, the first at the start.
    pub(crate) history: Vec<f64>,
}

/// Newton's method on `system` at continuation parameter λ from `start`.
///
/// Converged when every scaled residual row is within `params.tolerance` of zero above its
/// rounding floor ([`Eval::converged`]), or when the Newton step itself has fallen below the
/// rounding of x with the residual within `params.stall_tolerance` (Newton has reached the
/// attainable accuracy). Each iteration: δx = −J⁻¹r, capped so that no rotation coordinate
/// moves more than `params.max_joint_step`, then halved until the Armijo condition
/// m(x + αδx) ≤ (1 − 10⁻⁴α) m(x) holds (at most 12 halvings).
pub(crate) fn newton(
    system: &System,
    lambda: f64,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    let mut x = start;
    let mut ws = Workspace::default();
    let iterations = newton_in(system, lambda, &mut x, params, budget, &mut ws, false)?;
    Ok(Converged {
        state: x,
        iterations,
        residual: ws.ev.norm,
        history: ws.history,
    })
}

/// [`newton`] on x in place with the storage of `ws` (no allocation once it has this
/// system's size, unless it fails); `evaluated` says that `ws.ev` already holds the
/// evaluation at x and λ. Returns the iterations taken; x is then the equilibrium and
/// `ws.ev` its evaluation. On failure x is where the iteration stopped.
pub(crate) fn newton_in(
    system: &System,
    lambda: f64,
    x: &mut State,
    params: &SolveParams,
    budget: &mut Budget,
    ws: &mut Workspace,
    evaluated: bool,
) -> Result<usize, Failure> {
    if !evaluated {
        system.eval_into(x, lambda, &mut ws.ev);
    }
    ws.history.clear();
    ws.history.push(ws.ev.norm);
    let finite_residual = |ev: &Eval| {
        if ev.norm.is_finite() {
            ev.norm
        } else {
            f64::MAX
        }
    };
    let fail = |ev: &Eval, reason: String, budget: bool| Failure {
        residual: finite_residual(ev),
        reason,
        budget,
    };
    for iteration in 0..=params.max_iterations {
        if ws.ev.converged(params.tolerance) {
            return Ok(iteration);
        }
        if iteration == params.max_iterations {
            break;
        }
        if budget.exhausted() {
            return Err(fail(&ws.ev, budget.ran_out(), true));
        }
        budget.used += 1;
        system
            .step_into(x, &ws.ev, lambda, &mut ws.work, &mut ws.dx)
            .map_err(|e| fail(&ws.ev, e.to_string(), false))?;
        if negligible(x, &ws.dx) {
            if ws.ev.norm <= params.stall_tolerance {
                return Ok(iteration + 1);
            }
            let reason = format!("the Newton step fell below rounding with the residual at {:.1e}: the equilibrium is singular here (a bifurcation or a limit point); move the load or target slightly", ws.ev.norm);
            return Err(fail(&ws.ev, reason, false));
        }
        let mut alpha = system.step_cap(x, &ws.dx, params.max_joint_step);
        let merit = ws.ev.merit();
        let mut accepted = false;
        for _ in 0..12 {
            advance_into(x, &ws.dx, alpha, &mut ws.trial);
            system.eval_into(&ws.trial, lambda, &mut ws.trial_ev);
            // Armijo on ½‖r‖²: the Newton direction has slope −2·merit.
            let te = &ws.trial_ev;
            if te.norm.is_finite() && te.merit() <= (1.0 - 1e-4 * alpha) * merit {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            let reason = "the line search found no decrease of the residual: there may be no equilibrium near this path; check that the target is reachable, or solve a nearer problem first".to_string();
            return Err(fail(&ws.ev, reason, false));
        }
        std::mem::swap(x, &mut ws.trial);
        std::mem::swap(&mut ws.ev, &mut ws.trial_ev);
        ws.history.push(ws.ev.norm);
    }
    let reason = format!(
        "the Newton iteration did not converge in the {} iterations a step may take (SolveParams::max_iterations), and shorter steps did not help: the equilibrium path may fold or end here; raise max_iterations, or approach the target from a nearby solution",
        params.max_iterations
    );
    Err(fail(&ws.ev, reason, false))
}
