//! Why a solve failed. Every variant carries the numbers that explain it.

use thiserror::Error;

use super::report::Solution;

/// A failed solve. The caller's previous state is never modified by a failed solve.
#[derive(Clone, Debug, Error)]
pub enum SolveError {
    /// The problem is not well posed (a field out of range).
    #[error("invalid problem: {field}: {message}")]
    Invalid {
        /// The offending field.
        field: &'static str,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// The prescribed tip position is farther from the base than the rod reaches.
    #[error("tip target unreachable: it needs {distance:.6} m of rod from the base, but the rod reaches at most {reach:.6} m")]
    Unreachable {
        /// The length the target needs \[m\]: |p_target − p_base| for a pose or pin, the
        /// effective length l up to the guide for a guide whose equilibrium needs more rod
        /// than it has.
        distance: f64,
        /// The reach: the rod length (times 1 + the allowed axial strain for an extensible rod) \[m\].
        reach: f64,
    },
    /// Newton's method with continuation did not converge.
    #[error("did not converge: {reason}. (The scaled residual was still {residual:.1e} after {iterations} Newton iterations in all, {:.0} % of the way from the straight rod to the load or target.)", .load_fraction * 100.0)]
    Diverged {
        /// Newton iterations spent in all.
        iterations: usize,
        /// The last scaled residual.
        residual: f64,
        /// How far the continuation got (0 to 1).
        load_fraction: f64,
        /// What stopped it.
        reason: String,
    },
    /// No equilibrium exists from the start: a rod held by its contacts alone (a free base
    /// among obstacles) that slides along them, every contact at its friction cone's edge
    /// or the obstacles frictionless, or that touches nothing (a mechanism). The case
    /// format's status `no_equilibrium`, exit code 6; nothing of the rod is reported.
    #[error("no equilibrium: {reason} ({iterations} Newton iterations in all)")]
    NoEquilibrium {
        /// Newton iterations spent in all.
        iterations: usize,
        /// Why nothing holds the rod, with the load left unbalanced.
        reason: String,
    },
    /// An equilibrium was found, but it is unstable and no stable one was found near it.
    #[error("{}", unstable_message(*.min_eigenvalue, solution))]
    Unstable {
        /// The smallest eigenvalue of the (reduced) energy Hessian.
        min_eigenvalue: f64,
        /// The unstable equilibrium, for inspection.
        solution: Box<Solution>,
    },
}

fn unstable_message(min_eigenvalue: f64, solution: &Solution) -> String {
    let negative = match solution.report.stability {
        super::report::Stability::Unstable { negative, .. } => negative,
        _ => 1,
    };
    let hint = if solution.chain.model.is_planar() {
        "; if it is unstable out of its plane, a spatial model (thin, thin-extensible or full) can find where it goes"
    } else {
        ""
    };
    format!(
        "the equilibrium found is unstable: its energy Hessian has {negative} negative eigenvalue{} (the smallest {min_eigenvalue:.3e}), and no stable equilibrium was found near it (the unstable one is in the output){hint}",
        if negative == 1 { "" } else { "s" }
    )
}

/// `v` if finite, else `otherwise`: no error value carries a NaN or an infinity.
fn finite_or(v: f64, otherwise: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        otherwise
    }
}

impl SolveError {
    /// [`SolveError::Diverged`] with its numbers made finite: a residual that is not (the
    /// evaluation overflowed) is reported as `f64::MAX`, a load fraction as 0.
    pub(crate) fn diverged(
        iterations: usize,
        residual: f64,
        load_fraction: f64,
        reason: String,
    ) -> Self {
        SolveError::Diverged {
            iterations,
            residual: finite_or(residual, f64::MAX),
            load_fraction: finite_or(load_fraction, 0.0).clamp(0.0, 1.0),
            reason,
        }
    }

    /// [`SolveError::Unreachable`] with finite numbers (`f64::MAX` for a distance or reach
    /// that is not).
    pub(crate) fn unreachable(distance: f64, reach: f64) -> Self {
        SolveError::Unreachable {
            distance: finite_or(distance, f64::MAX),
            reach: finite_or(reach, f64::MAX),
        }
    }

    /// Whether every number the error carries is finite (its solution's too, if any).
    pub fn is_finite(&self) -> bool {
        match self {
            SolveError::Invalid { .. } | SolveError::NoEquilibrium { .. } => true,
            SolveError::Unreachable { distance, reach } => {
                distance.is_finite() && reach.is_finite()
            }
            SolveError::Diverged {
                residual,
                load_fraction,
                ..
            } => residual.is_finite() && load_fraction.is_finite(),
            SolveError::Unstable {
                min_eigenvalue,
                solution,
            } => min_eigenvalue.is_finite() && solution.is_finite(),
        }
    }

    /// The case format's status word for this error.
    pub fn status(&self) -> &'static str {
        match self {
            SolveError::Invalid { .. } => "invalid",
            SolveError::Unreachable { .. } => "unreachable",
            SolveError::Diverged { .. } => "diverged",
            SolveError::Unstable { .. } => "unstable",
            SolveError::NoEquilibrium { .. } => "no_equilibrium",
        }
    }
}
