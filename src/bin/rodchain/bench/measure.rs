//! What one solve is measured by: its errors against the exact answer, and wall times.
//!
//! Errors are dimensionless: positions over the rod length L, forces over EI/L², moments
//! over EI/L (EI the larger bending stiffness).

use std::time::Instant;

use nalgebra::{Point3, Vector3};
use rodchain::math::Wrench;
use rodchain::solve::{Extrapolated, Problem, Solution, TipCondition};
use serde::Serialize;

/// The exact answer of one problem with one element model, in W.
#[derive(Clone, Debug)]
pub(crate) struct Exact {
    /// The tip position (for a guide: the free end beyond it) \[m\].
    pub(crate) tip: Vector3<f64>,
    /// The wrench the outside applies at the tip, moment about the tip point.
    pub(crate) tip_wrench: Wrench,
    /// The wrench the support applies at the base, moment about the base point.
    pub(crate) base_wrench: Wrench,
    /// The centreline at σ = k/m of the effective length, k = 0 … m \[m\].
    pub(crate) shape: Vec<Vector3<f64>>,
}

/// What the headline error (and the tolerance's estimate) measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum Headline {
    /// The tip position (a tip load).
    Tip,
    /// The free end beyond a guide.
    End,
    /// The centreline (a clamped or pinned tip, whose position is exact).
    Centreline,
}

impl Headline {
    /// What a problem's tolerance estimate measures (as `rodchain::solve::resolution` does).
    pub(crate) fn of(tip: &TipCondition) -> Self {
        match tip {
            TipCondition::Load { .. } => Headline::Tip,
            TipCondition::Guide { .. } => Headline::End,
            TipCondition::Pose(_) | TipCondition::TurnedPose { .. } | TipCondition::Pin(_) => {
                Headline::Centreline
            }
        }
    }

    /// The words of the report.
    pub(crate) fn words(self) -> &'static str {
        match self {
            Headline::Tip => "tip position error / L",
            Headline::End => "free-end (effective length) error / L",
            Headline::Centreline => "centreline error / L (the tip is held exactly)",
        }
    }
}

/// The errors of one result.
#[derive(Clone, Copy, Debug, Serialize)]
pub(crate) struct Errors {
    /// The headline error (see [`Headline`]).
    pub(crate) headline: f64,
    /// The tip (or guide end) position error / L; none where the tip is held.
    pub(crate) tip: Option<f64>,
    /// The largest error of the end wrenches (forces over EI/L², moments over EI/L).
    pub(crate) wrench: f64,
    /// The largest centreline error / L, at the points shared with the exact grid.
    pub(crate) shape: f64,
}

/// The parts of a result that are measured: a plain solution or an extrapolated one.
pub(crate) struct View<'a> {
    tip: Vector3<f64>,
    end: Option<Vector3<f64>>,
    tip_wrench: Wrench,
    base_wrench: Wrench,
    shape: &'a [Point3<f64>],
}

impl<'a> View<'a> {
    /// A plain solution.
    pub(crate) fn plain(s: &'a Solution) -> Self {
        Self {
            tip: s.tip.translation.vector,
            end: s.end.map(|e| e.translation.vector),
            tip_wrench: s.tip_wrench,
            base_wrench: s.base_wrench,
            shape: &s.shape,
        }
    }

    /// An extrapolated result.
    pub(crate) fn extrapolated(e: &'a Extrapolated) -> Self {
        Self {
            tip: e.tip.translation.vector,
            end: e.end.map(|e| e.translation.vector),
            tip_wrench: e.tip_wrench,
            base_wrench: e.base_wrench,
            shape: &e.shape,
        }
    }

    /// The tip position, or for a guide its free end.
    pub(crate) fn tip_or_end(&self) -> Vector3<f64> {
        self.end.unwrap_or(self.tip)
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// The errors of `view`, a result of `problem`, against `exact`.
pub(crate) fn errors(view: &View, exact: &Exact, problem: &Problem) -> Errors {
    let length = problem.rod.length;
    let ei = problem
        .rod
        .bending_stiffness_x()
        .max(problem.rod.bending_stiffness_y());
    let (force_scale, moment_scale) = (ei / (length * length), ei / length);
    let headline = Headline::of(&problem.tip);
    let tip = match headline {
        Headline::Centreline => None,
        Headline::Tip | Headline::End => Some((view.tip_or_end() - exact.tip).norm() / length),
    };
    let wrench = [
        (view.tip_wrench, exact.tip_wrench),
        (view.base_wrench, exact.base_wrench),
    ]
    .iter()
    .map(|(a, b)| {
        ((a.force - b.force).norm() / force_scale).max((a.moment - b.moment).norm() / moment_scale)
    })
    .fold(0.0, f64::max);
    let (n, m) = (view.shape.len() - 1, exact.shape.len() - 1);
    let g = gcd(n, m).max(1);
    let shape = (0..=g)
        .map(|i| (view.shape[i * n / g].coords - exact.shape[i * m / g]).norm())
        .fold(0.0, f64::max)
        / length;
    Errors {
        headline: tip.unwrap_or(shape),
        tip,
        wrench,
        shape,
    }
}

/// A run longer than this is timed once.
const SLOW_SECONDS: f64 = 0.25;

/// The best (least) wall time of `repeats` runs of `run` \[s\] (one run if the first is
/// slower than 0.25 s) and the last run's output. The least, not the median: on a shared
/// machine other work only ever adds time.
pub(crate) fn best_time<T>(repeats: usize, mut run: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(repeats);
    let mut last;
    loop {
        let start = Instant::now();
        last = run();
        times.push(start.elapsed().as_secs_f64());
        if times.len() >= repeats.max(1) || times[0] > SLOW_SECONDS {
            break;
        }
    }
    (times.iter().copied().fold(f64::INFINITY, f64::min), last)
}

/// The time of one call of `call` \[s\]: calls batched to at least 1 ms (for kernels far
/// shorter than the clock's resolution matters), the best of `repeats` batches.
pub(crate) fn time_per_call<T>(repeats: usize, mut call: impl FnMut() -> T) -> f64 {
    let mut batch = 1usize;
    loop {
        let start = Instant::now();
        for _ in 0..batch {
            std::hint::black_box(call());
        }
        if start.elapsed().as_secs_f64() >= 1e-3 || batch >= 1 << 20 {
            break;
        }
        batch *= 2;
    }
    (0..repeats.max(1))
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                std::hint::black_box(call());
            }
            start.elapsed().as_secs_f64() / batch as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// The least-squares slope of log y against log x over the points with finite, positive
/// values; none with fewer than three.
pub(crate) fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if logs.len() < 3 {
        return None;
    }
    let k = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / k, b + y / k));
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    Some(sxy / sxx)
}
