//! A rod that nothing holds but its contacts: a free base (zero base wrench) with a loaded
//! (or unloaded) tip among obstacles, as a rope draped over a cylinder hangs on it by
//! friction alone (`docs/contact.md`, "Held by friction alone").
//!
//! It is solved as the base conditions without obstacles are (`solve::base_outer`,
//! `docs/solver.md` §8): the clamped contact problem at a base pose u, with u the outer
//! unknowns and the base wrench the support applies, r(u) = \[M; f·L\]/S in the base's axes,
//! driven to zero by Newton with ∂r/∂u by forward differences of warm clamped solves.
//!
//! **Friction's anchors are fixed in W** at the start (the straight rod at the given base,
//! or a laid `start` shape): a sticking contact holds the material point that lay there,
//! like a pin, wherever the outer iteration moves the base, and a slipping one slips from
//! there (`docs/contact.md` §2a, one increment from the start). So the answer does not
//! depend on the outer iteration's path. An inextensible rope laid on a cylinder can move
//! along itself only as a whole, so the outer iteration's slide of the base is the rope's
//! slide along the cylinder, resisted by every sticking contact's compliance ε until their
//! cones are full: the rope holds when the friction of every contact at its cone's edge can
//! balance the difference of its sides, which is the capstan condition. (Open: over a
//! cylinder the equilibrium found for a rope that holds is not yet the one where it lay,
//! but one slid to the capstan limit the other way; on a plane it is. `docs/contact.md`
//! §10, Limits.)
//!
//! **When there is no equilibrium** the outer iteration finds no step that lowers r. If
//! every contact is then at its cone's edge (or the obstacles are frictionless) nothing
//! more can hold the rod: [`SolveError::NoEquilibrium`], "the rod slides"; a rod touching
//! nothing is a mechanism. Otherwise the failure is the iteration's ([`SolveError::Diverged`]).
//!
//! **Stability** (frictionless, or every contact sticking): the clamped equilibrium's
//! verdict among its contacts (`stable`) combined with the eigenvalues of H = ∂r/∂u's
//! symmetric part by Haynsworth's inertia additivity, as for a free base without obstacles
//! (`base::combined`): a rope over a frictionless cylinder with equal sides is an unstable
//! equilibrium (its potential −w(h² + δ²) after a slide δ), a rod lying on a frictionless
//! floor a neutral one (it may slide along it).

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};

use super::super::base::{combined, BaseCondition};
use super::super::error::SolveError;
use super::super::newton::Budget;
use super::super::params::SolveParams;
use super::super::problem::{Problem, TipCondition};
use super::super::report::{Stability, State};
use super::super::setup::system_of;
use super::eval::evaluate;
use super::eval::{anchor_points, compliance, ContactState};
use super::newton::{advance_contact, newton};
use super::step::step;
use super::{finish, inside, laid, stable, ContactSolution};

mod outer;
use crate::contact::Environment;

/// The outer iterations allowed before the base condition is reported as not met.
const MAX_OUTER: usize = 40;
/// The forward-difference step of ∂r/∂u (rad for a turn, a fraction of L for a move): with
/// r accurate to ~1e-13 (the inner tolerance on the joint rows), a column's error is
/// ~1e-13/h + h·|∂²r| ≈ 1e-7. Small, so that it stays inside one stick–slip regime of most
/// contacts (a sticking contact slips past ‖λ_t‖ = μλ_n, after a slide of με λ_n).
const STEP: f64 = 1e-6;
/// The longest outer step (rad, or fraction of L) before it is scaled down.
const MAX_STEP: f64 = 0.05;
/// The base condition is met when every row of r (the base wrench over S) is below this.
const TOLERANCE: f64 = 1e-9;
/// A contact is at its friction cone's edge when ‖f_t‖ ≥ (1 − this)·μ f_n.
const EDGE: f64 = 1e-6;

/// One free motion of the base, in B's axes.
#[derive(Clone, Copy, Debug)]
enum Dof {
    /// A turn about B's axis i \[rad\].
    Turn(usize),
    /// A move along B's axis i \[fraction of L\].
    Move(usize),
}

/// One evaluation of the base condition: a base pose and its clamped equilibrium.
struct At {
    base: Isometry3<f64>,
    solved: ContactSolution,
    r: DVector<f64>,
}

struct Free<'a> {
    problem: &'a Problem,
    environment: &'a Environment,
    params: SolveParams,
    dofs: Vec<Dof>,
    /// S = max(EI/L, W L, |F| L, |M|): the scale of a moment (and of f·L).
    scale: f64,
    length: f64,
    /// Friction's anchor chain in W, fixed at the start (empty when frictionless).
    anchors: Vec<Vector3<f64>>,
    /// ε \[m/N\], the contacts' compliance (`eval::compliance`).
    compliance: f64,
    iterations: usize,
}

impl Free<'_> {
    fn clamped(&self, base: &Isometry3<f64>) -> Problem {
        Problem {
            base: BaseCondition::Clamp,
            world_from_base: *base,
            ..*self.problem
        }
    }

    /// The base moved by u (B's axes): R exp(φ̂), p + R v.
    fn moved(&self, base: &Isometry3<f64>, u: &DVector<f64>) -> Isometry3<f64> {
        let (mut phi, mut v) = (Vector3::zeros(), Vector3::zeros());
        for (k, d) in self.dofs.iter().enumerate() {
            match *d {
                Dof::Turn(i) => phi[i] += u[k],
                Dof::Move(i) => v[i] += u[k] * self.length,
            }
        }
        base * Isometry3::new(v, phi)
    }

    /// `from`'s state as a warm start at `base`: its friction forces turned into the new
    /// base's axes, the anchors (fixed in W) expressed in them.
    fn warm(&self, from: &At, base: &Isometry3<f64>) -> ContactState {
        let mut x = from.solved.state.clone();
        let turn = base.rotation.inverse() * from.base.rotation;
        x.friction_forces = x.friction_forces.iter().map(|f| turn * f).collect();
        x.anchors = self.anchors_in(base);
        x
    }

    fn anchors_in(&self, base: &Isometry3<f64>) -> Vec<Vector3<f64>> {
        let to_b = base.inverse();
        self.anchors
            .iter()
            .map(|a| (to_b * nalgebra::Point3::from(*a)).coords)
            .collect()
    }

    /// The clamped contact equilibrium at `base` from `x` (one Newton iteration at the full
    /// load; no continuation: the start is where the rod lies). When `last` (the answer),
    /// a rod left inside an obstacle is refused and the verdict among the contacts is taken
    /// (if `params` assess stability).
    fn solve_at(
        &mut self,
        base: Isometry3<f64>,
        x: ContactState,
        last: bool,
    ) -> Result<At, SolveError> {
        let problem = self.clamped(&base);
        let system = system_of(&problem, &self.params)?;
        let env = self.environment.transformed(&base.inverse());
        let mut budget = Budget::new(self.params.max_total_iterations);
        let found = newton(&system, &env, 1.0, x, &self.params, &mut budget);
        self.iterations += budget.used;
        let mut reached = found.map_err(|f| {
            SolveError::diverged(
                self.iterations,
                f.residual,
                1.0,
                format!("with obstacles, a free base: {}", f.reason),
            )
        })?;
        // one more full step from the converged state (kept when it does not raise the
        // residual above the tolerance): a warm start moved by a difference step of 1e-10 L
        // is converged before any step, and the differences would read no change at all
        let mut x = reached.state.clone();
        x.anchors = self.anchors_in(&base);
        if let Ok((dx, _)) = step(&system, &x, &reached.eval, 1.0) {
            let polished = advance_contact(&x, &dx, 1.0);
            let te = evaluate(&system, &env, &polished, 1.0);
            self.iterations += 1;
            if te.norm.is_finite() && te.norm <= reached.eval.norm.max(self.params.tolerance) {
                reached.state = te.state.clone();
                reached.eval = te;
            }
        }
        let mut stability = Stability::NotAssessed("stability is assessed at the answer only");
        if last {
            if let Some(reason) = inside::left_inside(&reached.eval.ev.kin, &env, self.length) {
                return Err(SolveError::diverged(
                    self.iterations,
                    reached.eval.norm,
                    1.0,
                    format!("with obstacles: {reason}"),
                ));
            }
            stability = stable::assess(&system, &reached.eval, &self.params).stability;
        }
        let solved = finish(&problem, &system, reached, 1, &budget, stability, false)?;
        let to_b = base.rotation.inverse();
        let (m, f) = (
            to_b * solved.solution.base_wrench.moment,
            to_b * solved.solution.base_wrench.force,
        );
        let l = self.length;
        let r = DVector::from_iterator(
            self.dofs.len(),
            self.dofs.iter().map(|d| match *d {
                Dof::Turn(i) => m[i],
                Dof::Move(i) => f[i] * l,
            }),
        ) / self.scale;
        Ok(At { base, solved, r })
    }

    /// The difference step at `at`: [`STEP`], or a hundredth of the slide με λ_n after which
    /// its most lightly pressed sticking contact slips (over L), if less, but not below
    /// 1e-10: the differences then see the stick–slip regime the contacts are in.
    fn step_at(&self, at: &At) -> f64 {
        let slide = at
            .solved
            .contacts
            .iter()
            .filter_map(|c| {
                let mu = self.environment.friction_of(c.obstacle);
                let normal = c.force.dot(&c.normal);
                let tangential = (c.force - c.normal * normal).norm();
                (mu > 0.0 && normal > 0.0 && tangential < (1.0 - EDGE) * mu * normal)
                    .then_some(mu * self.compliance * normal)
            })
            .fold(f64::INFINITY, f64::min);
        (0.01 * slide / self.length).clamp(1e-10, STEP)
    }

    /// ∂r/∂u by forward differences of warm clamped solves from `at`.
    fn jacobian(&mut self, at: &At) -> Result<DMatrix<f64>, SolveError> {
        let d = self.dofs.len();
        let mut h = DMatrix::zeros(d, d);
        let step = self.step_at(at);
        for k in 0..d {
            let mut u = DVector::zeros(d);
            u[k] = step;
            let b = self.moved(&at.base, &u);
            let x = self.warm(at, &b);
            let moved = self.solve_at(b, x, false)?;
            h.set_column(k, &((&moved.r - &at.r) / step));
        }
        Ok(h)
    }
}

/// Solves a problem whose base is free (nothing holds it) and whose tip carries a load, the
/// rod held by `environment`'s obstacles alone (see the module). `start` is where the rod
/// lies at the start ([`super::super::start::planar_start`]: the base pose and its state),
/// by default the straight rod at `problem.world_from_base`. Friction's anchors are that
/// start's configuration. A failed solve returns an error and changes nothing.
pub fn solve_free_with_obstacles(
    problem: &Problem,
    environment: &Environment,
    params: &SolveParams,
    start: Option<(&Isometry3<f64>, &State)>,
) -> Result<ContactSolution, SolveError> {
    if problem.base != BaseCondition::Free {
        return Err(SolveError::Invalid {
            field: "base.hold",
            message: format!(
                "a rod held by its contacts alone has a `free` base, got `{}`",
                problem.base.name()
            ),
        });
    }
    if !matches!(problem.tip, TipCondition::Load { .. }) {
        return Err(SolveError::Invalid {
            field: "tip",
            message: "a free base among obstacles is solved with a `load` tip only (or none): a held tip with a free base among obstacles is not solved yet".into(),
        });
    }
    if let Some(mu) = (0..environment.obstacles.len())
        .map(|o| environment.friction_of(o))
        .find(|mu| !(mu.is_finite() && *mu >= 0.0))
    {
        return Err(SolveError::Invalid {
            field: "friction",
            message: format!("Coulomb's coefficient must be finite and ≥ 0, got {mu}"),
        });
    }
    // The whole rod's compliance (`eval::path_compliance`): the outer iteration on the base's
    // motion was measured with it; with the element's (§2) the incline and the ropes did not
    // converge (open, docs/contact.md §10).
    let environment = environment.clone().with_whole_rod_compliance(true);
    free_solve(problem, &environment, params, start)
}

/// [`solve_free_with_obstacles`] past its checks.
fn free_solve(
    problem: &Problem,
    environment: &Environment,
    params: &SolveParams,
    start: Option<(&Isometry3<f64>, &State)>,
) -> Result<ContactSolution, SolveError> {
    let (base, state) = match start {
        Some((b, s)) => (*b, s.clone()),
        None => {
            let p = Problem {
                base: BaseCondition::Clamp,
                ..*problem
            };
            (problem.world_from_base, system_of(&p, params)?.cold_start())
        }
    };
    let rod = &problem.rod;
    let length = rod.length;
    let weight = rod.material.density * rod.section.area * problem.gravity.norm() * length;
    let (tip_force, tip_moment) = match problem.tip {
        TipCondition::Load { wrench, .. } => (wrench.force.norm(), wrench.moment.norm()),
        _ => (0.0, 0.0),
    };
    let ei = rod.bending_stiffness_x().max(rod.bending_stiffness_y());
    let scale = (ei / length)
        .max(weight * length)
        .max(tip_force * length)
        .max(tip_moment);
    let planar = problem.model.is_planar();
    let dofs: Vec<Dof> = if planar {
        vec![Dof::Turn(1), Dof::Move(0), Dof::Move(2)]
    } else {
        (0..3).map(Dof::Turn).chain((0..3).map(Dof::Move)).collect()
    };
    let clamped = Problem {
        base: BaseCondition::Clamp,
        world_from_base: base,
        ..*problem
    };
    let system = system_of(&clamped, params)?;
    if state.q.len() != system.chain(length).num_coordinates() {
        return Err(SolveError::Invalid {
            field: "start",
            message: format!(
                "the start has {} joint coordinates, the model {} at n = {} has {}",
                state.q.len(),
                problem.model.name(),
                problem.segments,
                system.chain(length).num_coordinates()
            ),
        });
    }
    let anchors = if environment.has_friction() {
        anchor_points(&system.eval(&state, 1.0).kin)
            .iter()
            .map(|a| (base * nalgebra::Point3::from(*a)).coords)
            .collect()
    } else {
        Vec::new()
    };
    let quiet = SolveParams {
        assess_stability: false,
        tip_stiffness: false,
        ..*params
    };
    let mut free = Free {
        problem,
        environment,
        params: quiet,
        dofs,
        scale,
        length,
        anchors,
        compliance: compliance(&system, environment),
        iterations: 0,
    };
    let mut x = ContactState::straight(&system, environment.obstacles.len());
    x.state = state;
    x.anchors = free.anchors_in(&base);
    let x = laid::with_laid_forces(&system, &environment.transformed(&base.inverse()), x);
    let first = free.solve_at(base, x, false)?;
    let at = free.iterate(first)?;
    // the answer: polished at its base with its verdict, and H's inertia added to it
    free.params = SolveParams {
        seek_stable_branch: false,
        ..*params
    };
    let x = free.warm(&at, &at.base);
    let last = free.solve_at(at.base, x, true)?;
    let mut solved = last.solved;
    // the clamped rod held in every direction by its contacts (and its clamp) is stable
    // on its own: the verdict is H's
    if let Stability::NotAssessed(reason) = solved.solution.report.stability {
        if params.assess_stability && reason.contains("hold every direction") {
            solved.solution.report.stability = Stability::Stable {
                min_eigenvalue: f64::MAX,
            };
        }
    }
    if params.assess_stability && solved.solution.report.stability.is_assessed() {
        free.params = quiet;
        let again = free.warm(&at, &at.base);
        let polished = free.solve_at(at.base, again, false)?;
        let h = free.jacobian(&polished)?;
        let eig = ((&h + h.transpose()) * 0.5).symmetric_eigen();
        let values: Vec<f64> = eig.eigenvalues.iter().copied().collect();
        solved.solution.report.stability =
            combined(&solved.solution.report.stability, &values, scale);
    }
    solved.solution.base = at.base;
    solved.solution.report.iterations = free.iterations;
    Ok(solved)
}
