//! The rod links of a world, and the per-step update: read poses → solve → apply → step.

use std::collections::HashMap;
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};
use super::link::{Coupling, LinkError, LinkTip, RodLink, RodLinkDesc, RodResolution};
use super::spring;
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
    /// Rods whose solve converged.
    pub solved: usize,
    /// Rods whose solve failed (they kept their last good state).
    pub failed: usize,
    /// The most Newton iterations any rod took.
    pub max_iterations: usize,
    /// Wall time of all solves \[s\].
    pub solve_seconds: f64,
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
    /// Solver parameters for every rod (stability assessment is off by default here).
    pub params: SolveParams,
    /// Damping ratio ζ of the implicit spring (relative to critical for the tip body's mass
    /// or largest principal inertia). Default 0.1: a little structural damping so that
    /// quasi-static scenes settle.
    pub damping_ratio: f64,
}

impl Default for Rods {
    fn default() -> Self {
        Self {
            links: Vec::new(),
            names: HashMap::new(),
            params: SolveParams {
                assess_stability: false,
                ..SolveParams::default()
            },
            damping_ratio: 0.1,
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
    let pose = |h: RigidBodyHandle| world.bodies.get(h).map(|b| pose_to_na(b.position()));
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
            solve_seconds: 0.0,
            warm,
            spring: Vec::new(),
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
        for link in &mut self.links {
            let Some(problem) = problem_of(world, &link.desc, link.model, link.segments) else {
                link.failures += 1;
                report.failed += 1;
                continue;
            };
            let mut params = self.params;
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
                    link.solution = Some(s);
                    link.last_error = None;
                    link.failures = 0;
                }
                Err(e) => {
                    report.failed += 1;
                    link.failures += 1;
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
            let base_point = s.shape.first().copied().unwrap_or_else(Point3::origin);
            add_wrench(
                world,
                link.desc.base.body,
                &negate(&s.base_wrench),
                &base_point,
            );
            if let Some(tip) = link.desc.tip.body() {
                add_wrench(
                    world,
                    tip,
                    &negate(&s.tip_wrench),
                    &Point3::from(s.tip.translation.vector),
                );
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
            if link.desc.coupling == Coupling::Implicit {
                spring::update(world, link, self.damping_ratio);
            }
        }
        report
    }

    /// [`Rods::update`], then one world step.
    pub fn step(&mut self, world: &mut PhysicsWorld) -> StepReport {
        let report = self.update(world);
        world.step();
        report
    }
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
