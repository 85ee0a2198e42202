//! The rod links of a world: inserting, finding and removing them. The per-step update is
//! in `update`.

use std::collections::HashMap;

use nalgebra::Isometry3;
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};

use super::builder::IntoRodLink;
use super::convert::pose_to_na;
use super::error::LinkError;
use super::explicit;
use super::handle::{Arena, RodHandle};
use super::link::{Coupling, LinkTip, RodLink, RodLinkDesc, RodResolution};
use super::mass;
use super::problem::bodies_of;
use super::rider::Riders;
use crate::rod::ElementModel;
use crate::solve::{solve_to_tolerance_with, Extrapolation, Problem, SolveParams, Solver};

/// What one update (or step) did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Rod solves that converged (over all substeps).
    pub solved: usize,
    /// Rod solves that failed (the rod kept its last good state; see its `last_error`).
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
    /// The largest [`QuasiStatic::ratio`](super::QuasiStatic::ratio) of any rod in the step
    /// (over its substeps): the rods' ends' motion rate against their first natural
    /// frequency; well below 1 where quasi-static rods model the real ones.
    pub quasi_static_ratio: f64,
    /// The most Gauss–Seidel sweeps per rapier substep of the step's world steps (rapier's
    /// `num_internal_pgs_iterations`, raised by [`Rods::step`] for rods whose ends joints
    /// hold: see [`Rods::held_sweeps`]; 0 for [`Rods::update`]).
    pub sweeps: usize,
    /// Bodies [`Rods::step`] woke and kept from sleeping in the step because a joint's motor
    /// drives them (a target that moved since the last step, or a velocity target): rapier
    /// would otherwise put a body at rest to sleep before its motor acts whenever dt is at
    /// least its `time_until_sleep` (`docs/coupling.md`, "Joint limits, sleep and large
    /// steps"). 0 for [`Rods::update`].
    pub kept_awake: usize,
}

/// The rod links of one rapier world, as rapier's sets hold bodies: insert, get by
/// generational handle or name, remove.
///
/// The bodies a rod touches have their user forces and torques replaced at every update
/// (rapier keeps user forces across steps, so they are reset, then every rod's reaction is
/// added); add other user forces after [`Rods::update`].
///
/// With the `parallel` feature (on by default) the rods of one update are solved across
/// rayon's threads once their problems are posed (the world is read before and written
/// after, on the calling thread); the results do not depend on the number of threads. Run
/// [`Rods::update`] inside `rayon::ThreadPool::install` to choose the threads.
///
/// ```
/// use rapier3d::prelude::*;
/// use rodchain::rapier::{RodLinkBuilder, Rods};
/// use rodchain::rod::{Material, Rod, Section};
///
/// let mut world = PhysicsWorld::default(); // gravity −9.81 along y
/// let wall = world.insert_body(RigidBodyBuilder::fixed().rotation(Vector::new(-1.5708, 0.0, 0.0)));
/// let ball = world.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.3)), ColliderBuilder::ball(0.02)).0;
/// let rod = Rod::new(0.3, Section::circle(2e-3), Material::STEEL); // along the wall's +z
/// let mut rods = Rods::new();
/// let handle = rods.insert(&mut world, RodLinkBuilder::clamp(rod, wall, ball)).expect("rod");
/// for _ in 0..120 { rods.step(&mut world); }
/// let sag = world.bodies[ball].translation().y; // the ball hangs on the steel rod
/// assert!(sag < 0.0 && sag > -0.01, "{sag}");
/// # assert!(rods.get(handle).is_some_and(|l| l.last_error.is_none()));
/// ```
#[derive(Clone, Debug)]
pub struct Rods {
    pub(crate) links: Arena<RodLink>,
    names: HashMap<String, RodHandle>,
    inserted: usize,
    /// The bodies' own additional mass properties, from before rods lumped mass into them.
    mass_origins: mass::Origins,
    /// Whether [`Rods::insert`] lumps the mass of a rod that carries its weight into its
    /// end bodies (its weight then acts once, through the rod's reactions; `docs/coupling.md`,
    /// "The rod's own mass"). Default true; false leaves the rod massless to rapier (its
    /// weight pulls its bodies without its inertia). Read at insertion. A body's own
    /// additional mass properties are read when the first rod lumps into it and given back
    /// when the last is removed; rapier's `RigidBody::mass` includes the lumps (see
    /// [`Rods::own_mass`]).
    pub lump_mass: bool,
    /// Solver parameters for every rod (stability assessment is off by default here, and
    /// an extensible rod may be stretched by up to 10 % before it is called unreachable;
    /// `max_total_iterations` and `max_warm_iterations` are set from the budgets below).
    pub params: SolveParams,
    /// Damping ratio ζ of the implicit springs (relative to critical for the two bodies'
    /// series mass or rotational inertia at the anchor), for the links that keep springs (a
    /// rod ending on a body that joints hold, or between two free bodies). Default 0.1. A
    /// body that only rods hold from fixed or kinematic bodies is stepped without springs
    /// and feels only the rods' declared damping (`RodLinkDesc::damping`).
    pub damping_ratio: f64,
    /// How a rider is coupled: a dynamic body that no joint holds and that one rod holds,
    /// clamped at both ends, from another dynamic body, its holder (an arm's payload on its
    /// last link, a payload spun on a motor's hub, the second of two rods in series).
    /// Default [`Riders::Condensed`]: joined to its holder by a fixed joint at the rod's
    /// deflected tip, the rod solved under the rider's weight and d'Alembert inertia (it does
    /// not vibrate on its rod); [`Riders::Springs`]: the implicit springs of a rod between
    /// jointed bodies (it vibrates, damped, its loads a step late). Read at every update
    /// (`docs/coupling.md`, "Riders condensed into their holders").
    pub riders: Riders,
    /// Newton iterations a rod may spend in one step (warm from its last state, along the
    /// way from the last poses to the new ones), per `max_step_motion` its ends moved since
    /// the last solve (a step that moved them 3 × `max_step_motion` gets 3 × the budget,
    /// at most `recovery_budget`). Past it the rod keeps its last good state for this step,
    /// reports the failure, and recovers in the next. Default 30.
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
    /// The Gauss–Seidel sweeps per rapier substep [`Rods::step`] raises the world's
    /// `num_internal_pgs_iterations` to (never lowers it) where a rod's stiff springs join
    /// two bodies that joints hold, so that rapier's joints, not the springs, carry the
    /// rod's load at rest; [`Rods::step`] then also substeps until the springs' rows are
    /// soft enough for them (a = k·w·h² ≤ 1: `docs/coupling.md`, "Rods between jointed
    /// bodies"). Default 32; 0 to disable.
    pub held_sweeps: usize,
    /// The bodies that only rods hold: their step's state and buffers (`integrate`).
    pub(crate) integration: super::integrate::Work,
    /// The motorised joints' targets as the last step saw them (`awake`).
    pub(crate) motor_targets: HashMap<rapier3d::prelude::ImpulseJointHandle, super::awake::Targets>,
    /// Each link's rider and holder as the last update classified them (`rider::classify`'s
    /// buffer, kept so that a warm update allocates nothing).
    pub(crate) rider_candidates: Vec<Option<(RigidBodyHandle, RigidBodyHandle)>>,
}

impl Default for Rods {
    fn default() -> Self {
        Self {
            links: Arena::default(),
            names: HashMap::new(),
            inserted: 0,
            mass_origins: mass::Origins::new(),
            lump_mass: true,
            params: SolveParams {
                assess_stability: false,
                // a rod between moving bodies can be stretched for a step before the
                // springs pull it back; its force is what pulls them back
                max_axial_strain: 0.1,
                ..SolveParams::default()
            },
            damping_ratio: 0.1,
            riders: Riders::Condensed,
            iteration_budget: 30,
            recovery_budget: 400,
            max_step_motion: 0.05,
            max_substeps: 16,
            held_sweeps: 32,
            integration: super::integrate::Work::default(),
            rider_candidates: Vec::new(),
            motor_targets: HashMap::new(),
        }
    }
}

impl Rods {
    /// No rods.
    pub fn new() -> Self {
        Self::default()
    }

    /// Inserts a rod link (a [`RodLinkBuilder`](super::RodLinkBuilder) or a plain
    /// [`RodLinkDesc`]): checks the bodies, the section shape and the coupling, resolves
    /// the model (unset: the least a spatial rod with this tip needs,
    /// [`ElementModel::least`]), a guide's starting
    /// effective length (the distance from the base to the guide, at most the total length)
    /// and n (solving once when n comes from a tolerance).
    ///
    /// A rod with weight lumps its mass into its end bodies (added to their own additional
    /// mass properties; `docs/coupling.md`, "The rod's own mass"). Bodies the rod touches
    /// are kept awake. If the world has never been stepped, it is
    /// stepped once with dt = 0 so that the bodies' mass properties (and centres of mass,
    /// where the rod's forces become torques) are valid.
    pub fn insert(
        &mut self,
        world: &mut PhysicsWorld,
        link: impl IntoRodLink,
    ) -> Result<RodHandle, LinkError> {
        let mut desc = link.into_desc(world, self.inserted);
        if self.names.contains_key(&desc.name) {
            return Err(LinkError::DuplicateName(desc.name));
        }
        if let Some(model) = &desc.stress {
            let allowable = match model.allowable_stress {
                Some(a) if !(a.is_finite() && a > 0.0) => Err((
                    "allowable_stress",
                    format!("must be a positive finite number [Pa], got {a}"),
                )),
                _ => Ok(()),
            };
            if let Err((parameter, message)) = model.shape.check().and(allowable) {
                return Err(LinkError::Section {
                    link: desc.name.clone(),
                    parameter,
                    message,
                });
            }
        }
        for (body, end) in bodies_of(&desc) {
            if world.bodies.get(body).is_none() {
                return Err(LinkError::MissingBody {
                    link: desc.name.clone(),
                    end,
                });
            }
        }
        let needs_mass = bodies_of(&desc).any(|(h, _)| {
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
        for (h, _) in bodies_of(&desc) {
            if let Some(b) = world.bodies.get_mut(h) {
                b.wake_up(true);
            }
        }
        let frame = |h: RigidBodyHandle, f: &Isometry3<f64>| {
            world.bodies.get(h).map(|b| pose_to_na(b.position()) * f)
        };
        if let LinkTip::Guide {
            guide,
            total_length,
            ..
        } = &desc.tip
        {
            // the effective length's starting guess: the base-to-guide distance now
            let base = frame(desc.base.body, &desc.base.body_from_frame);
            let at = frame(guide.body, &guide.body_from_frame);
            if let (Some(b), Some(g)) = (base, at) {
                let d = (g.translation.vector - b.translation.vector).norm();
                desc.rod.length = if d > 0.0 {
                    d.min(*total_length)
                } else {
                    *total_length
                };
            }
        }
        let held = matches!(desc.tip, LinkTip::Clamp(_) | LinkTip::Pin(_));
        let model = desc.model.unwrap_or(ElementModel::least(false, held));
        let (segments, solution) = match desc.resolution {
            RodResolution::Segments(n) => (n, None),
            RodResolution::Tolerance(tol) => {
                let problem = self.problem_at_insertion(world, &desc, model).ok_or(
                    LinkError::MissingBody {
                        link: desc.name.clone(),
                        end: "base",
                    },
                )?;
                let (s, r) =
                    solve_to_tolerance_with(&problem, tol, &self.params, Extrapolation::Never)
                        .map_err(|source| LinkError::Solve {
                            link: desc.name.clone(),
                            source,
                        })?;
                (r.segments, Some(s))
            }
        };
        let name = desc.name.clone();
        let lumps = if self.lump_mass {
            mass::lumps(&desc)
        } else {
            Vec::new()
        };
        let solver = solution.map_or_else(Solver::new, Solver::with_solution);
        let handle = self.links.insert(RodLink {
            desc,
            model,
            segments,
            last_error: None,
            failures: 0,
            total_failures: 0,
            solve_seconds: 0.0,
            solver,
            spring: Vec::new(),
            held_spring_rate: 0.0,
            last_relative: None,
            solved_relative: None,
            solved_base: None,
            pending: None,
            contacts: Vec::new(),
            contact_warm: None,
            quasi_static: mass::QuasiStatic::default(),
            lumps,
            last_velocity: None,
            rider: None,
        });
        // the rod's mass into its end bodies (a rod with weight: see `mass`)
        let lumped: Vec<RigidBodyHandle> = self
            .links
            .get(handle)
            .map(|l| l.lumps.iter().map(|p| p.body).collect())
            .unwrap_or_default();
        mass::refresh(world, self.links.values(), &mut self.mass_origins, &lumped);
        self.names.insert(name, handle);
        self.inserted += 1;
        Ok(handle)
    }

    /// The problem a new link poses at the bodies' poses now (n is chosen later).
    fn problem_at_insertion(
        &self,
        world: &PhysicsWorld,
        desc: &RodLinkDesc,
        model: ElementModel,
    ) -> Option<Problem> {
        // n is a placeholder: choosing it from a tolerance sets its own
        super::problem::problem_of(world, desc, model, 1)
    }

    /// Removes a rod link and what it put into the world: its spring joints, its lumped mass
    /// (the bodies get their own mass properties back), and its last
    /// wrench on the bodies no other rod touches (their user forces are reset). The link, or
    /// `None` for a handle that is not (or no longer) in the set.
    pub fn remove(&mut self, world: &mut PhysicsWorld, handle: RodHandle) -> Option<RodLink> {
        let link = self.links.remove(handle)?;
        self.names.remove(&link.desc.name);
        for joint in &link.spring {
            world.impulse_joints.remove(*joint, true);
        }
        if let Some(r) = &link.rider {
            world.impulse_joints.remove(r.joint, true);
        }
        let lumped: Vec<RigidBodyHandle> = link.lumps.iter().map(|p| p.body).collect();
        mass::refresh(world, self.links.values(), &mut self.mass_origins, &lumped);
        for (body, _) in bodies_of(&link.desc) {
            let shared = self
                .links
                .values()
                .any(|l| bodies_of(&l.desc).any(|(b, _)| b == body));
            if let (false, Some(b)) = (shared, world.bodies.get_mut(body)) {
                b.reset_forces(true);
                b.reset_torques(true);
            }
        }
        Some(link)
    }

    /// The link of a handle.
    pub fn get(&self, handle: RodHandle) -> Option<&RodLink> {
        self.links.get(handle)
    }

    /// The link of a handle, to change its description between steps (its
    /// [`RodContact`](super::RodContact), e.g. the friction of a rod loaded from URDF).
    pub fn get_mut(&mut self, handle: RodHandle) -> Option<&mut RodLink> {
        self.links.get_mut(handle)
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
        self.links.iter()
    }

    /// How many links there are.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Mutable access to a link's description (e.g. to change a free end's load).
    pub fn desc_mut(&mut self, handle: RodHandle) -> Option<&mut RodLinkDesc> {
        self.links.get_mut(handle).map(|l| &mut l.desc)
    }

    pub(crate) fn links_mut(&mut self) -> impl Iterator<Item = &mut RodLink> {
        self.links.values_mut()
    }

    pub(crate) fn links(&self) -> impl Iterator<Item = &RodLink> {
        self.links.values()
    }
}
