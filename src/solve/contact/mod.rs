//! Equilibrium with unilateral contact and Coulomb friction: the rod's centreline kept out
//! of rigid obstacles, the normal and tangential forces found with the configuration by a
//! semismooth Newton iteration whose contact rows are bordered onto the structured O(N)
//! solve (`docs/contact.md`).
//!
//! | symbol | identifier |
//! |---|---|
//! | g_c ≥ 0, λ_c ≥ 0, λ_c g_c = 0 (per edge–obstacle pair c) | [`ContactState::normal_forces`], `pairs::Pair::gap` |
//! | min(λ_c, κ g_c) = 0, κ = 3EI/L³ | `eval::evaluate` |
//! | the active set A = {λ − κg > 0} and the bordered step | `step::step` |
//! | F_t = λ_t − proj_{μλ_n⁺}(λ_t − κ s̃), s = Tᵀ(x_c − a_c) \[contact.md §2a\] | `friction::coulomb`, `eval::evaluate` |
//! | f_c = λ_c n_c + λ_t,c at the centreline point x_c, in W | [`ContactForce`] |
//!
//! The path to an equilibrium: from a warm [`ContactState`], the iteration at the full
//! load; otherwise (or when that fails) load continuation from the straight rod, the step
//! in λ halved on failure and doubled on success. Friction's anchors are the start's
//! configuration (the warm state's, or each continuation step's predecessor; every
//! converged state is re-anchored at itself); a cold step that makes a new contact is cut
//! back to its first touch (`touch`), anchored there. No iterate carries the rod through an
//! obstacle (`path`). A base or a straight cold start inside an obstacle is refused, and a
//! converged state inside one is reported failed (`inside`). A held tip is tied to its
//! target by the continuation spring below λ = 1 as in the plain solve. Guides are not
//! supported with obstacles. Stability is judged on the Hessian of the Lagrangian reduced
//! to the contacts that carry a force and the held tip; an unstable equilibrium starts the
//! search for the stable branch among the obstacles (`stable`).

mod banded;
#[cfg(test)]
mod banded_tests;
mod eval;
mod free;
mod friction;
mod inside;
mod laid;
mod newton;
mod pairs;
mod path;
mod self_pairs;
mod self_path;
#[cfg(test)]
mod self_tests;
mod stable;
mod state;
mod step;
#[cfg(test)]
mod tests;
mod touch;

#[doc(hidden)]
pub use banded::{contact_newton_step, set_contact_linear_solver, ContactLinearSolver};
pub use eval::ContactState;
pub use free::solve_free_with_obstacles;

use eval::pair_force;
use nalgebra::{Point3, Vector3, Vector6};

use super::error::SolveError;
use super::express::express;
use super::newton::Budget;
use super::params::SolveParams;
use super::problem::Problem;
use super::report::{Report, Solution, Stability};
use super::setup::system_of;
use super::system::{Kind, System};
use crate::contact::Environment;
use crate::math::se3::stack;
use crate::math::Wrench;
use newton::{newton, Reached};
use pairs::Spot;

/// One contact of a solution, in W.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// The obstacle's index in [`Environment::obstacles`].
    pub obstacle: usize,
    /// The element (0-based) whose stretch of the centreline touches.
    pub element: usize,
    /// s \[m\], the contact's arc length from the base.
    pub arc_length: f64,
    /// Where the rod touches the obstacle: the obstacle's surface point nearest the
    /// centreline \[m\] (the normal force's line passes through it and `rod_point`).
    pub position: Vector3<f64>,
    /// The centreline point the force acts at \[m\] (`position` + r·`normal`): moments of
    /// the contact forces are about it, as the rod is a centreline to its equilibrium.
    pub rod_point: Vector3<f64>,
    /// The obstacle's unit normal there, out of it towards the rod.
    pub normal: Vector3<f64>,
    /// The force the obstacle applies to the rod \[N\]: normal λ_n n plus, with friction,
    /// tangential λ_t.
    pub force: Vector3<f64>,
    /// For a contact of the rod with itself (`obstacle` is then [`SELF_CONTACT`]): the
    /// stretch it touches. Each such contact is listed twice, once from each side, the two
    /// forces equal and opposite on one line (their sum and moment vanish).
    pub partner: Option<SelfPartner>,
}

/// [`ContactForce::obstacle`] of a contact of the rod with itself.
pub const SELF_CONTACT: usize = usize::MAX;

/// The other side of a contact of the rod with itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelfPartner {
    /// The element (0-based) touched.
    pub element: usize,
    /// s \[m\], the arc length of the touched point (its `rod_point` is that entry's).
    pub arc_length: f64,
}

/// A converged equilibrium with obstacles.
#[derive(Clone, Debug)]
pub struct ContactSolution {
    /// The equilibrium (its `base_wrench` balances the contact forces too).
    pub solution: Solution,
    /// The contacts that carry a force, node order.
    pub contacts: Vec<ContactForce>,
    /// The unknowns, for a warm start of the next solve.
    pub state: ContactState,
    /// The most contacts active in one Newton step of the last iteration.
    pub most_active: usize,
}

impl ContactSolution {
    /// Σ f_c \[N\] and Σ x_c × f_c about the base point \[N·m\] (x_c the
    /// [`ContactForce::rod_point`]), in W.
    pub fn total_contact_wrench(&self) -> Wrench {
        let base = self.solution.shape[0].coords;
        let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
        for c in &self.contacts {
            f += c.force;
            m += (c.rod_point - base).cross(&c.force);
        }
        Wrench::new(m, f)
    }
}

/// Solves `problem` with the rod kept out of `environment`'s obstacles (W). With
/// `warm` (a previous [`ContactState`] of the same n, model and obstacles), the iteration
/// starts there. A failed solve returns an error and changes nothing.
pub fn solve_with_obstacles(
    problem: &Problem,
    environment: &Environment,
    params: &SolveParams,
    warm: Option<&ContactState>,
) -> Result<ContactSolution, SolveError> {
    let system = system_of(problem, params)?;
    if let Kind::Guide { .. } = system.kind {
        return Err(SolveError::Invalid {
            field: "tip",
            message: "a guide cannot be combined with obstacles yet; hold the tip by a pose or pin, or give it a load".into(),
        });
    }
    let bad_friction = (0..environment.obstacles.len())
        .map(|o| environment.friction_of(o))
        .find(|mu| !(mu.is_finite() && *mu >= 0.0));
    if let Some(mu) = bad_friction {
        return Err(SolveError::Invalid {
            field: "friction",
            message: format!("Coulomb's coefficient must be finite and ≥ 0, got {mu}"),
        });
    }
    let env = environment.transformed(&problem.world_from_base.inverse());
    let mut budget = Budget::new(params.max_total_iterations);
    let m = env.obstacles.len();
    let coordinates = system.chain(system.rod.length).num_coordinates();
    let own = self_pairs::self_slots(system.segments, &env);
    let warm = warm.filter(|w| w.fits(system.segments, m, own, coordinates));
    inside::refuse_start(&system, &env, false)?;
    let mut reached = None;
    let mut steps = 1;
    // why the warm start failed, told with the cold path's refusal if that follows
    let mut warm_failed = None;
    if let Some(w) = warm {
        match newton(&system, &env, 1.0, w.clone(), params, &mut budget) {
            Ok(r) => match inside::left_inside(&r.eval.ev.kin, &env, system.rod.length) {
                None => match self_path::left_through(&r.eval.ev.kin, &env, system.rod.length) {
                    None => reached = Some(r),
                    Some(reason) => {
                        warm_failed = Some(format!("it passed through itself: {reason}"))
                    }
                },
                Some(reason) => warm_failed = Some(format!("it ended inside: {reason}")),
            },
            Err(f) => warm_failed = Some(f.reason),
        }
    }
    let reached = match reached {
        Some(r) => r,
        None => {
            inside::refuse_start(&system, &env, true).map_err(|e| match (e, &warm_failed) {
                (SolveError::Invalid { field, message }, Some(w)) => SolveError::Invalid {
                    field,
                    message: format!("{message} (the warm start's solve failed first: {w})"),
                },
                (e, _) => e,
            })?;
            let (r, s) = follow(&system, &env, params, &mut budget)?;
            let left = inside::left_inside(&r.eval.ev.kin, &env, system.rod.length)
                .or_else(|| self_path::left_through(&r.eval.ev.kin, &env, system.rod.length));
            if let Some(reason) = left {
                return Err(SolveError::Diverged {
                    iterations: budget.used,
                    residual: r.eval.norm,
                    load_fraction: 1.0,
                    reason: format!("{}: {reason}", self_path::with_what(&env)),
                });
            }
            steps = s;
            r
        }
    };
    // the stability of the equilibrium with its contacts, and the stable branch after an
    // unstable one (`stable`)
    let mut reached = reached;
    let mut verdict = stable::assess(&system, &reached.eval, params);
    let mut searched = false;
    if let (Stability::Unstable { .. }, Some(direction), true) = (
        &verdict.stability,
        &verdict.direction,
        params.seek_stable_branch,
    ) {
        searched = true;
        if let Some((r, v)) =
            stable::seek_stable(problem, &system, &env, params, &reached, direction)
        {
            reached = r;
            verdict = v;
        }
    }
    finish(
        problem,
        &system,
        reached,
        steps,
        &budget,
        verdict.stability,
        searched,
    )
}

/// Load continuation from the straight rod to λ = 1. With friction, a step that makes a
/// new contact is cut back to where it first touches (`touch`), so that the contact is
/// anchored there.
fn follow(
    system: &System,
    env: &Environment,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Reached, usize), SolveError> {
    let (m, elements) = (env.obstacles.len(), system.segments);
    let touching = touch::touching_gap(system.rod.length);
    let mut x = ContactState::straight(system, m);
    // the start's evaluation, read for its contacts and gaps (only with friction)
    let mut x_eval = env
        .has_friction()
        .then(|| eval::evaluate(system, env, &x, 0.0));
    let (mut lambda, mut step, mut steps) = (0.0_f64, 1.0_f64, 0);
    let mut last_failure: Option<super::newton::Failure>;
    let mut bracket: Option<touch::Bracket> = None;
    loop {
        let target = match &bracket {
            Some(b) => touch::next_target((lambda, b.gap), b.before, b.hi),
            None => (lambda + step).min(1.0),
        };
        match newton(system, env, target, x.clone(), params, budget) {
            Ok(r) => {
                let new = x_eval.as_ref().map_or_else(Vec::new, |ce| {
                    touch::new_contacts(
                        &touch::touched_cells(ce, m, elements, touching),
                        &r.state,
                        m,
                    )
                });
                let tries = bracket.as_ref().map_or(TOUCH_TRIES, |b| b.tries);
                // finding first touches may spend half the budget: past that, a step is
                // taken as it comes (its new contacts anchored at its start)
                let affordable = 2 * budget.used < budget.limit;
                if !new.is_empty() && tries > 0 && affordable && target - lambda > 1e-9 {
                    // cut back: the first touch lies in (λ, target)
                    let gap = x_eval.as_ref().and_then(|ce| touch::gap_near(ce, &new, m));
                    let before = match &bracket {
                        Some(b) if b.cells == new => b.before,
                        _ => None,
                    };
                    bracket = Some(touch::Bracket {
                        hi: target,
                        cells: new,
                        gap,
                        before,
                        tries: tries - 1,
                    });
                    continue;
                }
                steps += 1;
                let previous = lambda;
                lambda = target;
                if lambda >= 1.0 {
                    return Ok((r, steps));
                }
                x = r.state;
                if x_eval.is_some() {
                    x_eval = Some(r.eval);
                }
                if let Some(b) = bracket.take() {
                    // a contact-free state nearer the touch: there when within the touching
                    // gap (the next step makes the contact from here), else bracket on
                    let now = x_eval
                        .as_ref()
                        .and_then(|ce| touch::gap_near(ce, &b.cells, m));
                    let far = now.is_some_and(|g| g > touching)
                        || (now.is_none() && b.hi - lambda > 1e-6);
                    // every try counts, taken or not: a gap that does not close as λ → hi
                    // (the touch made elsewhere than where it is watched) ends the bracket
                    if far && b.tries > 0 && 2 * budget.used < budget.limit && b.hi - lambda > 1e-9
                    {
                        bracket = Some(touch::Bracket {
                            before: b.gap.map(|g| (previous, g)),
                            gap: now,
                            tries: b.tries - 1,
                            ..b
                        });
                    }
                } else {
                    step = (2.0 * step).min(1.0);
                }
            }
            Err(f) => {
                let out_of_budget = f.budget;
                last_failure = Some(f);
                if let Some(b) = &mut bracket {
                    // the step to the touch failed: the bracket's end comes nearer
                    b.hi = target;
                    b.before = None;
                    if out_of_budget || b.hi - lambda < 1e-9 {
                        break;
                    }
                    if b.tries > 0 {
                        b.tries -= 1;
                        continue;
                    }
                    bracket = None;
                }
                step *= 0.5;
                if out_of_budget || step < 1e-4 {
                    break;
                }
            }
        }
    }
    let f = last_failure.take().map_or_else(
        || ("no continuation step converged".to_string(), f64::MAX),
        |f| (f.reason, f.residual),
    );
    Err(SolveError::Diverged {
        iterations: budget.used,
        residual: f.1,
        load_fraction: lambda,
        reason: format!("{}: {}", self_path::with_what(env), f.0),
    })
}

/// The continuation steps a first touch's bracket may take before the step is taken as it
/// is (each a Newton solve from a nearby state, a few iterations).
const TOUCH_TRIES: usize = 24;

/// The converged state in W, its contacts, and the base wrench that balances them.
fn finish(
    problem: &Problem,
    system: &System,
    reached: Reached,
    steps: usize,
    budget: &Budget,
    stability: Stability,
    stable_branch_search: bool,
) -> Result<ContactSolution, SolveError> {
    let report = Report {
        iterations: budget.used,
        continuation_steps: steps,
        residual: reached.eval.norm,
        residual_history: reached.history.clone(),
        stability,
        stable_branch_search,
        warm_start_lost: false,
        turning_points: Vec::new(),
    };
    let mut solution = express(problem, system, &reached.state.state, report, None);
    let wb = problem.world_from_base;
    let delta = system.chain(reached.state.state.length).segment_length();
    let mut contacts = Vec::new();
    let mut total_b = Vector6::zeros();
    for pair in &reached.eval.pairs {
        let lam = reached.state.normal_forces[pair.slot];
        if lam <= 0.0 || !pair.kept {
            continue;
        }
        let f_b = pair_force(&reached.state, pair);
        let (element, at) = match pair.spot {
            Spot::Node(e) => (e - 1, 1.0),
            Spot::Curve(e, u) => (e, u),
            Spot::Between { .. } => {
                // both sides, equal and opposite on one line: they cancel in Σ
                for c in self_pairs::reported(pair, lam, delta, &wb) {
                    let x = wb.inverse() * Point3::from(c.rod_point);
                    let f = wb.inverse().rotation * c.force;
                    total_b += stack(&x.coords.cross(&f), &f);
                    contacts.push(c);
                }
                continue;
            }
        };
        total_b += stack(&pair.point.cross(&f_b), &f_b);
        contacts.push(ContactForce {
            obstacle: pair.obstacle,
            element,
            arc_length: delta * (element as f64 + at),
            position: (wb * Point3::from(pair.proximity.closest)).coords,
            rod_point: (wb * Point3::from(pair.point)).coords,
            normal: wb.rotation * pair.proximity.normal,
            force: wb.rotation * f_b,
            partner: None,
        });
    }
    // base = −(tip + weight + Σ contacts), the contacts about B's origin = the base point
    let (m, f) = (total_b.fixed_rows::<3>(0), total_b.fixed_rows::<3>(3));
    solution.base_wrench = Wrench::new(
        solution.base_wrench.moment - wb.rotation * m,
        solution.base_wrench.force - wb.rotation * f,
    );
    let finite = solution.is_finite()
        && contacts.iter().all(|c| {
            c.force
                .iter()
                .chain(c.position.iter())
                .all(|v| v.is_finite())
        });
    if !finite {
        return Err(SolveError::Diverged {
            iterations: budget.used,
            residual: f64::MAX,
            load_fraction: 1.0,
            reason: "with obstacles: the result is not finite".into(),
        });
    }
    Ok(ContactSolution {
        solution,
        contacts,
        most_active: reached.most_active,
        state: reached.state,
    })
}
