//! Choosing n from a requested accuracy \[design §8\].
//!
//! The chain is a second-order discretisation: the centreline error falls as C/n². Two
//! coarse solves at n₁ and n₂ = 2n₁ estimate it by Richardson's rule, e(n₂) ≈ |x(n₁) − x(n₂)|/3
//! (the shape compared at the n₁ + 1 points the two chains share, and for a guide the
//! effective length too), and n = ⌈1.2 · n₂ √(e(n₂)/tol)⌉ meets the tolerance.

use super::driver::solve;
use super::error::SolveError;
use super::params::SolveParams;
use super::problem::Problem;
use super::report::Solution;

/// How n was chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolution {
    /// The n of the returned solution.
    pub segments: usize,
    /// The estimated centreline error of the returned solution, as a fraction of the length.
    pub estimated_error: f64,
    /// The requested tolerance, as a fraction of the length.
    pub tolerance: f64,
}

/// The coarse n₁ of the Richardson estimate.
pub const COARSE_SEGMENTS: usize = 8;
/// The largest n chosen.
pub const MAX_SEGMENTS: usize = 4000;

/// Solves `problem` (ignoring its `segments`) with n chosen so that the centreline error is
/// below `tolerance`·L.
pub fn solve_to_tolerance(
    problem: &Problem,
    tolerance: f64,
    params: &SolveParams,
) -> Result<(Solution, Resolution), SolveError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(SolveError::Invalid {
            field: "tolerance",
            message: format!("must be a positive fraction of the length, got {tolerance}"),
        });
    }
    let at = |segments: usize| {
        solve(
            &Problem {
                segments,
                ..*problem
            },
            params,
            None,
        )
    };
    let (n1, n2) = (COARSE_SEGMENTS, 2 * COARSE_SEGMENTS);
    let coarse = at(n1)?;
    let fine = at(n2)?;
    let length = problem.rod.length;
    let mut diff = coarse
        .shape
        .iter()
        .enumerate()
        .map(|(i, p)| (p - fine.shape[2 * i]).norm())
        .fold(0.0, f64::max);
    if coarse.end.is_some() {
        diff = diff.max((coarse.state.length - fine.state.length).abs());
    }
    let e2 = diff / 3.0 / length;
    let wanted = (1.2 * n2 as f64 * (e2 / tolerance).sqrt()).ceil();
    let segments = (wanted as usize).clamp(n2, MAX_SEGMENTS);
    let estimated_error = e2 * (n2 as f64 / segments as f64).powi(2);
    let solution = if segments == n2 { fine } else { at(segments)? };
    Ok((
        solution,
        Resolution {
            segments,
            estimated_error,
            tolerance,
        },
    ))
}
