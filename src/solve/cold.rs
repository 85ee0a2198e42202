//! The way from the straight rod to an equilibrium (`docs/solver.md` §5).
//!
//! - A free tip under conservative loads: energy descent at the full load, straight from
//!   the unloaded rod (it ends at a local minimum, the natural stable equilibrium).
//! - A held tip (pose, pin, guide) under its weight: energy descent on the rod tied to its
//!   target by the continuation spring at decreasing compliance scales, then the exact
//!   constraint by the bordered Newton iteration, the spring's wrench as the first reaction.
//! - Otherwise (follower loads, couples on a spatial rod), and whenever the above fails:
//!   continuation in λ with the tangent predictor dx/dλ ([`System::tangent`]) and steps sized
//!   by how far each equilibrium lands from its prediction (the deviation grows as the
//!   square of the step), an equilibrium farther than
//!   [`SolveParams::max_continuation_jump`] refused as a possible jump to another branch.

use super::continuation::Stopped;
use super::descent::{self, equilibrium, minimize, minimize_penalised};
use super::newton::{newton, Budget, Converged};
use super::params::SolveParams;
use super::report::State;
use super::system::{advance, Kind, System};

/// The compliance scales c of the spring stages of a held tip (1: the spring as stiff as
/// the rod; 1e-2: the tip within about 1 % of its target's reach).
const SPRING_SCALES: [f64; 2] = [1.0, 1e-2];

/// From the straight, unloaded rod (see the module docs). Returns the equilibrium and the
/// number of continuation steps.
pub(crate) fn from_straight(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize), Stopped> {
    if descent::applies(system) {
        if let Ok(c) = minimize(system, 1.0, system.cold_start(), params, budget) {
            return Ok((c, 1));
        }
    } else if !matches!(system.kind, Kind::Load) {
        if let Some(found) = penalised(system, params, budget) {
            return Ok(found);
        }
    }
    follow_tangent(system, params, budget)
}

/// The spring stages and the exact Newton iteration; `None` if any of them fails (the
/// budget, if spent, stops the fall-back too).
fn penalised(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<(Converged, usize)> {
    let mut x = system.cold_start();
    for &c in &SPRING_SCALES {
        x = minimize_penalised(system, c, x, params, budget).ok()?.state;
    }
    let converged = newton(system, 1.0, x, params, budget).ok()?;
    Some((converged, SPRING_SCALES.len() + 1))
}

/// Continuation in λ from the straight rod with the tangent predictor.
fn follow_tangent(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize), Stopped> {
    let mut x: State = system.cold_start();
    let (mut lambda, mut steps) = (0.0_f64, 0usize);
    let mut tangent = system.tangent(&x, 0.0);
    // the first step: the linear response moved by half the allowed jump
    let mut step = match &tangent {
        Some(t) => {
            let linear = system.configuration_distance(&advance(&x, t, 1.0), &x);
            (0.5 * params.max_continuation_jump / linear.max(f64::MIN_POSITIVE)).min(1.0)
        }
        None => 0.125,
    };
    let mut last = None;
    // the tangent at the previous equilibrium and the step since: the predictor's curvature
    let mut previous: Option<(State, f64)> = None;
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let h = target - lambda;
        let guess = match (&tangent, &previous) {
            // Hermite: x + h t + h²/(2 h₀) (t − t₀)
            (Some(t), Some((t0, h0))) => {
                let bend = advance(t, t0, -1.0);
                advance(&advance(&x, t, h), &bend, h * h / (2.0 * h0))
            }
            (Some(t), None) => advance(&x, t, h),
            _ => x.clone(),
        };
        let r = equilibrium(system, target, guess.clone(), params, budget);
        match r {
            Ok(c) => {
                let deviation = system.configuration_distance(&c.state, &guess);
                if deviation > params.max_continuation_jump && step > params.min_continuation_step {
                    // converged, but far from the prediction: perhaps on another branch
                    step *= (0.5 * (params.max_continuation_jump / deviation).sqrt()).max(0.1);
                    continue;
                }
                steps += 1;
                lambda = target;
                x = c.state.clone();
                previous = tangent.take().map(|t| (t, h));
                tangent = system.tangent(&x, lambda);
                // deviation ∝ step² at least: aim at half the allowed jump
                let grow = (0.5 * params.max_continuation_jump / deviation.max(1e-12)).sqrt();
                step *= grow.clamp(0.5, 3.0);
                last = Some(c);
            }
            Err(failure) => {
                step *= 0.25;
                if failure.budget || step < params.min_continuation_step {
                    return Err(Stopped {
                        failure,
                        reached: lambda,
                    });
                }
            }
        }
    }
    last.map(|c| (c, steps)).ok_or_else(|| Stopped {
        failure: super::newton::Failure {
            residual: f64::MAX,
            reason: "no continuation step was taken".into(),
            budget: false,
        },
        reached: 0.0,
    })
}
