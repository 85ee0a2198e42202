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
    /// Whether the summary prints the rod's stresses (it has a section shape, and
    /// `--sections` or an allowable stress).
    stresses: bool,
    /// σ_allow \[Pa\], when given.
    allowable: Option<f64>,
    /// The largest von Mises stress over the run \[Pa\]: (σ, step, time, arc length).
    peak: Option<(f64, usize, f64, f64)>,
    /// Steps whose utilisation exceeded 1, and the first of them: (step, time, utilisation).
    exceeded_steps: usize,
    first_exceeded: Option<(usize, f64, f64)>,
}

impl RodSummary {
    /// The stress of the rod's last good solution, at step `step` ending at `time`.
    fn add_stress(&mut self, step: usize, time: f64, link: &rodchain::rapier::RodLink) {
        let Some(peak) = link.stress() else {
            return;
        };
        let vm = peak.stress.von_mises;
        if self.peak.is_none_or(|(p, ..)| vm > p) {
            self.peak = Some((vm, step, time, peak.arc_length));
        }
        if let Some(u) = peak.utilisation.filter(|u| *u > 1.0) {
            self.exceeded_steps += 1;
            self.first_exceeded.get_or_insert((step, time, u));
        }
    }

    /// The summary's stress line of the rod (none when it prints no stresses).
    fn stress_line(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.stresses {
            return Ok(());
        }
        let Some((vm, step, time, s)) = self.peak else {
            return writeln!(
                f,
                "    {}: no converged step to take stresses from",
                self.name
            );
        };
        write!(
            f,
            "    {}: peak von Mises stress {:.1} MPa at s = {s:.4} m, step {step} (t = {time:.4} s)",
            self.name,
            vm * 1e-6
        )?;
        match (self.allowable, self.first_exceeded) {
            (None, _) => writeln!(f),
            (Some(a), None) => writeln!(
                f,
                "; utilisation {:.3} of the allowable {:.1} MPa, never exceeded",
                vm / a,
                a * 1e-6
            ),
            (Some(a), Some((first, t, u))) => writeln!(
                f,
                "; EXCEEDS the allowable {:.1} MPa (utilisation up to {:.3}) in {} steps, first at step {first} (t = {t:.4} s, utilisation {u:.3})",
                a * 1e-6,
                vm / a,
                self.exceeded_steps
            ),
        }
    }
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
    pub(crate) fn new(rod_names: &[String], rods: &Rods, sections: bool) -> Self {
        Self {
            rods: rod_names
                .iter()
                .map(|n| {
                    let link = rods.by_name(n);
                    let model = link.and_then(|l| l.desc.stress.as_ref());
                    let allowable = model.and_then(|m| m.allowable_stress);
                    RodSummary {
                        stresses: model.is_some() && (sections || allowable.is_some()),
                        allowable,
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
    pub(crate) fn add(&mut self, step: usize, time: f64, report: &StepReport, rods: &Rods) -> bool {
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
                    if r.stresses {
                        r.add_stress(step, time, link);
                    }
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
            r.stress_line(f)?;
        }
        writeln!(
            f,
            "  the largest quasi-static ratio in any substep: {:.2e} (≪ 1: the rods' own inertia is negligible; near 1 the scene needs rod dynamics)",
            self.quasi_static
        )?;
        Ok(())
    }
}
