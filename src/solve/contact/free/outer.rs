//! The outer Newton iteration of a free base among obstacles on r(u) = 0 (module `free`),
//! and what a failure of it means: the rod slides, touches nothing, or the iteration failed.

use nalgebra::DVector;

use super::super::super::error::SolveError;
use super::{At, Free, EDGE, MAX_OUTER, MAX_STEP, TOLERANCE};

impl Free<'_> {
    /// Newton on r(u) = 0 from `at`: for frictionless obstacles (r = ∇E*/S, H symmetric)
    /// the step −Σ vᵢ(vᵢᵀr)/|λᵢ| on H's eigenvectors, downhill in E* (so that an unstable
    /// direction is not climbed: a rope over a frictionless cylinder with unequal sides is
    /// not carried to the equal-sided maximum of its energy); with friction Newton's step
    /// by H's pseudo-inverse. At most [`MAX_STEP`] long, halved until |r| decreases.
    pub(super) fn iterate(&mut self, mut at: At) -> Result<At, (At, SolveError)> {
        let energy = !self.environment.has_friction();
        for _ in 0..MAX_OUTER {
            if at.r.amax() <= TOLERANCE {
                return Ok(at);
            }
            let h = match self.jacobian(&at) {
                Ok(h) => h,
                Err(e) => return Err((at, e)),
            };
            let mut step = if energy {
                let eig = ((&h + h.transpose()) * 0.5).symmetric_eigen();
                // a neutral direction (|λ| within the differences' error of zero: a rod on
                // a frictionless floor sliding along it) is not moved along
                let floor = (1e-8 * eig.eigenvalues.amax()).max(1e-12);
                let mut step = DVector::zeros(at.r.len());
                for (i, lambda) in eig.eigenvalues.iter().enumerate() {
                    if lambda.abs() > floor {
                        let v = eig.eigenvectors.column(i);
                        step -= v * (v.dot(&at.r) / lambda.abs());
                    }
                }
                step
            } else {
                match h
                    .clone()
                    .svd(true, true)
                    .solve(&(-&at.r), 1e-10 * h.amax().max(1e-300))
                {
                    Ok(step) => step,
                    Err(e) => {
                        let error = self.failed(&at, format!("the base's Newton step: {e}"));
                        return Err((at, error));
                    }
                }
            };
            let longest = step.amax();
            if longest > MAX_STEP {
                step *= MAX_STEP / longest;
            }
            let mut accepted = None;
            for _ in 0..12 {
                let b = self.moved(&at.base, &step);
                let x = self.warm(&at, &b);
                if let Ok(next) = self.solve_at(b, x, false) {
                    if next.r.norm() < at.r.norm() {
                        accepted = Some(next);
                        break;
                    }
                }
                step *= 0.5;
            }
            match accepted {
                Some(next) => at = next,
                None => {
                    let error = self.no_step(&at);
                    return Err((at, error));
                }
            }
        }
        let error = self.failed(
            &at,
            format!("the free base's condition was not met in {MAX_OUTER} outer iterations"),
        );
        Err((at, error))
    }

    fn failed(&self, at: &At, reason: String) -> SolveError {
        SolveError::diverged(self.iterations, at.r.amax(), 1.0, reason)
    }

    /// Why no step lowers r at `at`: the rod slides (every contact at its cone's edge, or
    /// frictionless), touches nothing, or the iteration failed.
    fn no_step(&self, at: &At) -> SolveError {
        let contacts = &at.solved.contacts;
        let w = &at.solved.solution.base_wrench;
        let carried = format!(
            "the base would still have to carry {:.3e} N and {:.3e} N·m, and nothing does",
            w.force.norm(),
            w.moment.norm()
        );
        if contacts.is_empty() {
            return SolveError::NoEquilibrium {
                iterations: self.iterations,
                reason: format!("the rod touches no obstacle and nothing holds it: a mechanism, with zero stiffness in every rigid motion (it falls as a whole); {carried}. Lay it on an obstacle (`start`) or hold an end"),
            };
        }
        let at_edge = contacts
            .iter()
            .filter(|c| {
                let mu = self.environment.friction_of(c.obstacle);
                let normal = c.force.dot(&c.normal);
                let tangential = (c.force - c.normal * normal).norm();
                mu == 0.0 || tangential >= (1.0 - EDGE) * mu * normal
            })
            .count();
        if at_edge == contacts.len() {
            let how = if self.environment.has_friction() {
                "every one of its contacts is at its friction cone's edge (‖f_t‖ = μ f_n)"
            } else {
                "the obstacles are frictionless and push only along their normals"
            };
            return SolveError::NoEquilibrium {
                iterations: self.iterations,
                reason: format!(
                    "the rod slides along the obstacles: {how} ({} contacts), and {carried}",
                    contacts.len()
                ),
            };
        }
        self.failed(
            at,
            format!(
                "the free base found no step that lowers its residual ({} of {} contacts at their friction cone's edge)",
                at_edge,
                contacts.len()
            ),
        )
    }
}
