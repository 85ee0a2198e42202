//! Solving a validated case: with its fixed n, or with n chosen for a tolerance; timed, and
//! with any non-finite result turned into a failure (the output never holds NaN).

use std::time::Instant;

use super::validate::{Discretisation, ValidCase};
use crate::contact::Environment;
use crate::rod::ElementModel;
use crate::solve::{
    planar_start, solve, solve_free_with_obstacles, solve_to_tolerance_on, solve_with_obstacles,
    BaseCondition, ContactForce, Extrapolation, Problem, Resolution, Solution, SolveError,
    SolveParams, Stability, State, TipCondition, ToleranceOn,
};
use nalgebra::Isometry3;

/// A converged case.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The equilibrium.
    pub solution: Solution,
    /// How n was chosen, when it was chosen from a tolerance.
    pub resolution: Option<Resolution>,
    /// The contacts that carry a force, when the case has obstacles.
    pub contacts: Option<Vec<ContactForce>>,
}

/// What solving a case gave, and how long it took.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The equilibrium, or why there is none. A non-finite equilibrium is
    /// [`SolveError::Diverged`].
    pub result: Result<Solved, SolveError>,
    /// Wall time of the solve alone (not reading, parsing or writing) \[s\].
    pub solve_seconds: f64,
    /// The case's section shape for stresses, and its allowable stress ([`ValidCase::stress`]).
    pub stress: Option<crate::rod::StressModel>,
    /// What the user should know about a converged result (see [`warnings`]).
    pub warnings: Vec<String>,
    /// Whether the base is other than clamped (`base.hold`), so that the output reports the
    /// base frame found.
    pub base_found: bool,
}

/// Solves `case` with `params`. With the model chosen by `auto`, a planar case whose planar
/// equilibrium is unstable (judged in 3-D: out of its plane) and has no stable planar
/// neighbour is solved again with the spatial model `auto` would pick off the plane (thin,
/// or thin-extensible for a held tip): the stable equilibrium may leave the plane, as the
/// arch of a round rod shortened between clamps offset in the plane turns across it. The
/// output's `model` says which model answered.
pub fn solve_case(case: &ValidCase, params: &SolveParams) -> Outcome {
    let start = Instant::now();
    // a free rod among obstacles laid along `start.shape`: its base pose and state
    let laid = case
        .start_shape
        .as_ref()
        .map(|shape| planar_start(&case.problem, shape))
        .transpose();
    let mut result = laid.and_then(|laid| {
        solve_with(
            &case.problem,
            case.discretisation,
            case.tolerance_on,
            &case.environment,
            params,
            laid.as_ref(),
        )
    });
    if let (true, true, None, Err(SolveError::Unstable { solution, .. })) = (
        case.auto_model,
        case.problem.model.is_planar(),
        &case.start_shape,
        &result,
    ) {
        let planar_iterations = solution.report.iterations;
        let spatial = Problem {
            model: ElementModel::least(false, case.problem.model.is_extensible()),
            ..case.problem
        };
        // the output counts every iteration spent; a spatial state unstable too is the
        // answer (judged in the model that can leave the plane), any other spatial failure
        // leaves the planar verdict
        match solve_with(
            &spatial,
            case.discretisation,
            case.tolerance_on,
            &case.environment,
            params,
            None,
        ) {
            Ok(mut solved) => {
                solved.solution.report.iterations += planar_iterations;
                result = Ok(solved);
            }
            Err(SolveError::Unstable {
                min_eigenvalue,
                mut solution,
            }) => {
                solution.report.iterations += planar_iterations;
                result = Err(SolveError::Unstable {
                    min_eigenvalue,
                    solution,
                });
            }
            Err(_) => {}
        }
    }
    let solve_seconds = start.elapsed().as_secs_f64();
    let result = match result {
        Ok(solved) if !is_finite(&solved.solution) => Err(not_finite(&solved.solution)),
        Ok(solved)
            if solved.contacts.iter().flatten().any(|c| {
                !(c.position.iter().chain(&c.normal).chain(&c.force)).all(|v| v.is_finite())
                    || !c.arc_length.is_finite()
            }) =>
        {
            Err(not_finite(&solved.solution))
        }
        Ok(solved)
            if solved.resolution.as_ref().is_some_and(|r| {
                !r.estimated_error.is_finite()
                    || !r.estimates.is_finite()
                    || r.extrapolated.as_ref().is_some_and(|e| !e.is_finite())
            }) =>
        {
            Err(not_finite(&solved.solution))
        }
        Err(SolveError::Unstable { solution, .. }) if !is_finite(&solution) => {
            Err(not_finite(&solution))
        }
        other => other,
    };
    let warnings = match &result {
        Ok(solved) => warnings(&case.problem, solved),
        Err(_) => Vec::new(),
    };
    Outcome {
        result,
        solve_seconds,
        stress: case.stress.clone(),
        warnings,
        base_found: case.problem.base != crate::solve::BaseCondition::Clamp,
    }
}

/// The fewest elements a held tip's boundary layer √(EI/T) may span before its end
/// wrenches are under-resolved.
pub const LAYER_ELEMENTS: f64 = 2.0;

/// Warnings on a converged result: a held tip (pose, pin, guide) whose tension T makes the
/// boundary layer √(EI/T) shorter than [`LAYER_ELEMENTS`] elements (EI the smaller bending
/// stiffness, T the larger of the axial forces at the two ends, the element length that of
/// the coarser solution of an extrapolated pair). A tensioned rod bends only in layers of
/// that width at its held ends, where the end moments and the tension are decided; with
/// fewer elements there they carry errors (measured 19–46 % of the tension at n = 50 near
/// full reach, issue 22) that the position's estimate does not show.
pub fn warnings(problem: &Problem, solved: &Solved) -> Vec<String> {
    if matches!(problem.tip, TipCondition::Load { .. }) {
        return Vec::new();
    }
    turns_warning(problem, &solved.solution)
        .into_iter()
        .chain(layer_warning(problem, solved))
        .collect()
}

/// A target given with its turns (`tip.pose.rotation_vector` φ) whose equilibrium's linking
/// (twist + writhe, [`crate::solve::Twisting`]) differs by π or more from φ·e_z (φ's
/// component along the base axis, the linking of clamps turned about their common axis):
/// the rod passed through itself (without `self_contact`) or the turns were lost.
pub fn turns_warning(problem: &Problem, solution: &Solution) -> Option<String> {
    let TipCondition::TurnedPose {
        rotation_vector, ..
    } = problem.tip
    else {
        return None;
    };
    if problem.model.is_planar() {
        return None;
    }
    let asked = rotation_vector.dot(&(problem.world_from_base.rotation * nalgebra::Vector3::z()));
    let found = solution.twisting();
    ((found.linking - asked).abs() >= std::f64::consts::PI).then(|| {
        format!(
            "the equilibrium's linking (twist {:.4} + writhe {:.4} = {:.4} rad) differs from the turns asked about the base axis ({asked:.4} rad, tip.pose.rotation_vector) by {:.2} rad: turns were lost (the rod passed through itself, which `self_contact` prevents, or the way from the straight rod did not keep them)",
            found.twist,
            found.writhe,
            found.linking,
            found.linking - asked
        )
    })
}

fn layer_warning(problem: &Problem, solved: &Solved) -> Option<String> {
    let s = &solved.solution;
    let along = |pose: &nalgebra::Isometry3<f64>| pose.rotation * nalgebra::Vector3::z();
    let tip_tension = s.tip_wrench.force.dot(&along(&s.tip));
    let base_tension = -s.base_wrench.force.dot(&along(&problem.world_from_base));
    let tension = tip_tension.max(base_tension);
    let ei = problem
        .rod
        .bending_stiffness_x()
        .min(problem.rod.bending_stiffness_y());
    let segments = solved
        .resolution
        .as_ref()
        .and_then(|r| r.extrapolated.as_ref())
        .map_or(s.chain.segments, |e| e.segments.0);
    let element = s.chain.length / segments as f64;
    if tension.is_nan() || tension <= 0.0 {
        return None;
    }
    let layer = (ei / tension).sqrt();
    if layer >= LAYER_ELEMENTS * element {
        return None;
    }
    Some(format!(
        "the held rod's tension {tension:.4e} N makes its boundary layer sqrt(EI/T) = {layer:.3e} m shorter than {LAYER_ELEMENTS} elements of {element:.3e} m (n = {segments}): the end moments and the tension are decided in that layer and may be far less accurate than the position; give `segments` of at least {} or `tolerance_on`: \"force\"",
        (LAYER_ELEMENTS * s.chain.length / layer).ceil()
    ))
}

fn solve_with(
    problem: &Problem,
    discretisation: Discretisation,
    on: ToleranceOn,
    environment: &Environment,
    params: &SolveParams,
    laid: Option<&(Isometry3<f64>, State)>,
) -> Result<Solved, SolveError> {
    match discretisation {
        Discretisation::Segments(_) if !environment.is_empty() => {
            // an unstable equilibrium among the obstacles (no stable one found) is reported
            // as the plain solve reports one: `unstable`, exit 5; a free base is held by the
            // contacts alone, or has no equilibrium (`no_equilibrium`, exit 6)
            let c = if problem.base == BaseCondition::Free {
                solve_free_with_obstacles(problem, environment, params, laid.map(|(b, s)| (b, s)))?
            } else {
                solve_with_obstacles(problem, environment, params, None)?
            };
            if let Stability::Unstable { min_eigenvalue, .. } = c.solution.report.stability {
                return Err(SolveError::Unstable {
                    min_eigenvalue,
                    solution: Box::new(c.solution),
                });
            }
            Ok(Solved {
                solution: c.solution,
                resolution: None,
                contacts: Some(c.contacts),
            })
        }
        Discretisation::Segments(_) => solve(problem, params, None).map(|solution| Solved {
            solution,
            resolution: None,
            contacts: None,
        }),
        Discretisation::Tolerance(tolerance) => {
            solve_to_tolerance_on(problem, tolerance, on, params, Extrapolation::Allowed).map(
                |(solution, resolution)| Solved {
                    solution,
                    resolution: Some(resolution),
                    contacts: None,
                },
            )
        }
    }
}

/// Whether every number the output prints of `solution` is finite.
pub fn is_finite(solution: &Solution) -> bool {
    let pose_finite = |pose: &nalgebra::Isometry3<f64>| {
        pose.translation.vector.iter().all(|x| x.is_finite())
            && pose.rotation.coords.iter().all(|x| x.is_finite())
    };
    let stability_finite = solution
        .report
        .stability
        .min_eigenvalue()
        .is_none_or(f64::is_finite);
    solution.is_finite()
        && pose_finite(&solution.tip)
        && solution.end.as_ref().is_none_or(pose_finite)
        && solution.state.length.is_finite()
        && solution.report.residual.is_finite()
        && solution.report.turning_points.iter().all(|l| l.is_finite())
        && stability_finite
}

fn not_finite(solution: &Solution) -> SolveError {
    SolveError::Diverged {
        iterations: solution.report.iterations,
        residual: solution.report.residual,
        load_fraction: 1.0,
        reason: "the result is not finite".into(),
    }
}
