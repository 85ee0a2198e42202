//! The outer Newton iteration of a free base among obstacles on r(u) = 0 (module `free`),
//! and what a failure of it means: the rod slides, touches nothing, or the iteration failed.

use nalgebra::DVector;

use super::super::super::error::SolveError;
use super::{At, Free, EDGE, MAX_OUTER, MAX_STEP, TOLERANCE};

/// The rod slides when the friction its sticking contacts still have in reserve is below
/// this fraction of the force its base would have to carry: at its normal forces, no
/// redistribution of the friction could hold it.
const RESERVE: f64 = 1.0;

impl Free<'_> {
    /// Newton on r(u) = 0 from `at`: for frictionless obstacles (r = ∇E*/S, H symmetric)
    /// the step −Σ vᵢ(vᵢᵀr)/|λᵢ| on H's eigenvectors, downhill in E* (so that an unstable
    /// direction is not climbed: a rope over a frictionless cylinder with unequal sides is
    /// not carried to the equal-sided maximum of its energy); with friction Newton's step
    /// by H's pseudo-inverse. At most [`MAX_STEP`] long, halved until |r| decreases.
    pub(super) fn iterate(&mut self, mut at: At) -> Result<At, SolveError> {
        let energy = !self.environment.has_friction();
        for _ in 0..MAX_OUTER {
            if at.r.amax() <= TOLERANCE {
                return Ok(at);
            }
            let h = self.jacobian(&at)?;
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
                        return Err(error);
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
                    return Err(error);
                }
            }
        }
        let error = self.failed(
            &at,
            format!("the free base's condition was not met in {MAX_OUTER} outer iterations"),
        );
        Err(error)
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
        // the friction still in reserve, Σ (μ f_n − ‖f_t‖), against the force left
        // unbalanced: a few lightly pressed contacts at the wrap's ends that have not
        // reached their cones' edges cannot hold what the rest let go
        let (mut at_edge, mut reserve) = (0, 0.0);
        for c in contacts {
            let mu = self.environment.friction_of(c.obstacle);
            let normal = c.force.dot(&c.normal);
            let tangential = (c.force - c.normal * normal).norm();
            if mu == 0.0 || tangential >= (1.0 - EDGE) * mu * normal {
                at_edge += 1;
            } else {
                reserve += mu * normal - tangential;
            }
        }
        let unbalanced = w.force.norm();
        if at_edge == contacts.len() || reserve <= RESERVE * unbalanced {
            let how = if !self.environment.has_friction() {
                "the obstacles are frictionless and push only along their normals".to_string()
            } else if at_edge == contacts.len() {
                "every one of its contacts is at its friction cone's edge (‖f_t‖ = μ f_n)"
                    .to_string()
            } else {
                format!(
                    "{at_edge} of its contacts are at their friction cone's edge (‖f_t‖ = μ f_n) and the rest could hold back {reserve:.3e} N more at most, less than the force left"
                )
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
                "the free base found no step that lowers its residual ({} of {} contacts at their friction cone's edge, {reserve:.3e} N of friction in reserve against {unbalanced:.3e} N left)",
                at_edge,
                contacts.len()
            ),
        )
    }
}
