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

impl SolveError {
    /// The case format's status word for this error.
    pub fn status(&self) -> &'static str {
        match self {
            SolveError::Invalid { .. } => "invalid",
            SolveError::Unreachable { .. } => "unreachable",
            SolveError::Diverged { .. } => "diverged",
            SolveError::Unstable { .. } => "unstable",
        }
    }
}
