//! Choosing n, and whether to extrapolate, from a requested accuracy.
//!
//! | symbol | identifier |
//! |---|---|
//! | tol (a fraction of L) | `tolerance` |
//! | e(x) (error of a result) | [`Resolution::estimated_error`] |
//! | x_n (the plain solution at n), R(n, 2n) (extrapolated) | [`Solution`], [`Extrapolated`] |
//! | d(a, b) | `Quantity::distance` (`solve::estimate`): for the position, the largest distance between the points two results share, over L |
//!
//! A result's error e is the distance of its tip position from the continuum rod's, over L.
//! Where the tip position is prescribed it has no error, and e measures the next thing a
//! user reads: for a guide, the free end beyond it (|δl|); for a pose or a pin, the largest
//! distance of the centreline points the two results share.
//!
//! Errors follow power laws, e(x_n) ≈ C n⁻ᵖ: p = 2 for the chain (its element is
//! symmetric); for a pair p = 4 where the error expansion has no odd terms and about 3 where
//! the shear joints add one, so the pairs' order is measured, not assumed:
//!
//! 1. **Measure.** Solve at n = 8 (from the straight rod, with the caller's parameters: this
//!    solve picks the branch and checks its stability), then 16, 32 and, when extrapolation
//!    is allowed, 64, each from the last one [`prolong`]ed (a few Newton iterations). From
//!    the last two plain results b, c at 2n, 4n: e(c) = d(b, c)/(2ᵖ − 1), p = 2 (Richardson's
//!    rule). From the pairs a, b, c = R(8, 16), R(16, 32), R(32, 64):
//!    p = log₂(d(a, b)/d(b, c)), clamped to \[2, 6\], and e(c) = d(b, c)/(2ᵖ − 1).
//! 2. **Choose** the cheaper of a plain n = 1.2·n_c·(e(c)/tol)^{1/p} and a pair (m, 2m) from
//!    its own law, both rounded up to multiples of 16 so that every result shares points
//!    with the measured ones. The cost of a warm solve is proportional to n (the O(N) Newton
//!    step, a few iterations): n against m + 2m; a result already in hand costs nothing.
//! 3. **Solve** it, from the last state, and estimate its error a posteriori over the gap
//!    to the finest measured result c at n_c: e(x_n) ≈ d(c, x_n)/((n/n_c)ᵖ − 1). If that
//!    is still above the tolerance, choose again from it (at most twice).
//!
//! Every quantity a user reads (position, tip rotation, the end forces and moments:
//! `solve::estimate`) has its own law from the same results, d replaced by its d_Q, and its
//! own estimate a posteriori over the same gap ([`Resolution::estimates`]). The tolerance
//! bounds the quantity [`ToleranceOn`] names: its law chooses n (for forces or moments,
//! that of the end with the larger error) and its estimate is the one held to the tolerance.

use super::driver::solve;
use super::error::SolveError;
use super::estimate::{Estimates, Measure, Quantity, Sample, ToleranceOn};
use super::params::SolveParams;
use super::problem::Problem;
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
    /// The estimated error of every quantity a user reads (`position` is
    /// `estimated_error`), from the same results.
    pub estimates: Estimates,
    /// The requested tolerance: of the quantity `tolerance_on` names, in its units (a
    /// fraction of the length, rad, or relative).
    pub tolerance: f64,
    /// What the tolerance bounds.
    pub tolerance_on: ToleranceOn,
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

/// The coarse n of the error measurement (then 2n, 4n and 8n).
pub const COARSE_SEGMENTS: usize = 8;
/// The finer chains solved cold, in order, when the coarse one diverges from the straight
/// rod; the first that converges is carried down to `COARSE_SEGMENTS` as its warm start.
const RETRY_SEGMENTS: [usize; 2] = [32, 128];
/// The largest n chosen.
pub const MAX_SEGMENTS: usize = 4000;
/// Chosen n are multiples of this, so that every result shares its chain's points.
const GRID: usize = 2 * COARSE_SEGMENTS;
/// The margin on the predicted n.
const SAFETY: f64 = 1.2;
/// How many times n may be chosen again after an estimate above the tolerance.
const ROUNDS: usize = 2;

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
    solve_to_tolerance_on(
        problem,
        tolerance,
        ToleranceOn::Position,
        params,
        extrapolation,
    )
}

/// [`solve_to_tolerance_with`], the tolerance bounding the quantity `on` names: the
/// position (a fraction of the length), the tip rotation (rad), or the end forces or
/// moments (relative).
pub fn solve_to_tolerance_on(
    problem: &Problem,
    tolerance: f64,
    on: ToleranceOn,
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
    let at = |segments: usize, params: &SolveParams, from: &Solution| {
        let warm = prolong(&from.state, problem.model, segments);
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
    let measure = Measure::of(&problem.tip);
    let length = problem.rod.length;
    let d = |q: Quantity, a: &Sample, b: &Sample| q.distance(measure, a, b, length);
    let allowed = extrapolation == Extrapolation::Allowed;
    // 1. measure: plain results at 8, 16, 32 (and 64), and the pairs between them
    let cold = |segments: usize| {
        let solution = solve(
            &Problem {
                segments,
                ..*problem
            },
            params,
            None,
        )?;
        iterations.set(iterations.get() + solution.report.iterations);
        Ok::<_, SolveError>(solution)
    };
    let first = match cold(COARSE_SEGMENTS) {
        // A coarse chain may not find, from the straight rod, what a finer one reaches (a held
        // tip near full reach: tension decided in layers narrower than an element): solve a
        // finer chain cold and carry its state down to the coarse n.
        Err(error @ SolveError::Diverged { .. }) => RETRY_SEGMENTS
            .iter()
            .find_map(|&n| cold(n).ok())
            .and_then(|fine| at(COARSE_SEGMENTS, params, &fine).ok())
            .ok_or(error)?,
        first => first?,
    };
    let mut levels = vec![first];
    while levels.len() < if allowed { 4 } else { 3 } {
        let last = &levels[levels.len() - 1];
        let next = at(2 * last.chain.segments, &quiet, last)?;
        levels.push(next);
    }
    let pairs = levels
        .windows(2)
        .map(|w| extrapolate(&w[0], &w[1]))
        .collect::<Result<Vec<_>, _>>()?;
    let k = levels.len();
    let plain_laws = Quantity::ALL.map(|q| {
        let [a, b, c] = [&levels[k - 3], &levels[k - 2], &levels[k - 1]].map(Sample::plain);
        Law::fit(
            d(q, &a, &b),
            d(q, &b, &c),
            levels[k - 1].chain.segments,
            // second order: a property of the symmetric element (tests/accuracy.rs); fitting
            // p at n ≤ 64 would catch the pre-asymptotic O(h³) of the shear joints instead
            (2.0, 2.0, 2.0),
        )
    });
    let pair_laws = (pairs.len() >= 3).then(|| {
        let j = pairs.len();
        Quantity::ALL.map(|q| {
            let [a, b, c] = [&pairs[j - 3], &pairs[j - 2], &pairs[j - 1]].map(Sample::richardson);
            Law::fit(
                d(q, &a, &b),
                d(q, &b, &c),
                pairs[j - 1].segments.0,
                (2.0, 6.0, 4.0),
            )
        })
    });
    // the law of the bounded quantity (of forces or moments, the end with the larger error)
    let bounded = |laws: &[Law; 6]| {
        on.quantities()
            .iter()
            .map(|q| laws[*q as usize])
            .fold(None, |best: Option<Law>, law| match best {
                Some(b) if b.base_error >= law.base_error => Some(b),
                _ => Some(law),
            })
            .unwrap_or(laws[0])
    };
    // every quantity's estimate a posteriori over the gap from the base result to x_n
    let estimate = |laws: &[Law; 6], n: usize, base: &Sample, result: &Sample| {
        let mut e = Estimates::default();
        for q in Quantity::ALL {
            e.set(q, laws[q as usize].posteriori(n, d(q, base, result)));
        }
        e
    };
    let plain_law = bounded(&plain_laws);
    let pair_law = pair_laws.as_ref().map(bounded);
    // 2. choose
    let n_plain = plain_law.segments_for(tolerance, MAX_SEGMENTS);
    let pair_choice = pair_law
        .as_ref()
        .map(|law| law.segments_for(tolerance, MAX_SEGMENTS / 2));
    let plain_cost = plain_law.cost(n_plain, 1);
    let use_pair = match (&pair_law, pair_choice) {
        (Some(law), Some(m)) => {
            let pair_cost = law.cost(m, 3);
            pair_cost < plain_cost
                || (pair_cost == plain_cost && law.base_error < plain_law.base_error)
        }
        _ => false,
    };
    // 3. solve, estimate a posteriori, and choose again if the estimate is above tolerance
    let (solution, estimates, extrapolated) = match (use_pair, &pair_law, &pair_laws, pair_choice) {
        (true, Some(law), Some(laws), Some(mut m)) => {
            let base = &pairs[pairs.len() - 1];
            let mut from = levels[k - 1].clone();
            let mut rounds = ROUNDS;
            loop {
                let (coarse, fine, result) = if m == law.base_n {
                    // the pair in hand, its fine half solved again with the caller's parameters
                    let fine = at(2 * m, params, &levels[k - 1])?;
                    (levels[k - 2].clone(), fine, base.clone())
                } else {
                    let coarse = at(m, &quiet, &from)?;
                    let fine = at(2 * m, params, &coarse)?;
                    let result = extrapolate(&coarse, &fine)?;
                    (coarse, fine, result)
                };
                let e = estimate(
                    laws,
                    m,
                    &Sample::richardson(base),
                    &Sample::richardson(&result),
                );
                match law.next(m, e.of(on), tolerance, MAX_SEGMENTS / 2) {
                    Some(bigger) if rounds > 0 => {
                        (rounds, m, from) = (rounds - 1, bigger, coarse);
                    }
                    _ => break (fine, e, Some(result)),
                }
            }
        }
        _ => {
            let base = &levels[k - 1];
            let (mut n, mut from) = (n_plain, base.clone());
            let mut rounds = ROUNDS;
            loop {
                let solution = at(n, params, &from)?;
                let e = estimate(
                    &plain_laws,
                    n,
                    &Sample::plain(base),
                    &Sample::plain(&solution),
                );
                match plain_law.next(n, e.of(on), tolerance, MAX_SEGMENTS) {
                    Some(bigger) if rounds > 0 => {
                        (rounds, n, from) = (rounds - 1, bigger, solution);
                    }
                    _ => break (solution, e, None),
                }
            }
        }
    };
    // the report counts the Newton iterations of every solve above
    let mut solution = solution;
    solution.report.iterations = iterations.get();
    let resolution = Resolution {
        segments: solution.chain.segments,
        estimated_error: estimates.position,
        estimates,
        tolerance,
        tolerance_on: on,
        extrapolated,
    };
    Ok((solution, resolution))
}

/// A measured power law e(n) ≈ C n⁻ᵖ of a sequence of results at n, 2n, 4n = `base_n`.
#[derive(Clone, Copy)]
struct Law {
    /// p, measured and clamped to the range given to [`Law::fit`].
    order: f64,
    /// The n of the finest result measured.
    base_n: usize,
    /// Its estimated error (over L).
    base_error: f64,
    /// d(b, c), the newest measured difference.
    last_gap: f64,
    /// The range p is clamped to.
    range: (f64, f64),
}

impl Law {
    /// From d(a, b) and d(b, c) of three results at n, 2n, 4n = `base_n`: p = log₂ of their
    /// ratio, clamped to \[lo, hi\] (the default where a difference vanishes), and
    /// e(c) = d(b, c)/(2ᵖ − 1).
    fn fit(d_ab: f64, d_bc: f64, base_n: usize, (lo, hi, default): (f64, f64, f64)) -> Self {
        let order = if d_ab > 0.0 && d_bc > 0.0 {
            (d_ab / d_bc).log2().clamp(lo, hi)
        } else {
            default
        };
        Self {
            order,
            base_n,
            base_error: d_bc / (order.exp2() - 1.0),
            last_gap: d_bc,
            range: (lo, hi),
        }
    }

    /// 1.2·n_c·(e(c)/tol)^{1/p}, rounded up to a multiple of 16, from n_c to `most`.
    fn segments_for(&self, tolerance: f64, most: usize) -> usize {
        let n = SAFETY * self.base_n as f64 * (self.base_error / tolerance).powf(1.0 / self.order);
        round(n, self.base_n, most)
    }

    /// The cost of a result at n (`per_n` solves' worth of elements per n); zero in hand.
    fn cost(&self, n: usize, per_n: usize) -> usize {
        if n == self.base_n {
            0
        } else {
            per_n * n
        }
    }

    /// e(x_n) from d(c, x_n): d/((n/n_c)ᵖ − 1), or e(c) itself at n = n_c.
    ///
    /// At n = 2n_c the results at n_c/2, n_c and n continue the measured sequence, whose
    /// newest ratio d(b, c)/d(c, x_n) measures the order again: before the asymptotic range
    /// (a boundary layer one or two elements wide at the coarsest n) the order measured
    /// there is not the one at n. It is clamped to \[lo, min(hi, 4)\]: no result's error
    /// falls faster than h⁴ for long (the h⁴ term of the even expansion is the first a pair
    /// leaves), so a larger ratio is the pre-asymptotic error vanishing. Measured on a
    /// clamp 0.997·L away (planar-extensible, pair (64, 128)): the force error 2.05e-3
    /// against a solve at n = 3200, estimated 7.5 times too high with
    /// the first order (2, from the pre-asymptotic pairs), 2.9 times too low with the newest
    /// ratio unclamped (p = 5.9), within 1.5 with p ≤ 4 (`tests/hard_cases/estimates.rs`).
    fn posteriori(&self, n: usize, d: f64) -> f64 {
        if n <= self.base_n {
            self.base_error
        } else if n == 2 * self.base_n && d > 0.0 && self.last_gap > 0.0 {
            let hi = self.range.1.min(4.0).max(self.range.0);
            let order = (self.last_gap / d).log2().clamp(self.range.0, hi);
            d / (order.exp2() - 1.0)
        } else {
            d / ((n as f64 / self.base_n as f64).powf(self.order) - 1.0)
        }
    }

    /// The next n when `estimate` at n is above the tolerance and n below `most`.
    fn next(&self, n: usize, estimate: f64, tolerance: f64, most: usize) -> Option<usize> {
        if estimate <= tolerance || n >= most {
            return None;
        }
        let bigger = SAFETY * n as f64 * (estimate / tolerance).powf(1.0 / self.order);
        Some(round(bigger, n + GRID, most))
    }
}

/// n rounded up to a multiple of 16, from `least` to `most` (`most` if not finite).
fn round(n: f64, least: usize, most: usize) -> usize {
    let n = if n.is_finite() {
        n.ceil() as usize
    } else {
        most
    };
    (n.div_ceil(GRID) * GRID).clamp(least, most)
}
