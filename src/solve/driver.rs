//! The public entry point [`solve`]: the problem into the base frame, the way to an
//! equilibrium (warm, then from the straight rod), stability, and the results in W.

use super::cold::{from_straight, settle};
use super::continuation::{from_warm, Stopped};
use super::error::SolveError;
use super::express::express;
use super::newton::{Budget, Converged};
use super::params::SolveParams;
use super::problem::Problem;
use super::report::{Report, Solution, Stability};
use super::roll::canonical;
use super::setup::system_of;
use super::stability::{assess, seek_stable_branch, Assessment, AMPLITUDES, FLIP_AMPLITUDES};
use super::system::{Kind, System};
use super::turns::settle_turned;

/// The most Newton iterations the stable-branch search may spend, so that an unstable
/// equilibrium is reported (with why) after a bounded effort.
const SEARCH_BUDGET: usize = 200;

fn diverged(stopped: Stopped, budget: &Budget) -> SolveError {
    SolveError::diverged(
        budget.used,
        stopped.failure.residual,
        stopped.reached,
        stopped.failure.reason,
    )
}

/// Solves one equilibrium problem.
///
/// With `warm` (a previous [`State`](super::State) of a problem of the same model and n),
/// Newton starts there and goes straight for the target; if that fails it follows the
/// boundaries between the problem `warm` solved and this one (at most
/// [`SolveParams::max_warm_iterations`] Newton iterations in all), and only then falls back
/// to continuation from the straight rod. All together spend at most
/// [`SolveParams::max_total_iterations`]. A failed solve returns an error and changes
/// nothing.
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
    warm: Option<&super::State>,
) -> Result<Solution, SolveError> {
    if problem.base != super::base::BaseCondition::Clamp {
        return super::base_outer::solve_base(problem, params, warm);
    }
    let system = system_of(problem, params)?;
    let mut budget = Budget::new(params.max_total_iterations);
    let n = system.chain(system.rod.length).num_coordinates();
    let warm_result = warm.filter(|w| w.q.len() == n && w.length > 0.0).map(|w| {
        let limit = params.max_warm_iterations.min(params.max_total_iterations);
        let mut warm_budget = Budget::new(limit);
        let result = from_warm(&system, w, params, &mut warm_budget);
        budget.used += warm_budget.used;
        result
    });
    let warm_start_lost = matches!(warm_result, Some(Err(_)));
    let (converged, steps, turning_points, judged) = match warm_result {
        Some(Ok((found, steps))) => (found, steps, Vec::new(), None),
        _ => match canonical(&system) {
            // a round rod from the straight rod at its canonical roll, the state found and
            // judged there turned back (`solve::roll`)
            Some(rolled) => {
                let (found, steps, turning) = from_straight(&rolled.system, params, &mut budget)
                    .map_err(|s| diverged(s, &budget))?;
                let (mut found, judged) = judge(&rolled.system, params, found, &mut budget);
                found.state = rolled.back(&found.state);
                (found, steps, turning, Some(judged))
            }
            None => {
                let (found, steps, turning) = from_straight(&system, params, &mut budget)
                    .map_err(|s| diverged(s, &budget))?;
                (found, steps, turning, None)
            }
        },
    };
    let (converged, judged) = match judged {
        Some(judged) => (converged, judged),
        None => judge(&system, params, converged, &mut budget),
    };
    let mut solution = finish(problem, &system, params, converged, judged, steps, &budget);
    if let Ok(s) = &mut solution {
        s.report.turning_points = turning_points;
    }
    match &mut solution {
        Ok(s) => s.report.warm_start_lost = warm_start_lost,
        Err(SolveError::Unstable { solution, .. }) => {
            solution.report.warm_start_lost = warm_start_lost
        }
        Err(_) => {}
    }
    solution
}

/// Assesses the stability of the converged state and, when it is unstable, seeks a stable
/// branch if asked: the state kept, its assessment, and whether the search ran.
fn judge(
    system: &System,
    params: &SolveParams,
    mut converged: Converged,
    budget: &mut Budget,
) -> (Converged, (Assessment, bool)) {
    let mut assessment = assess(system, &converged.state, params);
    let mut searched = false;
    if let (Stability::Unstable { .. }, Some(direction)) =
        (&assessment.stability, assessment.direction.clone())
    {
        if params.seek_stable_branch {
            searched = true;
            // a target given with its turns keeps the linking of the state found: a restart
            // that passed the rod through itself (4π off) is refused (`solve::twist`)
            let linking = system.twisting(&converged.state).linking;
            let restart = |s: &System, start, p: &SolveParams, b: &mut Budget| {
                if s.counts_turns() {
                    return settle_turned(s, start, linking, p, b);
                }
                settle(s, start, p, b)
            };
            let amplitudes: &[f64] = if assessment.out_of_plane {
                &FLIP_AMPLITUDES
            } else {
                &AMPLITUDES
            };
            // the search may spend SEARCH_BUDGET iterations of what is left
            let mut search =
                Budget::new(SEARCH_BUDGET.min(budget.limit - budget.used.min(budget.limit)));
            let found = seek_stable_branch(
                system,
                &converged,
                &direction,
                amplitudes,
                params,
                &mut search,
                restart,
            );
            budget.used += search.used;
            if let Some((c, a)) = found {
                converged = c;
                assessment = a;
            }
        }
    }
    (converged, (assessment, searched))
}

/// Checks the converged state (a guide's length), and expresses it and its assessment in W.
fn finish(
    problem: &Problem,
    system: &System,
    params: &SolveParams,
    mut converged: Converged,
    (assessment, searched): (Assessment, bool),
    steps: usize,
    budget: &Budget,
) -> Result<Solution, SolveError> {
    if let Kind::Guide {
        target: t,
        total_length,
    } = system.kind
    {
        let l = converged.state.length;
        if l > total_length * (1.0 + 1e-12) || l <= 0.0 {
            return Err(SolveError::unreachable(
                if l > 0.0 { l } else { t.position.norm() },
                total_length,
            ));
        }
    }
    converged.state.boundary = Some(system.boundary());
    let stiffness = if params.tip_stiffness {
        system.tip_stiffness(&converged.state)
    } else {
        None
    };
    let report = Report {
        iterations: budget.used,
        continuation_steps: steps,
        residual: converged.residual,
        residual_history: converged.history,
        stability: assessment.stability.clone(),
        stable_branch_search: searched,
        warm_start_lost: false,
        turning_points: Vec::new(),
    };
    let solution = express(problem, system, &converged.state, report, stiffness);
    if !solution.is_finite() {
        return Err(SolveError::diverged(
            budget.used,
            f64::MAX,
            1.0,
            "the result is not finite".into(),
        ));
    }
    match assessment.stability {
        // an unstable verdict has a finite eigenvalue (a NaN is "not assessed")
        Stability::Unstable { min_eigenvalue, .. } if min_eigenvalue.is_finite() => {
            Err(SolveError::Unstable {
                min_eigenvalue,
                solution: Box::new(solution),
            })
        }
        Stability::Unstable { .. } => Err(SolveError::diverged(
            budget.used,
            converged.residual,
            1.0,
            "the stability assessment of the equilibrium found is not finite".into(),
        )),
        _ => Ok(solution),
    }
}
