//! One world step of the rods: read poses → solve → apply → springs → (sub)step
//! (`ARCHITECTURE.md`, "The life of one engine step"; `docs/coupling.md`).

use std::time::Instant;

use nalgebra::Point3;
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::awake;
use super::collide;
use super::convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};
use super::error::StepError;
use super::integrate;
use super::link::{Attachment, Coupling, LinkTip, Pending};
use super::mass;
use super::parallel;
use super::problem::{bodies_of, problem_of};
use super::rider;
use super::rods::{Rods, StepReport};
use super::spring;
use super::substeps;
use crate::math::Wrench;
use crate::solve::TipCondition;

impl Rods {
    /// Solves every rod at the bodies' current poses and applies the results, without
    /// stepping: 1. read poses (f64 relative poses); 2. solve, warm-started; a failed solve
    /// keeps the last good state and reports; 3. reset the touched bodies' user forces and
    /// apply each rod's negated end wrenches (force at the attachment point, torque about
    /// the centre of mass); 4. re-anchor the implicit springs; 5. place carried bodies.
    ///
    /// Call it before `world.step()`, as [`Rods::step`] does: the forces and springs it sets
    /// act during the world step that follows. A world stepped before a rod's first update
    /// moves its bodies with no rod at all (a held body falls freely for one step), and the
    /// first update then meets that error at once. [`Rods::step`] also substeps fast
    /// relative motion, which a loop of `update` and `world.step()` does not.
    pub fn update(&mut self, world: &mut PhysicsWorld) -> StepReport {
        let mut report = StepReport::default();
        let dt = f64::from(world.integration_parameters.dt);
        let (iteration_budget, recovery_budget, max_step_motion, base_params) = (
            self.iteration_budget,
            self.recovery_budget,
            self.max_step_motion,
            self.params,
        );
        // 0. riders condensed into their holders by a fixed joint, or not (`rider`)
        rider::classify(
            world,
            &mut self.links,
            self.riders,
            &mut self.rider_candidates,
        );
        // 1. read poses and pose each link's problem (the world is read here only)
        for link in self.links_mut() {
            link.pending = None;
            collide::release(world, &link.contacts);
            let relative = substeps::relative_pose(world, link);
            link.last_relative = relative.map(|g| (g, dt));
            let gone = bodies_of(&link.desc).find(|(h, _)| world.bodies.get(*h).is_none());
            let mut problem = problem_of(world, &link.desc, link.model, link.segments);
            // a condensed rider's rod: its tip free under the rider's load
            if link.rider.is_some() {
                let load = rider::load(world, link, dt);
                let weight = link.desc.weight;
                problem = problem.zip(load).map(|(mut p, (wrench, frame, a_h))| {
                    p.tip = TipCondition::Load { wrench, frame };
                    // its weight and its d'Alembert load in the holder's translation
                    if weight {
                        p.gravity -= a_h;
                    }
                    p
                });
            }
            let (Some(problem), None) = (problem, gone) else {
                link.failures += 1;
                link.total_failures += 1;
                report.failed += 1;
                link.last_error = Some(StepError::BodyRemoved {
                    end: gone.map_or("base", |(_, end)| end),
                });
                continue;
            };
            // the budget grows with how far the ends moved since the last solve: the warm
            // path then takes several continuation steps, as a substepped world would
            let moved = match (&link.solved_relative, &relative) {
                (Some(a), Some(b)) => substeps::motion(a, b, link.desc.rod.length),
                _ => 0.0,
            };
            let legs = if max_step_motion > 0.0 && moved.is_finite() {
                ((moved / max_step_motion).ceil() as usize).max(1)
            } else {
                1
            };
            let mut budget = (iteration_budget * legs).min(recovery_budget.max(iteration_budget));
            // a condensed rider's load follows its holder's accelerations, which a step target
            // changes at once: its rod may take the recovery budget in any step
            if link.rider.is_some() {
                budget = recovery_budget.max(iteration_budget);
            }
            let mut params = base_params;
            params.max_warm_iterations = budget;
            params.max_total_iterations = if link.failures == 0 {
                budget
            } else {
                recovery_budget.max(budget)
            };
            params.tip_stiffness = link.desc.coupling == Coupling::Implicit
                && link.desc.tip.body().is_some()
                && link.rider.is_none();
            // a rod pushed beyond the least Euler load may stand on an unstable branch (a
            // perfect column stays straight under any warm Newton step): judge it, and take
            // the stable branch when it is not (`SolveParams::seek_stable_branch`), with the
            // budget of a recovery, as that search may take it
            params.assess_stability = link.compressed_beyond_euler();
            if params.assess_stability {
                params.max_total_iterations = recovery_budget.max(budget);
            }
            let surroundings = collide::surroundings(world, link, &problem);
            link.pending = Some(Pending {
                problem,
                params,
                relative,
                surroundings,
            });
        }
        // 2. solve, each link on its own (across threads with the `parallel` feature)
        let solved = parallel::solve_pending(&mut self.links);
        report.solved += solved.solved;
        report.failed += solved.failed;
        report.max_iterations = report.max_iterations.max(solved.max_iterations);
        report.solve_seconds += solved.seconds;
        // a condensed rider goes where its rod's tip now is
        for link in self.links() {
            rider::place(world, link);
        }
        // 3. reset every touched body once, then add every rod's reactions
        for link in self.links() {
            for h in [Some(link.desc.base.body), link.desc.tip.body()]
                .into_iter()
                .flatten()
                .chain(collide::touched(&link.contacts))
            {
                // only a dynamic body feels user forces; `get_mut` also marks a body
                // modified (a list rapier's step takes away, so the first mark after a step
                // allocates)
                if !world.bodies.get(h).is_some_and(|b| b.is_dynamic()) {
                    continue;
                }
                if let Some(b) = world.bodies.get_mut(h) {
                    b.reset_forces(true);
                    b.reset_torques(true);
                }
            }
        }
        let damping_ratio = self.damping_ratio;
        for link in self.links_mut() {
            collide::apply(world, &link.contacts);
            // the rod's own mass: whether it may be quasi-static, and its lumped weight once
            mass::observe(world, link, dt);
            report.quasi_static_ratio = report.quasi_static_ratio.max(link.quasi_static.ratio());
            let Some(s) = link.solution() else { continue };
            mass::cancel_weight(world, link);
            // a condensed rider's rod: its weight on the holder (the joint carries the
            // rider)
            if rider::apply(world, link) {
                continue;
            }
            // each wrench acts at its attachment point where the body is now (an explicit
            // link was solved at predicted poses: its moments are about the material points,
            // which are here now)
            let base_point = attachment_point(
                world,
                &link.desc.base,
                s.shape.first().copied().unwrap_or_else(Point3::origin),
            );
            add_wrench(
                world,
                link.desc.base.body,
                &negate(&s.base_wrench),
                &base_point,
            );
            if let LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } =
                &link.desc.tip
            {
                let tip_point = attachment_point(world, a, Point3::from(s.tip.translation.vector));
                add_wrench(world, a.body, &negate(&s.tip_wrench), &tip_point);
            }
            if let LinkTip::Guide {
                carried: Some(body),
                ..
            } = link.desc.tip
            {
                if let (Some(end), Some(b)) = (s.end, world.bodies.get_mut(body)) {
                    b.set_next_kinematic_position(na_to_pose(&end));
                }
            }
        }
        // 4. the bodies that only rods hold are stepped with the rods' exact stiffness and
        // their own mass; the other links carry theirs by springs. After a failed solve the
        // springs keep their frames (and the bodies their last good wrench), so that they
        // pull the bodies back towards the last good state
        integrate::step(world, &self.links, &mut self.integration);
        let Rods {
            links, integration, ..
        } = self;
        for (link, &stepped) in links.values_mut().zip(&integration.flags) {
            if link.rider.is_some() {
                continue;
            }
            if stepped {
                spring::release(world, link);
            } else if link.desc.coupling == Coupling::Implicit && link.last_error.is_none() {
                spring::update(world, link, damping_ratio);
            }
        }
        report
    }

    /// [`Rods::update`], then one world step; or, when some rod's ends would move too far
    /// relative to each other in one step (see [`Rods::max_step_motion`]), m substeps of
    /// dt/m, each an update and a world step (the report's `substeps`); with more
    /// Gauss–Seidel sweeps where a rod's stiff springs join bodies that joints hold (see
    /// [`Rods::held_sweeps`], the report's `sweeps`). The world's dt and sweeps are
    /// restored afterwards. The bodies of a joint whose motor drives them (its target moved
    /// since the last step, or a velocity target) are kept awake for the step (the report's
    /// `kept_awake`). User forces on the bodies the rods touch are replaced at every
    /// update: to add some, call [`Rods::update`], add them, and step the world yourself
    /// (then without substeps).
    pub fn step(&mut self, world: &mut PhysicsWorld) -> StepReport {
        let m = substeps::substeps_needed(
            world,
            self.links(),
            self.max_step_motion,
            self.max_substeps,
            self.held_sweeps,
        );
        let dt = world.integration_parameters.dt;
        let substep = dt / m as f32;
        world.integration_parameters.dt = substep;
        let mut report = StepReport {
            substeps: m,
            substep_dt: f64::from(substep),
            ..StepReport::default()
        };
        // bodies a motor drives stay awake through this step's world steps (`awake`)
        let kept = awake::keep_driven_awake(world, &mut self.motor_targets);
        report.kept_awake = kept.len();
        let (sweeps, solver_substeps) = (
            world.integration_parameters.num_internal_pgs_iterations,
            world.integration_parameters.num_solver_iterations.max(1) as f64,
        );
        for _ in 0..m {
            let r = self.update(world);
            let h = f64::from(substep) / solver_substeps;
            let n = substeps::sweeps_needed(self.links(), h, sweeps, self.held_sweeps);
            report.sweeps = report.sweeps.max(n);
            world.integration_parameters.num_internal_pgs_iterations = n;
            let start = Instant::now();
            world.step();
            world.integration_parameters.num_internal_pgs_iterations = sweeps;
            report.world_seconds += start.elapsed().as_secs_f64();
            report.solved += r.solved;
            report.failed += r.failed;
            report.max_iterations = report.max_iterations.max(r.max_iterations);
            report.solve_seconds += r.solve_seconds;
            report.quasi_static_ratio = report.quasi_static_ratio.max(r.quasi_static_ratio);
        }
        world.integration_parameters.dt = dt;
        awake::restore(world, &kept);
        report
    }
}

/// Where an attachment frame's origin is now (W), or `solved` if its body is gone.
fn attachment_point(world: &PhysicsWorld, a: &Attachment, solved: Point3<f64>) -> Point3<f64> {
    world.bodies.get(a.body).map_or(solved, |b| {
        Point3::from(
            (pose_to_na(b.position()) * a.body_from_frame)
                .translation
                .vector,
        )
    })
}

fn negate(w: &Wrench) -> Wrench {
    Wrench::new(-w.moment, -w.force)
}

/// Adds a wrench (force at `point`, moment about `point`, W axes) to a dynamic body.
fn add_wrench(world: &mut PhysicsWorld, body: RigidBodyHandle, w: &Wrench, point: &Point3<f64>) {
    if !world.bodies.get(body).is_some_and(|b| b.is_dynamic())
        || !w.force.iter().chain(w.moment.iter()).all(|v| v.is_finite())
    {
        return;
    }
    let Some(b) = world.bodies.get_mut(body) else {
        return;
    };
    let com = vector_to_na(b.center_of_mass());
    let torque = w.moment + (point.coords - com).cross(&w.force);
    b.add_force(na_to_vector(&w.force), true);
    b.add_torque(na_to_vector(&torque), true);
}
