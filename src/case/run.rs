//! Solving a validated case: with its fixed n, or with n chosen for a tolerance; timed, and
//! with any non-finite result turned into a failure (the output never holds NaN).

use std::time::Instant;

use super::validate::{Discretisation, ValidCase};
use crate::solve::{
    solve, solve_to_tolerance, Resolution, Solution, SolveError, SolveParams, Stability,
};

/// A converged case.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The equilibrium.
    pub solution: Solution,
    /// How n was chosen, when it was chosen from a tolerance.
    pub resolution: Option<Resolution>,
}

/// What solving a case gave, and how long it took.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The equilibrium, or why there is none. A non-finite equilibrium is
    /// [`SolveError::Diverged`].
    pub result: Result<Solved, SolveError>,
    /// Wall time of the solve alone (not reading, parsing or writing) \[s\].
    pub solve_seconds: f64,
}

/// Solves `case` with `params`.
pub fn solve_case(case: &ValidCase, params: &SolveParams) -> Outcome {
    let start = Instant::now();
    let result = match case.discretisation {
        Discretisation::Segments(_) => solve(&case.problem, params, None).map(|solution| Solved {
            solution,
            resolution: None,
        }),
        Discretisation::Tolerance(tolerance) => {
            solve_to_tolerance(&case.problem, tolerance, params).map(|(solution, resolution)| {
                Solved {
                    solution,
                    resolution: Some(resolution),
                }
            })
        }
    };
    let solve_seconds = start.elapsed().as_secs_f64();
    let result = match result {
        Ok(solved) if !is_finite(&solved.solution) => Err(not_finite(&solved.solution)),
        Ok(solved)
            if solved.resolution.as_ref().is_some_and(|r| {
                !r.estimated_error.is_finite()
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
    Outcome {
        result,
        solve_seconds,
    }
}

/// Whether every number the output prints of `solution` is finite.
pub fn is_finite(solution: &Solution) -> bool {
    let pose_finite = |pose: &nalgebra::Isometry3<f64>| {
        pose.translation.vector.iter().all(|x| x.is_finite())
            && pose.rotation.coords.iter().all(|x| x.is_finite())
    };
    let stability_finite = match solution.report.stability {
        Stability::Stable { min_eigenvalue } | Stability::Unstable { min_eigenvalue, .. } => {
            min_eigenvalue.is_finite()
        }
        Stability::NotAssessed(_) => true,
    };
    solution.is_finite()
        && pose_finite(&solution.tip)
        && solution.end.as_ref().is_none_or(pose_finite)
        && solution.state.length.is_finite()
        && solution.report.residual.is_finite()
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
