//! Choosing n, and whether to extrapolate, from a requested accuracy \[design §8\].
//!
//! | symbol | identifier |
//! |---|---|
//! | tol (a fraction of L) | `tolerance` |
//! | e(x) (error of a result) | [`Resolution::estimated_error`] |
//! | x_n (the plain solution at n), R(n, 2n) (extrapolated) | [`Solution`], [`Extrapolated`] |
//! | d(a, b) | `distance`: the largest distance between the points two results share, over L |
//!
//! A result's error e is the distance of its tip position from the continuum rod's, over L.
//! Where the tip position is prescribed it has no error, and e measures the next thing a
//! user reads: for a guide, the free end beyond it (|δl|); for a pose or a pin, the largest
//! distance of the centreline points the two results share.
//!
//! 1. **Measure.** Solve at n = 8 (from the straight rod, with the caller's parameters: this
//!    solve picks the branch and checks its stability), 16 and 32 (each from the last one,
//!    [`prolong`]ed). The chain is second order, x_n = x* + C/n² + O(n⁻⁴), so
//!    e(x₃₂) ≈ d(x₁₆, x₃₂)/3; and the extrapolated results are fourth order,
//!    e(R(16, 32)) ≈ d(R(8, 16), R(16, 32))/15.
//! 2. **Choose** the cheaper of a plain n_p = 1.2·32·√(e(x₃₂)/tol) and an extrapolated pair
//!    (m, 2m), m = 1.2·16·(e(R(16, 32))/tol)^¼, both rounded up to multiples of 16 so that
//!    every result shares the 16-element chain's 17 points. The cost of a warm solve is
//!    proportional to n (the O(N) Newton step, a few iterations): n_p against m + 2m. A
//!    result already in hand costs nothing.
//! 3. **Solve** it, from the 32-element state (the pair's fine half from its coarse half),
//!    and estimate its error a posteriori over the widest gap measured:
//!    e(x_n) ≈ d(x₃₂, x_n)/((n/32)² − 1), e(R(m, 2m)) ≈ d(R(16, 32), R(m, 2m))/((m/16)⁴ − 1).

use nalgebra::Point3;

use super::error::SolveError;
use super::newton::solve;
use super::params::SolveParams;
use super::problem::{Problem, TipCondition};
use super::prolong::prolong;
use super::report::Solution;
use super::richardson::{extrapolate, Extrapolated};

/// How n was chosen, and the result's estimated error.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolution {
    /// The n of the returned solution (for an extrapolated result, the finer n of its pair).
    pub segments: usize,
    /// The estimated error of the result (of the extrapolated one when there is one): its
    /// tip position's distance from the continuum rod's, as a fraction of the length (for a
    /// guide, the free end's; for a pose or a pin, whose tip is exact, the centreline's
    /// largest; see the module documentation).
    pub estimated_error: f64,
    /// The requested tolerance, as a fraction of the length.
    pub tolerance: f64,
    /// The Richardson-extrapolated result on (n/2, n), when that was the cheaper way to meet
    /// the tolerance; the returned [`Solution`] is then the one at n, its fine half.
    pub extrapolated: Option<Extrapolated>,
}

/// Whether [`solve_to_tolerance_with`] may answer with an extrapolated result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Extrapolation {
    /// Plain or extrapolated, whichever is estimated to cost less (default).
    #[default]
    Allowed,
    /// Plain solutions only: for a caller that goes on solving at the chosen n (an engine
    /// stepping a rod), where the tolerance must hold without extrapolation.
    Never,
}

/// The coarse n of the error measurement (then 2n and 4n).
pub const COARSE_SEGMENTS: usize = 8;
/// The largest n chosen.
pub const MAX_SEGMENTS: usize = 4000;
/// Chosen n are multiples of this, so that every result shares its chain's points.
const GRID: usize = 2 * COARSE_SEGMENTS;
/// The margin on the predicted n.
const SAFETY: f64 = 1.2;

/// Solves `problem` (ignoring its `segments`) so that its error is below `tolerance`·L,
/// choosing n and whether to extrapolate (see the module documentation). The returned
/// solution's [`Report::iterations`](super::Report::iterations) counts the Newton
/// iterations of every solve this took.
pub fn solve_to_tolerance(
    problem: &Problem,
    tolerance: f64,
    params: &SolveParams,
) -> Result<(Solution, Resolution), SolveError> {
    solve_to_tolerance_with(problem, tolerance, params, Extrapolation::Allowed)
}

/// [`solve_to_tolerance`], with extrapolation allowed or not.
pub fn solve_to_tolerance_with(
    problem: &Problem,
    tolerance: f64,
    params: &SolveParams,
    extrapolation: Extrapolation,
) -> Result<(Solution, Resolution), SolveError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(SolveError::Invalid {
            field: "tolerance",
            message: format!("must be a positive fraction of the length, got {tolerance}"),
        });
    }
    // Intermediate solves are warm and on the branch of the first: stability is assessed on
    // the first and on the returned one only.
    let quiet = SolveParams {
        assess_stability: false,
        ..*params
    };
    let iterations = std::cell::Cell::new(0);
    let at = |segments: usize, params: &SolveParams, from: Option<&Solution>| {
        let warm = from.and_then(|s| prolong(&s.state, problem.model, segments));
        let solution = solve(
            &Problem {
                segments,
                ..*problem
            },
            params,
            warm.as_ref(),
        )?;
        iterations.set(iterations.get() + solution.report.iterations);
        Ok::<_, SolveError>(solution)
    };
    let length = problem.rod.length;
    let measure = Measure::of(&problem.tip);
    let distance = |a: &Points, b: &Points| measure.distance(a, b) / length;
    // 1. measure
    let n0 = COARSE_SEGMENTS;
    let s8 = at(n0, params, None)?;
    let s16 = at(2 * n0, &quiet, Some(&s8))?;
    let s32 = at(4 * n0, &quiet, Some(&s16))?;
    let r16 = extrapolate(&s8, &s16)?;
    let r32 = extrapolate(&s16, &s32)?;
    let plain_32 = distance(&plain(&s16), &plain(&s32)) / 3.0;
    let extrapolated_16 = distance(&richardson(&r16), &richardson(&r32)) / 15.0;
    // 2. choose
    let round = |n: f64, least: usize, most: usize| {
        let n = if n.is_finite() {
            n.ceil() as usize
        } else {
            most
        };
        (n.div_ceil(GRID) * GRID).clamp(least, most)
    };
    let n_plain = round(
        SAFETY * (4 * n0) as f64 * (plain_32 / tolerance).sqrt(),
        4 * n0,
        MAX_SEGMENTS,
    );
    let m = round(
        SAFETY * (2 * n0) as f64 * (extrapolated_16 / tolerance).powf(0.25),
        2 * n0,
        MAX_SEGMENTS / 2,
    );
    let free = |cost: usize, least: usize| if cost == least { 0 } else { cost };
    let plain_cost = free(n_plain, 4 * n0);
    let extrapolated_cost = free(3 * m, 6 * n0);
    let extrapolate_it = extrapolation == Extrapolation::Allowed
        && (extrapolated_cost < plain_cost
            || (extrapolated_cost == plain_cost && extrapolated_16 < plain_32));
    // 3. solve, and estimate a posteriori
    let (solution, estimated_error, extrapolated) = if extrapolate_it {
        if m == 2 * n0 {
            // the pair in hand; solved again with the caller's parameters (zero iterations)
            let fine = at(4 * n0, params, Some(&s32))?;
            (fine, extrapolated_16, Some(r32))
        } else {
            let coarse = at(m, &quiet, Some(&s32))?;
            let fine = at(2 * m, params, Some(&coarse))?;
            let result = extrapolate(&coarse, &fine)?;
            let gap = (m as f64 / (2 * n0) as f64).powi(4) - 1.0;
            let estimate = distance(&richardson(&r32), &richardson(&result)) / gap;
            (fine, estimate, Some(result))
        }
    } else {
        // n_plain = 32: solved again with the caller's parameters (zero iterations)
        let solution = at(n_plain, params, Some(&s32))?;
        let estimate = if n_plain == 4 * n0 {
            plain_32
        } else {
            let gap = (n_plain as f64 / (4 * n0) as f64).powi(2) - 1.0;
            distance(&plain(&s32), &plain(&solution)) / gap
        };
        (solution, estimate, None)
    };
    // the report counts the Newton iterations of every solve above
    let mut solution = solution;
    solution.report.iterations = iterations.get();
    let resolution = Resolution {
        segments: solution.chain.segments,
        estimated_error,
        tolerance,
        extrapolated,
    };
    Ok((solution, resolution))
}

/// The points a result's error is measured on: its centreline (the tip last) and a guide's
/// free end.
struct Points<'a> {
    shape: &'a [Point3<f64>],
    end: Option<Point3<f64>>,
}

fn plain(s: &Solution) -> Points<'_> {
    Points {
        shape: &s.shape,
        end: s.end.map(|e| Point3::from(e.translation.vector)),
    }
}

fn richardson(r: &Extrapolated) -> Points<'_> {
    Points {
        shape: &r.shape,
        end: r.end.map(|e| Point3::from(e.translation.vector)),
    }
}

/// What a result's error is measured on (see the module documentation).
#[derive(Clone, Copy)]
enum Measure {
    /// The tip position (a tip load).
    Tip,
    /// The free end beyond a guide.
    End,
    /// The centreline points two results share (a pose or a pin).
    Centreline,
}

impl Measure {
    fn of(tip: &TipCondition) -> Self {
        match tip {
            TipCondition::Load { .. } => Measure::Tip,
            TipCondition::Guide { .. } => Measure::End,
            TipCondition::Pose(_) | TipCondition::Pin(_) => Measure::Centreline,
        }
    }

    /// d(a, b) \[m\]. Two centrelines of n_a and n_b elements share the g + 1 points at the
    /// multiples of 1/g of the length, g = gcd(n_a, n_b).
    fn distance(self, a: &Points, b: &Points) -> f64 {
        let last = |p: &Points| p.shape[p.shape.len() - 1];
        match self {
            Measure::Tip => (last(a) - last(b)).norm(),
            Measure::End => match (a.end, b.end) {
                (Some(p), Some(q)) => (p - q).norm(),
                _ => (last(a) - last(b)).norm(),
            },
            Measure::Centreline => {
                let (na, nb) = (a.shape.len() - 1, b.shape.len() - 1);
                let g = gcd(na, nb).max(1);
                (0..=g)
                    .map(|i| (a.shape[i * na / g] - b.shape[i * nb / g]).norm())
                    .fold(0.0, f64::max)
            }
        }
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
