//! Damped Newton iterations with a merit-function line search, wrapped in adaptive
//! continuation of the load or target \[design §7\]; the public entry point [`solve`].

use super::error::SolveError;
use super::express::express;
use super::params::SolveParams;
use super::problem::Problem;
use super::report::{Report, Solution, Stability, State};
use super::setup::system_of;
use super::stability::{assess, Assessment};
use super::system::{advance, Eval, Kind, System};

/// Why one Newton run stopped without converging.
struct Failure {
    iterations: usize,
    residual: f64,
    reason: String,
}

/// A converged Newton run.
struct Converged {
    state: State,
    iterations: usize,
    history: Vec<f64>,
    residual: f64,
}

/// Newton's method on `system` at continuation parameter λ from `start`.
fn newton(
    system: &System,
    lambda: f64,
    start: State,
    params: &SolveParams,
) -> Result<Converged, Failure> {
    let mut x = start;
    let mut ev = system.eval(&x, lambda);
    let mut history = vec![ev.norm];
    for iteration in 0..=params.max_iterations {
        if ev.norm <= params.tolerance {
            return Ok(Converged {
                state: x,
                iterations: iteration,
                history,
                residual: ev.norm,
            });
        }
        if iteration == params.max_iterations {
            break;
        }
        let dx = system.step(&x, &ev, lambda).map_err(|e| Failure {
            iterations: iteration,
            residual: ev.norm,
            reason: e.to_string(),
        })?;
        let mut alpha = system.step_cap(&x, &dx, params.max_joint_step);
        let merit = ev.merit();
        let mut accepted: Option<(State, Eval)> = None;
        for _ in 0..12 {
            let trial = advance(&x, &dx, alpha);
            let te = system.eval(&trial, lambda);
            // Armijo on ½‖r‖²: the Newton direction has slope −2·merit.
            if te.norm.is_finite() && te.merit() <= (1.0 - 1e-4 * alpha) * merit {
                accepted = Some((trial, te));
                break;
            }
            alpha *= 0.5;
        }
        let Some((trial, te)) = accepted else {
            return Err(Failure {
                iterations: iteration + 1,
                residual: ev.norm,
                reason: "the line search found no decrease of the residual".into(),
            });
        };
        x = trial;
        ev = te;
        history.push(ev.norm);
    }
    Err(Failure {
        iterations: params.max_iterations,
        residual: ev.norm,
        reason: format!("no convergence in {} iterations", params.max_iterations),
    })
}

/// Continuation from the straight rod: λ grows from 0 to 1, doubling its step after an
/// easy success and dividing it by four after a failure; each step starts from the secant
/// prediction through the last two equilibria.
///
/// A held tip starts with λ = 1/8, where its continuation spring is 7× softer than the rod.
/// A step whose equilibrium lies farther from the prediction than
/// [`SolveParams::max_continuation_jump`] is retried with a smaller step: Newton may have
/// jumped to another branch (an inclined compressive load has several).
fn continuation(
    system: &System,
    params: &SolveParams,
    total: &mut usize,
) -> Result<(Converged, usize), SolveError> {
    let mut x = system.cold_start();
    let mut previous: Option<(f64, State)> = None;
    let first = if matches!(system.kind, Kind::Load) {
        1.0
    } else {
        0.125
    };
    let (mut lambda, mut step, mut steps) = (0.0_f64, first, 0usize);
    let mut last = None;
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let start = match &previous {
            Some((lp, xp)) if lambda > *lp => {
                advance(&x, &difference(&x, xp), (target - lambda) / (lambda - lp))
            }
            _ => x.clone(),
        };
        let predicted = system.tip_of(&start);
        match newton(system, target, start, params) {
            Ok(c)
                if step > 1.0 / 64.0
                    && system
                        .tip_of(&c.state)
                        .distance(&predicted, system.rod.length)
                        > params.max_continuation_jump =>
            {
                // converged, but far from the prediction: perhaps on another branch
                *total += c.iterations;
                step *= 0.25;
            }
            Ok(c) => {
                *total += c.iterations;
                steps += 1;
                if c.iterations <= 6 {
                    step *= 2.0;
                }
                previous = Some((lambda, x));
                lambda = target;
                x = c.state.clone();
                last = Some(c);
            }
            Err(f) => {
                *total += f.iterations;
                step *= 0.25;
                if step < params.min_continuation_step {
                    return Err(SolveError::Diverged {
                        iterations: *total,
                        residual: f.residual,
                        load_fraction: lambda,
                        reason: f.reason,
                    });
                }
            }
        }
    }
    last.map(|c| (c, steps))
        .ok_or_else(|| SolveError::Diverged {
            iterations: *total,
            residual: f64::NAN,
            load_fraction: 0.0,
            reason: "no continuation step was taken".into(),
        })
}

/// a − b.
fn difference(a: &State, b: &State) -> State {
    State {
        q: &a.q - &b.q,
        reaction: a.reaction - b.reaction,
        length: a.length - b.length,
    }
}

/// Solves one equilibrium problem.
///
/// With `warm` (a previous [`State`] of a problem of the same model and n), Newton starts
/// there and goes straight for the target; only if that fails does it fall back to
/// continuation from the straight rod. A failed solve returns an error and changes nothing.
///
/// ```
/// use rodchain::math::Wrench;
/// use rodchain::rod::{ElementModel, Material, Rod, Section};
/// use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};
/// use nalgebra::Vector3;
///
/// let rod = Rod {
///     length: 1.0,
///     section: Section::circle(1e-3),
///     material: Material { youngs_modulus: 56e9, shear_modulus: 21.5e9, density: 0.0 },
/// };
/// let ei = rod.bending_stiffness_y();
/// let load = 1e-3 * ei; // α = PL²/EI = 1e-3: the linear regime
/// let tip = TipCondition::Load {
///     wrench: Wrench::new(Vector3::zeros(), Vector3::new(load, 0.0, 0.0)),
///     frame: LoadFrame::World,
/// };
/// let solution = solve(&Problem::new(rod, ElementModel::Planar, 50, tip), &SolveParams::default(), None).unwrap();
/// let expected = load / (3.0 * ei); // δ = PL³/3EI
/// assert!((solution.tip.translation.x - expected).abs() < 1e-3 * expected);
/// ```
pub fn solve(
    problem: &Problem,
    params: &SolveParams,
    warm: Option<&State>,
) -> Result<Solution, SolveError> {
    let system = system_of(problem, params)?;
    let mut total = 0;
    let n = system.chain(system.rod.length).num_coordinates();
    let direct = warm
        .filter(|w| w.q.len() == n && w.length > 0.0)
        .and_then(|w| match newton(&system, 1.0, w.clone(), params) {
            Ok(c) => Some(c),
            Err(f) => {
                total += f.iterations;
                None
            }
        });
    let (converged, steps) = match direct {
        Some(c) => (c, 1),
        None => continuation(&system, params, &mut total)?,
    };
    total += converged.iterations;
    finish(problem, &system, params, converged, steps, total)
}

/// Checks the converged state, assesses stability (seeking a stable branch if asked) and
/// expresses the results in W.
fn finish(
    problem: &Problem,
    system: &System,
    params: &SolveParams,
    mut converged: Converged,
    steps: usize,
    mut total: usize,
) -> Result<Solution, SolveError> {
    if let Kind::Guide(t, total_length) = system.kind {
        let l = converged.state.length;
        if l > total_length * (1.0 + 1e-12) || l <= 0.0 {
            return Err(SolveError::Unreachable {
                distance: t.position.norm(),
                reach: total_length,
            });
        }
    }
    let mut assessment = assess(system, &converged.state, params);
    let mut searched = false;
    if let (Stability::Unstable { .. }, Some(direction)) =
        (&assessment.stability, assessment.direction.clone())
    {
        if params.seek_stable_branch {
            searched = true;
            let scale = direction.amax().max(f64::MIN_POSITIVE);
            'search: for amplitude in [0.05, 0.2, 0.6] {
                for sign in [1.0, -1.0] {
                    let mut start = converged.state.clone();
                    start.q += &direction * (sign * amplitude / scale);
                    if let Ok(c) = newton(system, 1.0, start, params) {
                        total += c.iterations;
                        let a: Assessment = assess(system, &c.state, params);
                        if matches!(a.stability, Stability::Stable { .. }) {
                            converged = c;
                            assessment = a;
                            break 'search;
                        }
                    }
                }
            }
        }
    }
    let stiffness = if params.tip_stiffness {
        system.tip_stiffness(&converged.state)
    } else {
        None
    };
    let report = Report {
        iterations: total,
        continuation_steps: steps,
        residual: converged.residual,
        residual_history: converged.history,
        stability: assessment.stability.clone(),
        stable_branch_search: searched,
    };
    let solution = express(problem, system, &converged.state, report, stiffness);
    if !solution.is_finite() {
        return Err(SolveError::Diverged {
            iterations: total,
            residual: f64::NAN,
            load_fraction: 1.0,
            reason: "the result is not finite".into(),
        });
    }
    match assessment.stability {
        Stability::Unstable { min_eigenvalue, .. } => Err(SolveError::Unstable {
            min_eigenvalue,
            solution: Box::new(solution),
        }),
        _ => Ok(solution),
    }
}
