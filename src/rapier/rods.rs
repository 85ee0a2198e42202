//! The rod links of a world, and the per-step update: read poses → solve → apply → step.

use std::collections::HashMap;
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};
use super::explicit;
use super::link::{Attachment, Coupling, LinkError, LinkTip, RodLink, RodLinkDesc, RodResolution};
use super::spring;
use super::substeps;
use crate::math::Wrench;
use crate::solve::{
    solve, solve_to_tolerance_with, Extrapolation, Problem, SolveParams, TipCondition,
};

/// Identifies a rod link in [`Rods`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RodHandle(pub usize);

/// What one update did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Rod solves that converged (over all substeps).
    pub solved: usize,
    /// Rod solves that failed (the rod kept its last good state).
    pub failed: usize,
    /// The most Newton iterations any rod took.
    pub max_iterations: usize,
    /// Wall time of all solves \[s\].
    pub solve_seconds: f64,
    /// Substeps the step was divided into ([`Rods::step`]; 0 for [`Rods::update`] alone).
    pub substeps: usize,
    /// The time step of each world step made \[s\] (dt / `substeps`; 0 for [`Rods::update`]).
    /// rapier's motor impulses are per substep of this step: see
    /// `UrdfScene::joint_motor_effort`.
    pub substep_dt: f64,
    /// Wall time of the world steps \[s\].
    pub world_seconds: f64,
}

/// The rod links of one rapier world.
///
/// The bodies a rod touches have their user forces and torques replaced at every update
/// (rapier keeps user forces across steps, so they are reset, then every rod's reaction is
/// added); add other user forces after [`Rods::update`].
#[derive(Clone, Debug)]
pub struct Rods {
    links: Vec<RodLink>,
    names: HashMap<String, RodHandle>,
    /// Solver parameters for every rod (stability assessment is off by default here, and
    /// an extensible rod may be stretched by up to 10 % before it is called unreachable;
    /// `max_total_iterations` and `max_warm_iterations` are set from the budgets below).
    pub params: SolveParams,
    /// Damping ratio ζ of the implicit springs (relative to critical for the two bodies'
    /// series mass or rotational inertia at the anchor). Default 0.1: a little structural
    /// damping so that quasi-static scenes settle.
    pub damping_ratio: f64,
    /// Newton iterations a rod may spend in one step (warm from its last state, along the
    /// way from the last poses to the new ones), per `max_step_motion` its ends moved since
    /// the last solve (a step that moved them 3 × `max_step_motion` gets 3 × the budget,
    /// at most `recovery_budget`). Past it the rod keeps its last good state for this step,
    /// reports the failure, and recovers in the next. Default 25.
    pub iteration_budget: usize,
    /// Newton iterations a rod whose last step failed may spend on the next one (warm
    /// again, then continuation from the straight rod). Default 400.
    pub recovery_budget: usize,
    /// [`Rods::step`] subdivides a world step when some rod's two ends would move relative
    /// to each other by more than this in it (relative displacement over the rod length
    /// plus relative rotation \[rad\]; see `docs/coupling.md`). Default 0.05.
    pub max_step_motion: f64,
    /// The most substeps [`Rods::step`] divides a step into. Default 16.
    pub max_substeps: usize,
}

impl Default for Rods {
    fn default() -> Self {
        Self {
            links: Vec::new(),
            names: HashMap::new(),
            params: SolveParams {
                assess_stability: false,
                // a rod between moving bodies can be stretched for a step before the
                // springs pull it back; its force is what pulls them back
                max_axial_strain: 0.1,
                ..SolveParams::default()
            },
            damping_ratio: 0.1,
            iteration_budget: 25,
            recovery_budget: 400,
            max_step_motion: 0.05,
            max_substeps: 16,
        }
    }
}

/// The problem a link poses at the world's current body poses.
fn problem_of(
    world: &PhysicsWorld,
    link: &RodLinkDesc,
    model: crate::rod::ElementModel,
    segments: usize,
) -> Option<Problem> {
    // an explicit link is solved at the poses half a step ahead (see `explicit`)
    let pose = |h: RigidBodyHandle| {
        world.bodies.get(h).map(|b| match link.coupling {
            Coupling::Explicit => explicit::predicted_pose(world, b),
            Coupling::Implicit => pose_to_na(b.position()),
        })
    };
    let world_from_base = pose(link.base.body)? * link.base.body_from_frame;
    let tip = match &link.tip {
        LinkTip::Free { load, frame } => TipCondition::Load {
            wrench: *load,
            frame: *frame,
        },
        LinkTip::Clamp(a) => TipCondition::Pose(pose(a.body)? * a.body_from_frame),
        LinkTip::Pin(a) => {
            TipCondition::Pin((pose(a.body)? * a.body_from_frame).translation.vector)
        }
        LinkTip::Guide {
            guide,
            total_length,
            ..
        } => TipCondition::Guide {
            world_from_guide: pose(guide.body)? * guide.body_from_frame,
            total_length: *total_length,
        },
    };
    let gravity = if link.weight {
        vector_to_na(world.gravity)
    } else {
        Vector3::zeros()
    };
    Some(Problem {
        rod: link.rod,
        model,
        segments,
        world_from_base,
        gravity,
        tip,
    })
}

impl Rods {
    /// No rods.
    pub fn new() -> Self {
        Self::default()
    }

    /// Inserts a rod link: checks the bodies, resolves the model and n (solving once when n
    /// comes from a tolerance). With `desc.model` `None` the model is the least a spatial rod
    /// with this tip needs: thin (free end, guide) or thin-extensible (clamp, pin, whose
    /// straight state would be singular without extension).
    ///
    /// Bodies the rod touches are kept awake. If the world has never been stepped, it is
    /// stepped once with dt = 0 so that the bodies' mass properties (and centres of mass,
    /// where the rod's forces become torques) are valid.
    pub fn insert(
        &mut self,
        world: &mut PhysicsWorld,
        desc: RodLinkDesc,
    ) -> Result<RodHandle, LinkError> {
        if self.names.contains_key(&desc.name) {
            return Err(LinkError::DuplicateName(desc.name));
        }
        let missing = |end| LinkError::MissingBody {
            link: desc.name.clone(),
            end,
        };
        if world.bodies.get(desc.base.body).is_none() {
            return Err(missing("base"));
        }
        if let Some(tip) = desc.tip.body() {
            if world.bodies.get(tip).is_none() {
                return Err(missing("tip"));
            }
        }
        let needs_mass = [Some(desc.base.body), desc.tip.body()]
            .into_iter()
            .flatten()
            .any(|h| {
                world
                    .bodies
                    .get(h)
                    .is_some_and(|b| b.is_dynamic() && b.mass() == 0.0)
            });
        if needs_mass {
            let dt = world.integration_parameters.dt;
            world.integration_parameters.dt = 0.0;
            world.step();
            world.integration_parameters.dt = dt;
        }
        if desc.coupling == Coupling::Explicit {
            let ratio = explicit::stiffness_ratio(world, &desc);
            if ratio.is_nan() || ratio >= 1.0 {
                return Err(LinkError::UnstableCoupling {
                    link: desc.name.clone(),
                    ratio,
                });
            }
        }
        for h in [Some(desc.base.body), desc.tip.body()]
            .into_iter()
            .flatten()
        {
            if let Some(b) = world.bodies.get_mut(h) {
                b.wake_up(true);
            }
        }
        let probe = problem_of(world, &desc, crate::rod::ElementModel::Thin, 1)
            .ok_or_else(|| missing("base"))?;
        // a scene moves: a rod that starts in a plane need not stay in it, so the default is
        // spatial; planar models are for mechanisms known to be planar (say so in `model`)
        let model = desc.model.unwrap_or(match desc.tip {
            LinkTip::Clamp(_) | LinkTip::Pin(_) => crate::rod::ElementModel::ThinExtensible,
            LinkTip::Free { .. } | LinkTip::Guide { .. } => crate::rod::ElementModel::Thin,
        });
        let (segments, solution) = match desc.resolution {
            RodResolution::Segments(n) => (n, None),
            RodResolution::Tolerance(tol) => {
                let problem = Problem { model, ..probe };
                let (s, r) =
                    solve_to_tolerance_with(&problem, tol, &self.params, Extrapolation::Never)
                        .map_err(|source| LinkError::Solve {
                            link: desc.name.clone(),
                            source,
                        })?;
                (r.segments, Some(s))
            }
        };
        let handle = RodHandle(self.links.len());
        self.names.insert(desc.name.clone(), handle);
        let warm = solution.as_ref().map(|s| s.state.clone());
        self.links.push(RodLink {
            desc,
            model,
            segments,
            solution,
            last_error: None,
            failures: 0,
            total_failures: 0,
            solve_seconds: 0.0,
            warm,
            spring: Vec::new(),
            last_relative: None,
            solved_relative: None,
        });
        Ok(handle)
    }

    /// The link of a handle.
    pub fn get(&self, handle: RodHandle) -> Option<&RodLink> {
        self.links.get(handle.0)
    }

    /// The handle of a link by name.
    pub fn handle(&self, name: &str) -> Option<RodHandle> {
        self.names.get(name).copied()
    }

    /// The link of a name.
    pub fn by_name(&self, name: &str) -> Option<&RodLink> {
        self.handle(name).and_then(|h| self.get(h))
    }

    /// All links with their handles.
    pub fn iter(&self) -> impl Iterator<Item = (RodHandle, &RodLink)> {
        self.links
            .iter()
            .enumerate()
            .map(|(i, l)| (RodHandle(i), l))
    }

    /// Mutable access to a link's description (e.g. to change a free end's load).
    pub fn desc_mut(&mut self, handle: RodHandle) -> Option<&mut RodLinkDesc> {
        self.links.get_mut(handle.0).map(|l| &mut l.desc)
    }

    /// Solves every rod at the bodies' current poses and applies the results, without
    /// stepping: 1. read poses (f64 relative poses); 2. solve, warm-started; a failed solve
    /// keeps the last good state and reports; 3. reset the touched bodies' user forces and
    /// apply each rod's negated end wrenches (force at the attachment point, torque about
    /// the centre of mass); 4. re-anchor the implicit springs; 5. place carried bodies.
    pub fn update(&mut self, world: &mut PhysicsWorld) -> StepReport {
        let mut report = StepReport::default();
        let dt = f64::from(world.integration_parameters.dt);
        for link in &mut self.links {
            let relative = substeps::relative_pose(world, link);
            link.last_relative = relative.map(|g| (g, dt));
            let Some(problem) = problem_of(world, &link.desc, link.model, link.segments) else {
                link.failures += 1;
                link.total_failures += 1;
                report.failed += 1;
                continue;
            };
            // the budget grows with how far the ends moved since the last solve: the warm
            // path then takes several continuation steps, as a substepped world would
            let moved = match (&link.solved_relative, &relative) {
                (Some(a), Some(b)) => substeps::motion(a, b, link.desc.rod.length),
                _ => 0.0,
            };
            let legs = if self.max_step_motion > 0.0 && moved.is_finite() {
                ((moved / self.max_step_motion).ceil() as usize).max(1)
            } else {
                1
            };
            let budget =
                (self.iteration_budget * legs).min(self.recovery_budget.max(self.iteration_budget));
            let mut params = self.params;
            params.max_warm_iterations = budget;
            params.max_total_iterations = if link.failures == 0 {
                budget
            } else {
                self.recovery_budget.max(budget)
            };
            params.tip_stiffness =
                link.desc.coupling == Coupling::Implicit && link.desc.tip.body().is_some();
            let start = Instant::now();
            let result = solve(&problem, &params, link.warm.as_ref());
            link.solve_seconds = start.elapsed().as_secs_f64();
            report.solve_seconds += link.solve_seconds;
            match result {
                Ok(s) => {
                    report.solved += 1;
                    report.max_iterations = report.max_iterations.max(s.report.iterations);
                    link.warm = Some(s.state.clone());
                    link.solved_relative = relative;
                    link.solution = Some(s);
                    link.last_error = None;
                    link.failures = 0;
                }
                Err(e) => {
                    report.failed += 1;
                    link.failures += 1;
                    link.total_failures += 1;
                    link.last_error = Some(e);
                }
            }
        }
        // reset every touched body once, then add every rod's reactions
        for link in &self.links {
            for h in [Some(link.desc.base.body), link.desc.tip.body()]
                .into_iter()
                .flatten()
            {
                if let Some(b) = world.bodies.get_mut(h) {
                    b.reset_forces(true);
                    b.reset_torques(true);
                }
            }
        }
        for link in &mut self.links {
            let Some(s) = &link.solution else { continue };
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
            // after a failed solve the springs keep their frames (and the bodies their last
            // good wrench), so that they pull the bodies back towards the last good state
            if link.desc.coupling == Coupling::Implicit && link.last_error.is_none() {
                spring::update(world, link, self.damping_ratio);
            }
        }
        report
    }

    /// [`Rods::update`], then one world step; or, when some rod's ends would move too far
    /// relative to each other in one step (see [`Rods::max_step_motion`]), m substeps of
    /// dt/m, each an update and a world step (the report's `substeps`). The world's dt is
    /// restored afterwards. User forces on the bodies the rods touch are replaced at every
    /// update: to add some, call [`Rods::update`], add them, and step the world yourself
    /// (then without substeps).
    pub fn step(&mut self, world: &mut PhysicsWorld) -> StepReport {
        let m = substeps::substeps_needed(
            world,
            self.links.iter(),
            self.max_step_motion,
            self.max_substeps,
        );
        let dt = world.integration_parameters.dt;
        let substep = dt / m as f32;
        world.integration_parameters.dt = substep;
        let mut report = StepReport {
            substeps: m,
            substep_dt: f64::from(substep),
            ..StepReport::default()
        };
        for _ in 0..m {
            let r = self.update(world);
            let start = Instant::now();
            world.step();
            report.world_seconds += start.elapsed().as_secs_f64();
            report.solved += r.solved;
            report.failed += r.failed;
            report.max_iterations = report.max_iterations.max(r.max_iterations);
            report.solve_seconds += r.solve_seconds;
        }
        world.integration_parameters.dt = dt;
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
    let Some(b) = world.bodies.get_mut(body) else {
        return;
    };
    if !b.is_dynamic() || !w.force.iter().chain(w.moment.iter()).all(|v| v.is_finite()) {
        return;
    }
    let com = vector_to_na(b.center_of_mass());
    let torque = w.moment + (point.coords - com).cross(&w.force);
    b.add_force(na_to_vector(&w.force), true);
    b.add_torque(na_to_vector(&torque), true);
}
