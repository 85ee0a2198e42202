//! A rod link between rapier bodies in rapier's builder style:
//! `RodLinkBuilder::clamp(rod, base, tip).segments(40)`, then
//! [`Rods::insert`](super::Rods::insert). Frames are rapier [`Pose`]s in the bodies' local
//! frames; what the builder leaves unset is resolved at insertion from the bodies' poses.

use nalgebra::{Isometry3, Translation3};
use rapier3d::prelude::{PhysicsWorld, Pose, RigidBodyHandle, Vector};

use super::convert::{pose_to_na, vector_to_na};
use super::link::{Attachment, Coupling, LinkTip, RodContact, RodLinkDesc, RodResolution};
use crate::math::Wrench;
use crate::rod::{ElementModel, Rod, SectionShape, StressModel};
use crate::solve::{BaseCondition, LoadFrame};

/// What a builder's tip will be.
#[derive(Clone, Copy, Debug, PartialEq)]
enum TipKind {
    Free { load: Wrench, frame: LoadFrame },
    Clamp,
    Pin,
    Guide { carried: Option<RigidBodyHandle> },
}

/// Builds a [`RodLinkDesc`]. Every option has a documented default; frames not given are
/// resolved by [`Rods::insert`](super::Rods::insert) from the bodies' poses at insertion.
#[derive(Clone, Debug, PartialEq)]
pub struct RodLinkBuilder {
    rod: Rod,
    name: Option<String>,
    base: RigidBodyHandle,
    base_frame: Isometry3<f64>,
    base_hold: BaseCondition,
    tip_body: Option<RigidBodyHandle>,
    tip_frame: Option<Isometry3<f64>>,
    tip: TipKind,
    model: Option<ElementModel>,
    resolution: RodResolution,
    weight: bool,
    coupling: Coupling,
    damping: f64,
    contact: Option<RodContact>,
    stress: Option<StressModel>,
}

impl RodLinkBuilder {
    fn new(
        rod: Rod,
        base: RigidBodyHandle,
        tip_body: Option<RigidBodyHandle>,
        tip: TipKind,
    ) -> Self {
        Self {
            rod,
            name: None,
            base,
            base_frame: Isometry3::identity(),
            base_hold: BaseCondition::Clamp,
            tip_body,
            tip_frame: None,
            tip,
            model: None,
            resolution: RodResolution::Segments(50),
            weight: true,
            coupling: Coupling::Implicit,
            damping: 0.0,
            contact: None,
            stress: None,
        }
    }

    /// The rod's section is this shape (its properties replace the rod's section, so the
    /// stiffness follows, and a colliding rod's tube radius becomes the shape's
    /// [`SectionShape::outer_radius`]) and its stresses are evaluated at the shape's recovery points
    /// ([`RodLink::stress`](super::RodLink::stress)); default: no stresses.
    pub fn section_shape(mut self, shape: SectionShape) -> Self {
        let allowable = self.stress.as_ref().and_then(|s| s.allowable_stress);
        self.rod.section = shape.section();
        // a colliding rod's tube is the shape's outer radius
        if let Some(contact) = &mut self.contact {
            contact.radius = shape.outer_radius();
        }
        self.stress = Some(StressModel::new(shape, allowable));
        self
    }

    /// σ_allow \[Pa\]: the link's utilisation is its largest von Mises stress over it
    /// ([`RodLink::utilisation`](super::RodLink::utilisation)). Without
    /// [`RodLinkBuilder::section_shape`], the rod's section is taken for a circle of its
    /// radius 2√(I/A) when I_xx = I_yy (a solid circle's own), else no stress is evaluated.
    pub fn allowable_stress(mut self, stress: f64) -> Self {
        match &mut self.stress {
            Some(model) => model.allowable_stress = Some(stress),
            None => {
                let s = &self.rod.section;
                if s.ixx == s.iyy {
                    let radius = 2.0 * (s.ixx / s.area).sqrt();
                    self.stress = Some(StressModel::new(
                        SectionShape::Circle { radius },
                        Some(stress),
                    ));
                }
            }
        }
        self
    }

    /// The rod collides with the world's colliders (default: it does not): contact forces
    /// from the colliders near it enter its equilibrium and go back to their bodies
    /// (`docs/contact.md`). [`RodContact::for_section`] gives the defaults.
    pub fn contact(mut self, contact: RodContact) -> Self {
        self.contact = Some(contact);
        self
    }

    /// [`RodLinkBuilder::contact`] with the defaults for the rod's section (`true`), or no
    /// collision (`false`).
    pub fn collides(mut self, on: bool) -> Self {
        self.contact = on.then(|| RodContact::for_section(&self.rod.section));
        self
    }

    /// A rod from `base` whose tip frame is clamped to `tip`.
    pub fn clamp(rod: Rod, base: RigidBodyHandle, tip: RigidBodyHandle) -> Self {
        Self::new(rod, base, Some(tip), TipKind::Clamp)
    }

    /// A rod from `base` whose tip point is pinned to `tip` (free to rotate).
    pub fn pin(rod: Rod, base: RigidBodyHandle, tip: RigidBodyHandle) -> Self {
        Self::new(rod, base, Some(tip), TipKind::Pin)
    }

    /// A rod from `base` that slides without friction through a guide on `guide`, along the
    /// guide frame's z axis; `rod.length` is its total length L₀ (the effective length, base
    /// to guide, is guessed at insertion from the distance between them).
    pub fn guide(rod: Rod, base: RigidBodyHandle, guide: RigidBodyHandle) -> Self {
        Self::new(rod, base, Some(guide), TipKind::Guide { carried: None })
    }

    /// A rod from `base` with a free end, unloaded until [`RodLinkBuilder::load`].
    pub fn free(rod: Rod, base: RigidBodyHandle) -> Self {
        Self::new(
            rod,
            base,
            None,
            TipKind::Free {
                load: Wrench::default(),
                frame: LoadFrame::World,
            },
        )
    }

    /// What holds the rod's base on the base body (see [`RodLinkDesc::base_hold`]). Default
    /// [`BaseCondition::Clamp`].
    pub fn base_hold(mut self, hold: BaseCondition) -> Self {
        self.base_hold = hold;
        self
    }

    /// The rod's base is a ball joint on the base body at the base frame's origin
    /// ([`BaseCondition::Pin`]): with [`RodLinkBuilder::pin`] the rod hangs between two
    /// bodies by ball joints.
    pub fn pinned_base(self) -> Self {
        self.base_hold(BaseCondition::Pin)
    }

    /// The link's name. Default: `rod` and the link's number in [`Rods`](super::Rods).
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The rod's base frame in the base body's local frame (the rod runs along its +z from
    /// its origin). Default: the body's own frame.
    pub fn base_frame(mut self, body_from_base: Pose) -> Self {
        self.base_frame = pose_to_na(&body_from_base);
        self
    }

    /// The tip frame (clamp), tip point (pin: its origin) or guide frame in the tip body's
    /// local frame. Default: where the straight rod ends at insertion (a clamp or pin
    /// unloaded at insertion; a guide at the rod's straight end, pointing along it).
    pub fn tip_frame(mut self, body_from_tip: Pose) -> Self {
        self.tip_frame = Some(pose_to_na(&body_from_tip));
        self
    }

    /// n, the number of elements. Default 50.
    pub fn segments(mut self, n: usize) -> Self {
        self.resolution = RodResolution::Segments(n);
        self
    }

    /// n chosen once, at insertion, for this centreline tolerance (a fraction of the
    /// length), instead of [`RodLinkBuilder::segments`].
    pub fn tolerance(mut self, fraction_of_length: f64) -> Self {
        self.resolution = RodResolution::Tolerance(fraction_of_length);
        self
    }

    /// The element model. Default: the least the tip needs, spatial (`thin`, or
    /// `thin-extensible` when the tip position is held), by [`ElementModel::least`]: the
    /// engine cannot know that a mechanism keeps the rod in a plane, so give `planar` (or
    /// `planar-extensible`) yourself when it does.
    pub fn model(mut self, model: ElementModel) -> Self {
        self.model = Some(model);
        self
    }

    /// Whether the rod carries its own weight (the world's gravity, `rod.material.density`),
    /// and with it its inertia, lumped into its end bodies ([`Rods::lump_mass`](super::Rods::lump_mass)).
    /// Default true.
    pub fn weight(mut self, on: bool) -> Self {
        self.weight = on;
        self
    }

    /// The rod's structural damping: a Kelvin–Voigt retardation time τ \[s\] (damping
    /// matrix τ·K on the rod's tangent stiffness K; a mode of angular frequency ω gets the
    /// damping ratio ωτ/2). Default 0: no dissipation. Negative or non-finite values are
    /// taken as 0.
    pub fn damping(mut self, retardation_time: f64) -> Self {
        self.damping = if retardation_time.is_finite() {
            retardation_time.max(0.0)
        } else {
            0.0
        };
        self
    }

    /// How the rod's wrench reaches the bodies. Default [`Coupling::Implicit`].
    pub fn coupling(mut self, coupling: Coupling) -> Self {
        self.coupling = coupling;
        self
    }

    /// The load on a free end: a force (N) and a moment about the tip point (N·m), with
    /// components fixed in `frame` (W: a dead load; the tip frame: a follower load).
    /// Default none. Ignored for a held tip.
    pub fn load(mut self, force: Vector, moment: Vector, frame: LoadFrame) -> Self {
        if let TipKind::Free { .. } = self.tip {
            self.tip = TipKind::Free {
                load: Wrench::new(vector_to_na(moment), vector_to_na(force)),
                frame,
            };
        }
        self
    }

    /// A body carried at a guided rod's free end beyond the guide (set kinematically to the
    /// end's pose every step). Default none. Ignored for other tips.
    pub fn carried(mut self, body: RigidBodyHandle) -> Self {
        if let TipKind::Guide { .. } = self.tip {
            self.tip = TipKind::Guide {
                carried: Some(body),
            };
        }
        self
    }

    /// The plain description, with every default resolved from the bodies' poses in `world`
    /// (a missing body leaves its frame at the identity; [`Rods::insert`](super::Rods::insert)
    /// then reports it). `number` names an unnamed link.
    pub(crate) fn describe(self, world: &PhysicsWorld, number: usize) -> RodLinkDesc {
        let pose = |h: RigidBodyHandle| {
            world
                .bodies
                .get(h)
                .map_or_else(Isometry3::identity, |b| pose_to_na(b.position()))
        };
        let straight_end =
            pose(self.base) * self.base_frame * Translation3::new(0.0, 0.0, self.rod.length);
        let tip_frame = |body: RigidBodyHandle| {
            self.tip_frame
                .unwrap_or_else(|| pose(body).inverse() * straight_end)
        };
        let attachment = |body: RigidBodyHandle| Attachment {
            body,
            body_from_frame: tip_frame(body),
        };
        let tip = match (self.tip, self.tip_body) {
            (TipKind::Clamp, Some(b)) => LinkTip::Clamp(attachment(b)),
            (TipKind::Pin, Some(b)) => LinkTip::Pin(attachment(b)),
            (TipKind::Guide { carried }, Some(b)) => LinkTip::Guide {
                guide: attachment(b),
                total_length: self.rod.length,
                carried,
            },
            (TipKind::Free { load, frame }, _) => LinkTip::Free { load, frame },
            // a held tip always has its body (the constructors set it)
            (_, None) => LinkTip::Free {
                load: Wrench::default(),
                frame: LoadFrame::World,
            },
        };
        RodLinkDesc {
            name: self.name.unwrap_or_else(|| format!("rod{number}")),
            rod: self.rod,
            model: self.model,
            resolution: self.resolution,
            weight: self.weight,
            base_hold: self.base_hold,
            base: Attachment {
                body: self.base,
                body_from_frame: self.base_frame,
            },
            tip,
            coupling: self.coupling,
            damping: self.damping,
            contact: self.contact,
            stress: self.stress,
        }
    }
}

/// What [`Rods::insert`](super::Rods::insert) takes: a [`RodLinkBuilder`], or a plain
/// [`RodLinkDesc`] with every frame given.
pub trait IntoRodLink {
    /// The description, resolved against the world's poses (`number` names an unnamed link).
    fn into_desc(self, world: &PhysicsWorld, number: usize) -> RodLinkDesc;
}

impl IntoRodLink for RodLinkDesc {
    fn into_desc(self, _: &PhysicsWorld, _: usize) -> RodLinkDesc {
        self
    }
}

impl IntoRodLink for RodLinkBuilder {
    fn into_desc(self, world: &PhysicsWorld, number: usize) -> RodLinkDesc {
        self.describe(world, number)
    }
}
