//! Solving the links' pending problems: each link is independent once its problem is posed
//! (the problem, its warm state and its result are the link's own), so with the `parallel`
//! feature they are solved across rayon's threads; the world is not touched here.

use std::time::Instant;

use super::collide;
use super::error::StepError;
use super::handle::Arena;
use super::link::RodLink;

/// What one round of solves did, summed over the links.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Solved {
    /// Links whose solve converged.
    pub(crate) solved: usize,
    /// Links whose solve failed (they keep their last good state).
    pub(crate) failed: usize,
    /// The most Newton iterations of one solve.
    pub(crate) max_iterations: usize,
    /// The solves' wall time, summed (over threads, so it can exceed the elapsed time) \[s\].
    pub(crate) seconds: f64,
}

impl Solved {
    fn join(self, other: Self) -> Self {
        Self {
            solved: self.solved + other.solved,
            failed: self.failed + other.failed,
            max_iterations: self.max_iterations.max(other.max_iterations),
            seconds: self.seconds + other.seconds,
        }
    }
}

/// Solves every link with a pending problem with the link's own [`crate::solve::Solver`]
/// (warm-started from its last solution; a settled rod is confirmed by one evaluation); a
/// failure becomes its `last_error`, and the last good solution stays.
pub(crate) fn solve_pending(links: &mut Arena<RodLink>) -> Solved {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if links.values().filter(|l| l.pending.is_some()).count() > 1 {
            return links
                .slots_par_mut()
                .map(solve_one)
                .reduce(Solved::default, Solved::join);
        }
    }
    links
        .values_mut()
        .map(solve_one)
        .fold(Solved::default(), Solved::join)
}

/// One link's solve (nothing to do, and an empty count, if nothing is pending).
fn solve_one(link: &mut RodLink) -> Solved {
    let Some(pending) = link.pending.take() else {
        return Solved::default();
    };
    let start = Instant::now();
    // a colliding rod with colliders near it: the contact solve; otherwise the link's solver
    let result = collide::solve(link, &pending).unwrap_or_else(|| {
        link.solver
            .solve(&pending.problem, &pending.params)
            .map(|s| s.report.iterations)
    });
    link.solve_seconds = start.elapsed().as_secs_f64();
    let mut out = Solved {
        seconds: link.solve_seconds,
        ..Solved::default()
    };
    match result {
        Ok(iterations) => {
            out.solved = 1;
            out.max_iterations = iterations;
            link.solved_relative = pending.relative;
            link.solved_base = Some(pending.problem.world_from_base);
            link.last_error = None;
            link.failures = 0;
        }
        Err(e) => {
            out.failed = 1;
            link.failures += 1;
            link.total_failures += 1;
            link.last_error = Some(StepError::Solve(e));
        }
    }
    out
}
