//! The way from a warm start to an equilibrium \[design §7\]: along the boundaries between
//! the one it was solved under and the wanted one (the way from the straight rod is in
//! `cold`).
//!
//! It steps λ from 0 to 1 adaptively: a step is doubled after an easy success (≤ 6 Newton
//! iterations) and divided by four after a failure; each starts from the secant prediction
//! through the last two equilibria; and an equilibrium that lies farther from its prediction
//! than [`SolveParams::max_continuation_jump`] is refused and the step shortened, because
//! Newton may have jumped to another branch (an inclined compressive load has several).

use super::descent::{self, equilibrium};
use super::newton::{Budget, Converged, Failure};
use super::params::SolveParams;
use super::report::State;
use super::system::{advance, System};

/// Where a continuation stopped short.
#[derive(Clone, Debug)]
pub(crate) struct Stopped {
    /// The last failure.
    pub(crate) failure: Failure,
    /// How far λ got (0 to 1).
    pub(crate) reached: f64,
    /// The last equilibrium found, at `reached`, and the steps taken to it (continuation
    /// in λ from the straight rod: where the pseudo-arclength continuation takes over,
    /// `solve::arclength`).
    pub(crate) last: Option<Box<(State, usize)>>,
}

/// a − b (the boundary is a's).
fn difference(a: &State, b: &State) -> State {
    State {
        q: &a.q - &b.q,
        reaction: a.reaction - b.reaction,
        length: a.length - b.length,
        boundary: a.boundary,
    }
}

/// One continuation from `start` (an equilibrium at λ = 0) to λ = 1, where `at(λ)` gives
/// the system and the λ at which Newton evaluates it. Returns the last equilibrium and the
/// number of steps taken.
fn follow<'a>(
    start: State,
    first_step: f64,
    largest: f64,
    at: impl Fn(f64) -> (std::borrow::Cow<'a, System>, f64),
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize), Stopped> {
    let mut x = start;
    let mut previous: Option<(f64, State)> = None;
    let (mut lambda, mut step, mut steps) = (0.0_f64, first_step, 0usize);
    let mut last = None;
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let guess = match &previous {
            Some((lp, xp)) if lambda > *lp => {
                advance(&x, &difference(&x, xp), (target - lambda) / (lambda - lp))
            }
            _ => x.clone(),
        };
        let (system, newton_lambda) = at(target);
        match equilibrium(&system, newton_lambda, guess.clone(), params, budget) {
            Ok(c)
                if step > 1.0 / 64.0
                    && !descent::applies(&system)
                    && system.configuration_distance(&c.state, &guess)
                        > params.max_continuation_jump =>
            {
                // converged, but far from the prediction: perhaps on another branch
                step *= 0.25;
            }
            Ok(c) => {
                steps += 1;
                if c.iterations <= 6 {
                    step = (2.0 * step).min(largest);
                }
                previous = Some((lambda, x));
                lambda = target;
                x = c.state.clone();
                last = Some(c);
            }
            Err(failure) => {
                step *= 0.25;
                if failure.budget || step < params.min_continuation_step {
                    return Err(Stopped {
                        failure,
                        reached: lambda,
                        last: None,
                    });
                }
            }
        }
    }
    last.map(|c| (c, steps)).ok_or_else(|| Stopped {
        failure: Failure {
            residual: f64::MAX,
            reason: "no continuation step was taken".into(),
            budget: false,
        },
        reached: 0.0,
        last: None,
    })
}

/// From a warm start: straight for the target first (one continuation step of λ = 1,
/// the plain warm Newton), then, if that fails, along the boundaries between the one
/// `warm` was solved under and `system`'s (see `solve::boundary`). A warm start without a
/// boundary of the same kind gets the plain warm Newton only.
pub(crate) fn from_warm(
    system: &System,
    warm: &State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize), Stopped> {
    let wanted = system.boundary();
    let solved = warm.boundary.filter(|b| b.towards(&wanted, 1.0).is_some());
    let Some(solved) = solved else {
        return equilibrium(system, 1.0, warm.clone(), params, budget)
            .map(|c| (c, 1))
            .map_err(|failure| Stopped {
                failure,
                reached: 0.0,
                last: None,
            });
    };
    // turns between the two targets: steps of at most a quarter turn, so that the exact
    // constraint's nearest representative is the rotation the path means, and the linking
    // carried along (`solve::twist`)
    let turn = solved.turn_to(&wanted);
    let quarter = std::f64::consts::FRAC_PI_2;
    // (no cap otherwise: the steps double freely, as they always have)
    let largest = if turn > quarter {
        quarter / turn
    } else {
        f64::INFINITY
    };
    // (measured only when there are turns: a settled warm step allocates nothing)
    let expected =
        (turn > 0.0).then(|| system.twisting(warm).linking + turn_along_axis(&solved, &wanted));
    let found = follow(
        warm.clone(),
        largest.min(1.0),
        largest,
        |lambda| match solved.towards(&wanted, lambda) {
            Some(b) if lambda < 1.0 => (std::borrow::Cow::Owned(system.with_boundary(&b)), 1.0),
            _ => (std::borrow::Cow::Borrowed(system), 1.0),
        },
        params,
        budget,
    )?;
    if expected.is_some_and(|lk| !system.keeps_linking(lk, &found.0.state)) {
        return Err(Stopped {
            failure: Failure {
                residual: found.0.residual,
                reason: "the way from the warm start passed the rod through itself (its linking changed by whole turns)".into(),
                budget: false,
            },
            reached: 0.0,
            last: None,
        });
    }
    Ok(found)
}

/// (φ₁ − φ₀)·e_z between two targets given with their turns (B's z: the base axis).
fn turn_along_axis(a: &super::boundary::Boundary, b: &super::boundary::Boundary) -> f64 {
    match (a.kind, b.kind) {
        (super::system::Kind::Pose(ta), super::system::Kind::Pose(tb)) => {
            match (ta.rotation_vector, tb.rotation_vector) {
                (Some(pa), Some(pb)) => pb.z - pa.z,
                _ => 0.0,
            }
        }
        _ => 0.0,
    }
}
