//! Energy descent for conservative problems (`docs/solver.md` §4): trust-region Newton on the
//! potential energy in body coordinates, whose Hessian is block tridiagonal. Every accepted
//! step lowers the energy, and a saddle (an unstable equilibrium) is left along its
//! direction of negative curvature, so the iteration ends at a local minimum: a stable
//! equilibrium. (A residual-norm line search can settle on a saddle.)
//!
//! | symbol | identifier |
//! |---|---|
//! | E(x), the potential energy at λ | `energy` |
//! | g = Tᵀτ, H (block tridiagonal) | `gradient`, `hessian` |
//! | M, the elastic metric (H of the unloaded straight rod) | [`metric`] |
//! | Δ, the trust radius in ‖·‖_M | `radius` |
//! | ρ = ΔE / m(s) | `ratio` |

#[cfg(test)]
mod checks;
mod curvature;
mod metric;

pub(crate) use metric::elastic as elastic_metric;
mod objective;
mod trust;

use nalgebra::DVector;

use super::energy::{body_gradient, retract_into, with_block_size};
use super::newton::{Budget, Converged, Failure};
use super::params::SolveParams;
use super::report::State;
use super::system::{Eval, Kind, System};
use curvature::Curvature;
use objective::{Objective, Point};
use trust::TrustRegion;

/// Whether `system` is solved by energy descent: its loads derive from a potential and
/// its tip is free (a held tip is solved by the bordered Newton iteration). The dense
/// oracle ([`LinearSolver::Dense`](super::params::LinearSolver::Dense)) asks for the Newton
/// iteration on the dense matrix instead, so that it stays a baseline of the same problem
/// (the descent works on the block-tridiagonal Hessian, which has no dense twin).
pub(crate) fn applies(system: &System) -> bool {
    matches!(system.kind, Kind::Load)
        && system.loads.is_conservative(system.model.is_planar())
        && system.solver != super::params::LinearSolver::Dense
}

/// The equilibrium iteration for `system` at λ from `start`: energy descent where it
/// applies, the bordered Newton iteration otherwise.
pub(crate) fn equilibrium(
    system: &System,
    lambda: f64,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    if applies(system) {
        minimize(system, lambda, start, params, budget)
    } else {
        super::newton::newton(system, lambda, start, params, budget)
    }
}

/// Trust-region Newton on the energy of `system` at λ from `start`; converged by the same
/// row-wise residual test as [`super::newton::newton`].
pub(crate) fn minimize(
    system: &System,
    lambda: f64,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    minimize_within(system, lambda, false, start, params, budget)
}

/// [`minimize`], its steps kept in B's x–z plane when `in_plane`.
pub(crate) fn minimize_within(
    system: &System,
    lambda: f64,
    in_plane: bool,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    let mut objective = Objective::free(system, lambda);
    if in_plane {
        objective = objective.in_plane();
    }
    with_block_size!(system.model, D => descend::<D>(&objective, start, params, budget))
}

/// Trust-region Newton on a held tip's problem with the continuation spring of compliance
/// scale c as a potential; the converged state carries the spring's wrench as its reaction.
pub(crate) fn minimize_penalised(
    system: &System,
    c: f64,
    in_plane: bool,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    minimize_spring(system, c, None, None, in_plane, start, params, budget)
}

/// [`minimize_penalised`] with the spring shifted to carry the reaction `shift` at the
/// target (an augmented Lagrangian; see `Objective::penalised`), and with its position
/// stiffness along the unit vector `along.0` (in B) raised to `along.1` \[N/m\] when given
/// (a tension stage: `solve::stretch`).
#[allow(
    clippy::too_many_arguments,
    reason = "the spring's scale, shift and stiffening besides the descent's own"
)]
pub(crate) fn minimize_spring(
    system: &System,
    c: f64,
    shift: Option<&nalgebra::Vector6<f64>>,
    along: Option<(&nalgebra::Vector3<f64>, f64)>,
    in_plane: bool,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    let Some(mut objective) = Objective::penalised(system, c, shift) else {
        return minimize_within(system, 1.0, in_plane, start, params, budget);
    };
    if let Some((axis, weight)) = along {
        objective = objective.stiffened_along(axis, weight);
    }
    if in_plane {
        objective = objective.in_plane();
    }
    with_block_size!(system.model, D => descend::<D>(&objective, start, params, budget))
}

fn descend<const D: usize>(
    objective: &Objective,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, Failure> {
    let system = &objective.free;
    let mut x = start;
    let mut point = objective.evaluate(&x);
    let mut next = Point::default();
    let mut history = vec![point.ev.norm];
    let size = x.q.len();
    let done = |mut x: State, point: &Point, iterations: usize, history: Vec<f64>| {
        if let Some(reaction) = objective.reaction(point) {
            x.reaction = reaction;
        }
        Converged {
            state: x,
            iterations,
            history,
            residual: point.ev.norm,
        }
    };
    // a warm start already at an equilibrium (an engine's settled step): the solve that
    // found it judged it, so no Hessian is assembled to confirm it is a minimum
    let warm = x.q.iter().any(|v| *v != 0.0);
    if warm && point.ev.converged(params.tolerance) {
        return Ok(done(x, &point, 0, history));
    }
    let m = metric::elastic::<D>(&point.ev.chain);
    let mut radius = metric::initial_radius(&point.ev.chain);
    let mut curvature = Curvature::<D>::new(system.segments);
    let mut jacobian = Vec::new();
    let mut gradient = DVector::zeros(size);
    let mut region = TrustRegion::<D>::new(size);
    let mut trial = x.clone();
    let mut step_buffer = DVector::zeros(size);
    let fail = |ev: &Eval, reason: String, budget: bool| Failure {
        residual: if ev.norm.is_finite() {
            ev.norm
        } else {
            f64::MAX
        },
        reason,
        budget,
    };
    // how often a stationary point was found to be a saddle and left
    let mut escapes = 0;
    for iteration in 0..=params.max_iterations {
        if point.ev.converged(params.tolerance) {
            // a minimum only if the Hessian is positive definite there; a saddle (the
            // gradient of a symmetric state is exactly zero: a straight rod pushed along
            // its axis) is left along its negative curvature, at most three times
            objective.hessian::<D>(&point, &x.q, &mut curvature, &mut jacobian);
            if escapes >= 3 || curvature.factor(0.0, &m) {
                return Ok(done(x, &point, iteration, history));
            }
            escapes += 1;
        }
        if iteration == params.max_iterations {
            break;
        }
        if budget.exhausted() {
            return Err(fail(&point.ev, budget.ran_out(), true));
        }
        budget.used += 1;
        objective.hessian::<D>(&point, &x.q, &mut curvature, &mut jacobian);
        body_gradient(system.model, &x.q, &point.ev.tau, &mut gradient);
        objective.restrict(&mut gradient);
        let buffer = std::mem::replace(&mut step_buffer, DVector::zeros(0));
        let Some(step) = region.solve(&mut curvature, &m, &gradient, radius, buffer) else {
            return Err(fail(
                &point.ev,
                "the energy Hessian is not finite".into(),
                false,
            ));
        };
        retract_into(system.model, &x.q, &step.s, &mut trial.q);
        if trial.q == x.q {
            // the step is below the rounding of the coordinates
            if point.ev.norm <= params.stall_tolerance {
                return Ok(done(x, &point, iteration + 1, history));
            }
            let reason = format!("the energy-descent step fell below rounding with the residual at {:.1e}: the equilibrium is singular here (a bifurcation or a limit point); move the load or target slightly", point.ev.norm);
            return Err(fail(&point.ev, reason, false));
        }
        objective.evaluate_into(&trial, &mut next);
        // the energy change is below rounding near convergence: judge the step by the model
        let rounding = 1e3 * f64::EPSILON * (point.energy.abs() + next.energy.abs());
        let ratio = if step.predicted >= 0.0 && step.predicted.abs() > rounding {
            // no predicted decrease (a subproblem solved only roughly): shrink and retry
            0.0
        } else if step.predicted.abs() <= rounding {
            if next.energy - point.energy <= rounding {
                1.0
            } else {
                0.0
            }
        } else {
            (next.energy - point.energy) / step.predicted
        };
        if ratio < 0.25 {
            radius = 0.25 * step.norm;
        } else if ratio > 0.75 && step.norm >= 0.9 * radius {
            radius *= 2.0;
        }
        if ratio > 1e-4 && next.ev.norm.is_finite() {
            std::mem::swap(&mut x, &mut trial);
            std::mem::swap(&mut point, &mut next);
            history.push(point.ev.norm);
        }
        step_buffer = step.s;
        if radius.is_nan() || radius <= 0.0 {
            return Err(fail(
                &point.ev,
                "the trust region shrank to nothing".into(),
                false,
            ));
        }
    }
    let reason = format!(
        "energy descent did not converge in the {} iterations a step may take (SolveParams::max_iterations), and shorter steps did not help: raise max_iterations, or approach the target from a nearby solution",
        params.max_iterations
    );
    Err(fail(&point.ev, reason, false))
}
