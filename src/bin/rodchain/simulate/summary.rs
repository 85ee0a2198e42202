//! What a run of `rodchain simulate` did, in all: printed on stderr at the end.

use std::fmt;

use rodchain::rapier::{Rods, StepReport};

/// One rod over the run.
#[derive(Clone, Debug, Default)]
struct RodSummary {
    name: String,
    model: &'static str,
    segments: usize,
    /// Newton iterations of every converged solve.
    iterations: Vec<usize>,
    /// Steps in which a solve of the rod failed.
    failed_steps: usize,
    /// The rod's failed solves when last seen.
    seen_failures: usize,
    /// The first failure: the step and the message.
    first_failure: Option<(usize, String)>,
    /// The status of the rod's last solve.
    last_status: &'static str,
    /// The largest quasi-static ratio seen at the end of a step, and ω₁ \[rad/s\].
    quasi_static: f64,
    first_frequency: f64,
}

/// The whole run.
#[derive(Clone, Debug, Default)]
pub(crate) struct Summary {
    rods: Vec<RodSummary>,
    steps: usize,
    substeps: usize,
    solve_seconds: f64,
    rapier_seconds: f64,
    wall_seconds: f64,
    /// The largest quasi-static ratio of any rod in any substep.
    quasi_static: f64,
}

impl Summary {
    /// An empty summary of the rods named `rod_names`.
    pub(crate) fn new(rod_names: &[String], rods: &Rods) -> Self {
        Self {
            rods: rod_names
                .iter()
                .map(|n| {
                    let link = rods.by_name(n);
                    RodSummary {
                        name: n.clone(),
                        model: link.map_or("", |l| l.model.name()),
                        segments: link.map_or(0, |l| l.segments),
                        last_status: "not solved",
                        ..RodSummary::default()
                    }
                })
                .collect(),
            ..Self::default()
        }
    }

    /// Adds one step; whether some rod failed in it.
    pub(crate) fn add(&mut self, step: usize, report: &StepReport, rods: &Rods) -> bool {
        self.steps += 1;
        self.substeps += report.substeps;
        self.solve_seconds += report.solve_seconds;
        self.rapier_seconds += report.world_seconds;
        self.quasi_static = self.quasi_static.max(report.quasi_static_ratio);
        let mut failed = false;
        for r in &mut self.rods {
            let Some(link) = rods.by_name(&r.name) else {
                continue;
            };
            r.quasi_static = r.quasi_static.max(link.quasi_static.ratio());
            r.first_frequency = link.quasi_static.first_frequency;
            // failures in any substep of this step, not only the last
            if link.total_failures > r.seen_failures {
                r.seen_failures = link.total_failures;
                r.failed_steps += 1;
                failed = true;
                let message = link.last_error.as_ref().map_or_else(
                    || "a solve failed in one substep of the step; the next converged".to_string(),
                    ToString::to_string,
                );
                r.first_failure.get_or_insert((step, message));
            }
            match (&link.last_error, link.solution()) {
                (Some(e), _) => r.last_status = e.status(),
                (None, Some(s)) if link.failures == 0 => {
                    r.iterations.push(s.report.iterations);
                    r.last_status = "converged";
                }
                _ => r.last_status = "not solved",
            }
        }
        failed
    }

    /// Sets the run's wall time.
    pub(crate) fn finish(&mut self, wall_seconds: f64) {
        self.wall_seconds = wall_seconds;
    }

    /// Whether some rod's last solve failed.
    pub(crate) fn ended_failed(&self) -> bool {
        self.rods.iter().any(|r| r.last_status != "converged")
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "rodchain simulate: {} steps ({} world steps with substeps) in {:.3} s: rods {:.3} s, rapier {:.3} s",
            self.steps, self.substeps, self.wall_seconds, self.solve_seconds, self.rapier_seconds
        )?;
        for r in &self.rods {
            let mut sorted = r.iterations.clone();
            sorted.sort_unstable();
            let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0);
            let max = sorted.last().copied().unwrap_or(0);
            write!(
                f,
                "  {}: {} n = {}; iterations max {max}, median {median}; ",
                r.name, r.model, r.segments
            )?;
            match &r.first_failure {
                None => writeln!(f, "converged at every step")?,
                Some((step, message)) => writeln!(
                    f,
                    "failed in {} steps (first at step {step}: {message}); last step {}",
                    r.failed_steps, r.last_status
                )?,
            }
            writeln!(
                f,
                "    quasi-static: the ends' motion rate reached {:.2e} of the rod's first natural frequency (f₁ = {:.4} Hz; ratio = max(rate/ω₁, acceleration/ω₁²))",
                r.quasi_static,
                r.first_frequency / std::f64::consts::TAU
            )?;
        }
        writeln!(
            f,
            "  the largest quasi-static ratio in any substep: {:.2e} (≪ 1: the rods' own inertia is negligible; near 1 the scene needs rod dynamics)",
            self.quasi_static
        )?;
        Ok(())
    }
}
