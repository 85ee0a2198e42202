//! The sweep of one problem and model over n, and its tolerance runs.
//!
//! Per n: a cold solve (from the straight rod, best of k), a warm step after a small
//! boundary move (from the cold state, best of k), the dense oracle's cold solve (one run,
//! while the last took under 0.25 s), one forward-kinematics pass (batched, best of 5), the
//! errors; and the extrapolated pair (n, 2n) when 2n is swept too (errors from the two cold
//! solutions; time of `solve_richardson`, cold n then 2n from it).

use indicatif::ProgressBar;
use nalgebra::Translation3;
use rodchain::math::Wrench;
use rodchain::solve::{
    extrapolate, solve, solve_richardson, solve_to_tolerance_with, Extrapolation, LinearSolver,
    Problem, Solution, SolveParams, TipCondition,
};
use serde::Serialize;

use super::measure::{best_time, errors, loglog_slope, time_per_call, Errors, Exact, View};

/// The solver parameters of every timing: the defaults without the stability check (a
/// separate assessment of the equilibrium, which `rodchain solve` runs by default).
pub(crate) fn params() -> SolveParams {
    SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    }
}

/// One n of a sweep.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Row {
    /// n, the elements.
    pub(crate) n: usize,
    /// N, the joint coordinates.
    pub(crate) coordinates: usize,
    /// Newton iterations of the cold solve.
    pub(crate) iterations: usize,
    /// Cold solve, best of k \[s\].
    pub(crate) cold_seconds: f64,
    /// Warm step after the boundary move, best of k \[s\].
    pub(crate) warm_seconds: f64,
    /// Newton iterations of the warm step.
    pub(crate) warm_iterations: usize,
    /// The cold solve with the dense O(N³) oracle (one run) \[s\], while affordable.
    pub(crate) dense_seconds: Option<f64>,
    /// One forward-kinematics pass at the solution \[s\].
    pub(crate) forward_seconds: f64,
    /// The cold solution's errors.
    pub(crate) errors: Errors,
    /// The extrapolated pair (n, 2n), when 2n is swept.
    pub(crate) extrapolated: Option<Pair>,
}

/// An extrapolated pair of a sweep.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Pair {
    /// (n, 2n).
    pub(crate) segments: (usize, usize),
    /// `solve_richardson` from the straight rod, best of k \[s\].
    pub(crate) seconds: f64,
    /// Its errors.
    pub(crate) errors: Errors,
}

/// Fitted log-log slopes of a sweep (see the report for the ranges).
#[derive(Clone, Debug, Default, Serialize)]
pub(crate) struct Slopes {
    /// Headline error against n (plain).
    pub(crate) error: Option<f64>,
    /// Headline error of the pair (n, 2n) against n (n ≤ 40).
    pub(crate) extrapolated_error: Option<f64>,
    /// Cold-solve time against n (n ≥ 40).
    pub(crate) cold_time: Option<f64>,
    /// Warm-step time against n (n ≥ 40).
    pub(crate) warm_time: Option<f64>,
}

/// The sweep of one model.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Series {
    /// The element model's name.
    pub(crate) model: &'static str,
    /// One row per n solved.
    pub(crate) rows: Vec<Row>,
    /// The n whose cold solve failed, and why.
    pub(crate) failures: Vec<(usize, String)>,
    /// Fitted slopes.
    pub(crate) slopes: Slopes,
}

/// `problem` after a small boundary move: loads and weight ×1.01, a held tip moved by
/// 1e-3·L along W's x.
pub(crate) fn moved(problem: &Problem) -> Problem {
    let shift = Translation3::new(1e-3 * problem.rod.length, 0.0, 0.0);
    let tip = match problem.tip {
        TipCondition::Load { wrench, frame } => TipCondition::Load {
            wrench: Wrench::new(wrench.moment * 1.01, wrench.force * 1.01),
            frame,
        },
        TipCondition::Pose(pose) => TipCondition::Pose(shift * pose),
        TipCondition::TurnedPose {
            position,
            rotation_vector,
        } => TipCondition::TurnedPose {
            position: position + shift.vector,
            rotation_vector,
        },
        TipCondition::Pin(p) => TipCondition::Pin(p + shift.vector),
        TipCondition::Guide {
            world_from_guide,
            total_length,
        } => TipCondition::Guide {
            world_from_guide: shift * world_from_guide,
            total_length,
        },
    };
    Problem {
        tip,
        gravity: problem.gravity * 1.01,
        ..*problem
    }
}

/// The largest cold dense solve tried again at the next n \[s\].
const DENSE_LIMIT_SECONDS: f64 = 0.25;

/// Sweeps `problem` (its model set) over `ns`, `repeats` runs per timing.
pub(crate) fn sweep(
    problem: &Problem,
    exact: &Exact,
    ns: &[usize],
    repeats: usize,
    bar: &ProgressBar,
) -> Series {
    let params = params();
    let dense = SolveParams {
        linear_solver: LinearSolver::Dense,
        ..params
    };
    let mut rows = Vec::new();
    let mut solutions: Vec<(usize, Solution)> = Vec::new();
    let mut failures = Vec::new();
    let mut dense_affordable = true;
    for &n in ns {
        bar.set_message(format!("{} n = {n}", problem.model));
        let at_n = Problem {
            segments: n,
            ..*problem
        };
        let (cold_seconds, cold) = best_time(repeats, || solve(&at_n, &params, None));
        let cold = match cold {
            Ok(s) => s,
            Err(e) => {
                failures.push((n, e.to_string()));
                bar.inc(1);
                continue;
            }
        };
        let moved = moved(&at_n);
        let (warm_seconds, warm) = best_time(repeats, || solve(&moved, &params, Some(&cold.state)));
        let warm_iterations = warm.map_or(0, |w| w.report.iterations);
        let dense_seconds = if dense_affordable {
            let (seconds, result) = best_time(1, || solve(&at_n, &dense, None));
            dense_affordable = seconds < DENSE_LIMIT_SECONDS;
            result.ok().map(|_| seconds)
        } else {
            None
        };
        let forward_seconds = time_per_call(5, || cold.chain.forward(&cold.state.q));
        rows.push(Row {
            n,
            coordinates: cold.chain.num_coordinates(),
            iterations: cold.report.iterations,
            cold_seconds,
            warm_seconds,
            warm_iterations,
            dense_seconds,
            forward_seconds,
            errors: errors(&View::plain(&cold), exact, &at_n),
            extrapolated: None,
        });
        solutions.push((n, cold));
        bar.inc(1);
    }
    for row in rows.iter_mut() {
        let find = |n: usize| solutions.iter().find(|(m, _)| *m == n).map(|(_, s)| s);
        let (Some(coarse), Some(fine)) = (find(row.n), find(2 * row.n)) else {
            continue;
        };
        let Ok(result) = extrapolate(coarse, fine) else {
            continue;
        };
        let at_n = Problem {
            segments: row.n,
            ..*problem
        };
        let (seconds, _) = best_time(repeats, || solve_richardson(&at_n, &params, None));
        row.extrapolated = Some(Pair {
            segments: result.segments,
            seconds,
            errors: errors(&View::extrapolated(&result), exact, &at_n),
        });
    }
    let slopes = slopes(&rows);
    Series {
        model: problem.model.name(),
        rows,
        failures,
        slopes,
    }
}

/// Plain error slopes over every n, pair error slopes over coarse n ≤ 40 (beyond, pairs
/// reach the floor of the Newton tolerance, 1e-10 of the scaled residual, near 1e-11 to
/// 1e-8·L); time slopes over n ≥ 40 (below, fixed costs dominate).
fn slopes(rows: &[Row]) -> Slopes {
    let fit = |f: &dyn Fn(&Row) -> Option<f64>, least: usize| {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.n >= least)
            .filter_map(|r| f(r).map(|y| (r.n as f64, y)))
            .collect();
        loglog_slope(&points)
    };
    Slopes {
        error: fit(&|r| Some(r.errors.headline), 0),
        extrapolated_error: fit(
            &|r| {
                r.extrapolated
                    .as_ref()
                    .filter(|p| p.segments.0 <= 40)
                    .map(|p| p.errors.headline)
            },
            0,
        ),
        cold_time: fit(&|r| Some(r.cold_seconds), 40),
        warm_time: fit(&|r| Some(r.warm_seconds), 40),
    }
}

/// One tolerance run.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct ToleranceRow {
    /// The element model's name.
    pub(crate) model: &'static str,
    /// The requested tolerance (a fraction of L).
    pub(crate) tolerance: f64,
    /// Whether extrapolation was allowed.
    pub(crate) extrapolation_allowed: bool,
    /// The n of the returned solution.
    pub(crate) segments: usize,
    /// The pair, when the result is extrapolated.
    pub(crate) pair: Option<(usize, usize)>,
    /// `estimated_error`.
    pub(crate) estimated: f64,
    /// The true headline error.
    pub(crate) error: f64,
    /// estimated / true.
    pub(crate) ratio: f64,
    /// `solve_to_tolerance`, best of k \[s\].
    pub(crate) seconds: f64,
    /// Newton iterations in all.
    pub(crate) iterations: usize,
}

/// `solve_to_tolerance` on `problem` at every tolerance, with and without extrapolation;
/// a failed run is left out and its message returned.
pub(crate) fn tolerances(
    problem: &Problem,
    exact: &Exact,
    tolerances: &[f64],
    repeats: usize,
    bar: &ProgressBar,
) -> (Vec<ToleranceRow>, Vec<String>) {
    let params = params();
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for &tolerance in tolerances {
        for extrapolation in [Extrapolation::Allowed, Extrapolation::Never] {
            bar.set_message(format!("{} tolerance {tolerance:e}", problem.model));
            let (seconds, result) = best_time(repeats, || {
                solve_to_tolerance_with(problem, tolerance, &params, extrapolation)
            });
            bar.inc(1);
            let (solution, resolution) = match result {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!("{}, tolerance {tolerance:e}: {e}", problem.model));
                    continue;
                }
            };
            let view = match &resolution.extrapolated {
                Some(e) => View::extrapolated(e),
                None => View::plain(&solution),
            };
            let error = errors(&view, exact, problem).headline;
            rows.push(ToleranceRow {
                model: problem.model.name(),
                tolerance,
                extrapolation_allowed: extrapolation == Extrapolation::Allowed,
                segments: resolution.segments,
                pair: resolution.extrapolated.as_ref().map(|e| e.segments),
                estimated: resolution.estimated_error,
                error,
                ratio: resolution.estimated_error / error,
                seconds,
                iterations: solution.report.iterations,
            });
        }
    }
    (rows, failures)
}
