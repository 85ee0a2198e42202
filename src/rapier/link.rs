//! A rod link: its description (plain data) and its state between steps.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::{
    CoefficientCombineRule, ColliderHandle, ImpulseJointHandle, InteractionGroups, RigidBodyHandle,
};

use super::error::StepError;
use super::mass::{Lump, QuasiStatic};
use crate::contact::Environment;
use crate::math::Wrench;
use crate::rod::{ElementModel, Rod, Section, StressModel, StressPeak};
use crate::solve::{
    peak_stress, BaseCondition, ContactForce, ContactState, LoadFrame, Problem, SectionWrench,
    Solution, SolveParams, Solver,
};

/// A frame fixed on a rigid body: `body_from_frame` is its pose in the body's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// The body.
    pub body: RigidBodyHandle,
    /// The frame in the body's local coordinates.
    pub body_from_frame: Isometry3<f64>,
}

/// What holds the rod's tip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinkTip {
    /// A free end carrying a load (force, and moment about the tip point).
    Free {
        /// The load on the rod's tip.
        load: Wrench,
        /// Whose axes the load's components are fixed in.
        frame: LoadFrame,
    },
    /// The tip frame is clamped to this frame.
    Clamp(Attachment),
    /// The tip point is pinned at this frame's origin (free to rotate).
    Pin(Attachment),
    /// The rod slides without friction through a guide at this frame, along its z axis.
    Guide {
        /// The guide frame on its body.
        guide: Attachment,
        /// L₀ \[m\], the rod's total length.
        total_length: f64,
        /// A body carried at the rod's free end beyond the guide (set kinematically each
        /// step to the end's pose), e.g. an end-effector.
        carried: Option<RigidBodyHandle>,
    },
}

impl LinkTip {
    /// The tip body, if the tip is held by one.
    pub fn body(&self) -> Option<RigidBodyHandle> {
        match self {
            LinkTip::Free { .. } => None,
            LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } => Some(a.body),
        }
    }
}

/// How n is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RodResolution {
    /// A fixed number of elements.
    Segments(usize),
    /// n chosen once, at insertion, for this centreline tolerance (fraction of the length).
    Tolerance(f64),
}

/// How the rod's wrench reaches the bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Coupling {
    /// The end wrenches are applied as user forces, held for the whole step, from the rod
    /// solved at the bodies' poses predicted half a step ahead: stable for k·dt²/m < 4 and
    /// accurate below 1, so [`Rods::insert`](super::Rods::insert) refuses it for a rod
    /// whose k·dt²/m is 1 or more (soft rods on heavy bodies). Cheaper: no springs, no tip
    /// stiffness.
    Explicit,
    /// The end wrenches are applied explicitly and the rod's tangent stiffness is carried
    /// implicitly by a joint-motor spring between the two bodies, re-anchored at the
    /// current poses every step (linearly implicit). Default.
    #[default]
    Implicit,
}

/// Everything that defines a rod link (plain data; see [`crate::rapier::Rods::insert`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RodLinkDesc {
    /// A name to find the link by.
    pub name: String,
    /// The rod; for a guide, `rod.length` is the starting guess for the effective length.
    pub rod: Rod,
    /// The element model; `None` picks the least the boundary conditions need.
    pub model: Option<ElementModel>,
    /// n, or a tolerance to choose it from ([`RodLinkBuilder`](super::RodLinkBuilder) sets
    /// 50 elements unless told otherwise).
    pub resolution: RodResolution,
    /// Whether the rod carries its own weight (world gravity, `rod.material.density`); its
    /// mass then goes into its end bodies too (`Rods::lump_mass`, `docs/coupling.md`, "The
    /// rod's own mass").
    pub weight: bool,
    /// What holds the rod's base: [`BaseCondition::Clamp`] (the base frame fixed to the
    /// base body), `Pin` (a ball joint at the base frame's origin: the rod applies no moment
    /// to the base body, and its frame's rotation is only the first step's guess), `Guide`
    /// (a carriage sliding along an axis of the base frame) or `Free`.
    pub base_hold: BaseCondition,
    /// The rod's base frame on the base body (the rod runs along its +z).
    pub base: Attachment,
    /// The tip condition.
    pub tip: LinkTip,
    /// How the wrench reaches the bodies ([`Coupling::default`] is [`Coupling::Implicit`]).
    pub coupling: Coupling,
    /// The rod's structural damping, as a Kelvin–Voigt retardation time τ \[s\]: the end
    /// wrenches gain −τ·K·ξ_rel (K the rod's tangent stiffness, ξ_rel its ends' relative
    /// twist), so that a mode of angular frequency ω on the rod's stiffness is damped with
    /// ratio ζ = ωτ/2. Default 0: the rod dissipates nothing (`docs/coupling.md`).
    pub damping: f64,
    /// Whether and how the rod collides with the world's colliders (`None`: it passes
    /// through them; [`RodLinkBuilder`](super::RodLinkBuilder) leaves it off unless told).
    pub contact: Option<RodContact>,
    /// The section's shape for stresses and the allowable stress (`None`: no stresses;
    /// [`RodLinkBuilder`](super::RodLinkBuilder) leaves it off unless told).
    pub stress: Option<StressModel>,
}

/// A rod link in a world: its description, resolved discretisation and last state.
#[derive(Clone, Debug)]
pub struct RodLink {
    /// The description it was inserted with.
    pub desc: RodLinkDesc,
    /// The element model in use.
    pub model: ElementModel,
    /// n in use.
    pub segments: usize,
    /// The error of the last solve, if it failed (the last good solution is kept).
    pub last_error: Option<StepError>,
    /// Solves that failed in a row.
    pub failures: usize,
    /// Solves that failed since insertion.
    pub total_failures: usize,
    /// Wall time of the last solve \[s\].
    pub solve_seconds: f64,
    /// The rod's solver: its last converged solution (the next step's warm start) and its
    /// workspace.
    pub(crate) solver: Solver,
    pub(crate) spring: Vec<ImpulseJointHandle>,
    /// k·w of the stiffest spring row between bodies that joints hold (k its stiffness, w
    /// the inverse mass rapier's row sees) \[1/s²\]; 0 when a body moves freely or there
    /// are no springs (see `substeps::sweeps_needed`).
    pub(crate) held_spring_rate: f64,
    /// base_from_tip at the last update, and the time step that followed it \[s\].
    pub(crate) last_relative: Option<(Isometry3<f64>, f64)>,
    /// base_from_tip at the last successful solve.
    pub(crate) solved_relative: Option<Isometry3<f64>>,
    /// world_from_base of the last successful solve.
    pub(crate) solved_base: Option<Isometry3<f64>>,
    /// The problem posed by this step's poses, until it is solved.
    pub(crate) pending: Option<Pending>,
    /// The contacts of the last good solution (a colliding rod).
    pub contacts: Vec<WorldContact>,
    /// The colliders of the last contact solve, in order, and its unknowns.
    pub(crate) contact_warm: Option<(Vec<ColliderHandle>, ContactState)>,
    /// Whether the quasi-static rod is a good model at the last update: its ends' motion
    /// against its first natural frequency (`docs/coupling.md`, "The rod's own mass").
    pub quasi_static: QuasiStatic,
    /// The rod's mass lumped into its end bodies (`mass`; none without weight).
    pub(crate) lumps: Vec<Lump>,
    /// The ends' relative velocity and angular velocity at the last update (W axes).
    pub(crate) last_velocity: Option<(Vector3<f64>, Vector3<f64>)>,
    /// The tip body condensed into the base body (`rider`), if it is a rider.
    pub(crate) rider: Option<super::rider::Rider>,
}

/// A problem posed from the world, waiting to be solved (apart from the world, so that the
/// links can be solved in parallel).
#[derive(Clone, Debug)]
pub(crate) struct Pending {
    /// The problem at this step's poses.
    pub(crate) problem: Problem,
    /// The parameters, with this step's iteration budget.
    pub(crate) params: SolveParams,
    /// base_from_tip at these poses.
    pub(crate) relative: Option<Isometry3<f64>>,
    /// The colliders near a colliding rod, as obstacles.
    pub(crate) surroundings: Option<Surroundings>,
}

impl RodLink {
    /// Whether the link's tip body is a rider condensed into its base body
    /// ([`Riders::Condensed`](super::Riders::Condensed)): joined to it by a fixed joint at the
    /// rod's deflected tip, the rod solved with its tip free under the rider's weight and
    /// d'Alembert inertia.
    pub fn condensed(&self) -> bool {
        self.rider.is_some()
    }
    /// The last converged solution (shape, end wrenches, effective length, report); a failed
    /// solve keeps the one before it.
    pub fn solution(&self) -> Option<&Solution> {
        self.solver.solution()
    }
    /// The wrench the rod applies to its base body at the base point (W axes, moment about
    /// the base point), from the last good solution.
    pub fn base_reaction(&self) -> Option<Wrench> {
        self.solution()
            .map(|s| Wrench::new(-s.base_wrench.moment, -s.base_wrench.force))
    }
    /// The wrench the rod applies to its tip body at the tip point (W axes).
    pub fn tip_reaction(&self) -> Option<Wrench> {
        self.solution()
            .map(|s| Wrench::new(-s.tip_wrench.moment, -s.tip_wrench.force))
    }
    /// The internal wrench at every cross-section of the last good solution, base to tip,
    /// its contact forces among the loads ([`Solution::sections_with_contacts`]: components
    /// in each section's principal frame), computed when asked for.
    pub fn sections(&self) -> Option<Vec<SectionWrench>> {
        let contacts: Vec<ContactForce> = self.contacts.iter().map(|c| c.contact).collect();
        self.solution().map(|s| s.sections_with_contacts(&contacts))
    }
    /// The largest von Mises stress of the last good solution, where it is and its
    /// utilisation (`None` without [`RodLinkDesc::stress`] or before a solution).
    pub fn stress(&self) -> Option<StressPeak> {
        let model = self.desc.stress.as_ref()?;
        peak_stress(&self.sections()?, model)
    }
    /// The largest von Mises stress over the allowable stress (`None` without one).
    pub fn utilisation(&self) -> Option<f64> {
        self.stress()?.utilisation
    }
    /// The effective length l (base to guide) for a guide, else the rod length.
    pub fn effective_length(&self) -> Option<f64> {
        self.solution().map(|s| s.state.length)
    }

    /// Whether the last solution pushes the rod's ends together harder than the least Euler
    /// load any rod with a clamped base has, P₀ = π²·EI_min / (4L²) (the cantilever column):
    /// C = −f_tip·u > P₀, with f_tip the tip's wrench on the rod and u the unit chord from
    /// the base point to the tip. Below P₀ a straight compressed rod cannot buckle, so the
    /// engine assesses stability (and seeks the stable branch) only above it, and only for a
    /// clamped or pinned tip: a guide's verdict is not assessed, and a free tip under
    /// conservative loads is solved by energy descent, which ends at a minimum anyway.
    pub(crate) fn compressed_beyond_euler(&self) -> bool {
        if !matches!(self.desc.tip, LinkTip::Clamp(_) | LinkTip::Pin(_)) {
            return false;
        }
        let Some(s) = self.solution() else {
            return false;
        };
        let (Some(base), tip) = (s.shape.first(), s.tip.translation.vector) else {
            return false;
        };
        let chord = tip - base.coords;
        let Some(u) = chord.try_normalize(f64::MIN_POSITIVE) else {
            return false;
        };
        let rod = &self.desc.rod;
        let ei = rod.bending_stiffness_x().min(rod.bending_stiffness_y());
        let p0 = std::f64::consts::PI.powi(2) * ei / (4.0 * rod.length * rod.length);
        -s.tip_wrench.force.dot(&u) > p0
    }
}

/// How a rod collides (`RodLinkBuilder::contact`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RodContact {
    /// r \[m\], the radius of the tube the colliders see (default: the section's
    /// equivalent radius 2√(I/A), a circle's own).
    pub radius: f64,
    /// The rod's collision groups, tested against each collider's (default: all).
    pub groups: InteractionGroups,
    /// How far from the tube a collider is looked for, as a fraction of the rod's length
    /// (default 0.1): what the rod may move towards it in one step.
    pub reach: f64,
    /// μ_rod ≥ 0, the rod's friction coefficient (default 0), combined with each collider's
    /// by rapier's rule (`CoefficientCombineRule::combine`, the higher rule of the two wins).
    pub friction: f64,
    /// The rod's combine rule (default `Min`: a rod of μ_rod = 0 is frictionless against
    /// colliders of the `Average` or `Min` rule).
    pub friction_combine_rule: CoefficientCombineRule,
}

impl RodContact {
    /// The defaults for a rod of this section.
    pub fn for_section(section: &Section) -> Self {
        let radius = 2.0 * (section.ixx.max(section.iyy) / section.area).sqrt();
        Self {
            radius,
            groups: InteractionGroups::all(),
            reach: 0.1,
            friction: 0.0,
            friction_combine_rule: CoefficientCombineRule::Min,
        }
    }
}

/// One contact of a rod with a collider, in W.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldContact {
    /// The collider touched.
    pub collider: ColliderHandle,
    /// Its body, if it has one (the reaction −`force` goes to it).
    pub body: Option<RigidBodyHandle>,
    /// The contact as the solve found it (point, normal, the force on the rod).
    pub contact: ContactForce,
}

/// The obstacles a colliding link sees at this step, with their colliders in order.
#[derive(Clone, Debug)]
pub(crate) struct Surroundings {
    pub(crate) environment: Environment,
    pub(crate) colliders: Vec<(ColliderHandle, Option<RigidBodyHandle>)>,
}
