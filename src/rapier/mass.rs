//! The rod's own mass in the world, and whether treating the rod as quasi-static is valid
//! (`docs/coupling.md`, "The rod's own mass").
//!
//! **Lumping.** A rod that carries its weight (`RodLinkDesc::weight`, ρ > 0) carries its
//! inertia too: its mass goes into the bodies that hold its ends as rapier *additional mass
//! properties*, added to whatever the body already had (a URDF `<inertial>`), while the
//! rod's quasi-static solve keeps its weight:
//!
//! - a held tip (clamp): each end body carries the half of the straight rod next to it, as
//!   the rigid half rod it is: mass μL/2 (μ = ρA) at the half's centre, L/4 along the rod
//!   from the attachment, with the half rod's inertia about that centre,
//!   I = diag(μℓ³/12 + ρI_xx ℓ, μℓ³/12 + ρI_yy ℓ, ρ(I_xx + I_yy) ℓ), ℓ = L/2, in the rod's
//!   axes (a slender prism; the section's own terms are those of its slices). The two halves
//!   are the straight rod, so their sum has exactly its mass, centre of mass and inertia
//!   tensor: the lumping is exact for rigid motions of the straight rod, and each end body
//!   turning about its attachment drags μL/2·(L/4)² + μℓ³/12 = μL³/24, the half rod's
//!   inertia about its end;
//! - a pinned tip: the tip body's rotation does not turn the rod, so its half is a point mass
//!   μL/2 at the pin, and the base keeps the half rod above;
//! - a free tip: the whole rod on the base body, at the straight rod's centre of mass (L/2
//!   along the base frame's z) with the whole rod's inertia (ℓ = L);
//! - a guide: not lumped (the rod slides through it, so no body carries a fixed part of it);
//!   its weight stays in the solve alone.
//!
//! **The weight, once.** rapier's gravity acts on the lumped mass too, and the rod's solve
//! already puts the rod's weight on its ends through their reactions. So each update adds to
//! every body that carries a lump the force −g·s·m_lump (s the body's gravity scale) at the
//! lump's centre of mass: gravity on a composite body is the sum of gravity on its parts at
//! their centres of mass, so this cancels rapier's weight of the lump exactly, force and
//! moment, and the body feels its own weight, the rod's reactions (which carry the rod's
//! weight, distributed as the rod's statics distributes it) and the lump's inertia.
//!
//! **Quasi-static check.** [`QuasiStatic`]: the ends' motion rate against the rod's first
//! natural frequency with its ends held ([`RodLink::first_natural_frequency`]).

use std::collections::HashMap;

use nalgebra::{Matrix3, Point3, Vector3};
use rapier3d::prelude::{
    MassProperties, PhysicsWorld, RigidBody, RigidBodyAdditionalMassProps, RigidBodyHandle,
};

use super::convert::{na_to_vector, pose_to_na, vector_to_na};
use super::link::{LinkTip, RodLink, RodLinkDesc};
use super::substeps::velocity_at;
use crate::rod::Rod;

/// Part of a rod's mass carried by one body: its mass \[kg\], centre of mass in the body's
/// local frame \[m\] and inertia about that centre in the body's axes \[kg·m²\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lump {
    pub(crate) body: RigidBodyHandle,
    pub(crate) mass: f64,
    pub(crate) com: Vector3<f64>,
    pub(crate) inertia: Matrix3<f64>,
}

/// The mass and the inertia about its centre, in the rod's axes, of a straight piece of
/// length ℓ of the rod: μℓ and diag(μℓ³/12 + ρI_xx ℓ, μℓ³/12 + ρI_yy ℓ, ρ(I_xx + I_yy) ℓ).
fn piece(rod: &Rod, length: f64) -> (f64, Matrix3<f64>) {
    let rho = rod.material.density;
    let mass = rho * rod.section.area * length;
    let slender = mass * length * length / 12.0;
    let s = &rod.section;
    let inertia = Matrix3::from_diagonal(&Vector3::new(
        slender + rho * s.ixx * length,
        slender + rho * s.iyy * length,
        rho * (s.ixx + s.iyy) * length,
    ));
    (mass, inertia)
}

/// The lumps of a link (none without weight, density, or for a guide): see the module.
pub(crate) fn lumps(desc: &RodLinkDesc) -> Vec<Lump> {
    let rod = &desc.rod;
    let positive = |x: f64| x > 0.0; // false for NaN too
    if !desc.weight || !positive(rod.material.density) || !positive(rod.length) {
        return Vec::new();
    }
    let l = rod.length;
    // a piece centred at `z` along the z axis of the frame `body_from_frame`
    let placed = |body, frame: &nalgebra::Isometry3<f64>, z: f64, length: f64| {
        let (mass, inertia) = piece(rod, length);
        let r = frame.rotation.to_rotation_matrix();
        Lump {
            body,
            mass,
            com: (frame * Point3::new(0.0, 0.0, z)).coords,
            inertia: r.matrix() * inertia * r.matrix().transpose(),
        }
    };
    let base = &desc.base;
    match &desc.tip {
        LinkTip::Free { .. } => vec![placed(base.body, &base.body_from_frame, l / 2.0, l)],
        // the rod arrives at the tip frame along its +z: the tip's half lies at −z
        LinkTip::Clamp(a) => vec![
            placed(base.body, &base.body_from_frame, l / 4.0, l / 2.0),
            placed(a.body, &a.body_from_frame, -l / 4.0, l / 2.0),
        ],
        LinkTip::Pin(a) => {
            let (mass, _) = piece(rod, l / 2.0);
            vec![
                placed(base.body, &base.body_from_frame, l / 4.0, l / 2.0),
                Lump {
                    body: a.body,
                    mass,
                    com: a.body_from_frame.translation.vector,
                    inertia: Matrix3::zeros(),
                },
            ]
        }
        LinkTip::Guide { .. } => Vec::new(),
    }
}

/// The lumps as rapier mass properties (f32), summed.
pub(crate) fn mass_properties<'a>(lumps: impl Iterator<Item = &'a Lump>) -> MassProperties {
    lumps
        .map(|p| {
            let m = &p.inertia;
            let inertia = rapier3d::math::Matrix::from_cols_array(&[
                m[(0, 0)] as f32,
                m[(1, 0)] as f32,
                m[(2, 0)] as f32,
                m[(0, 1)] as f32,
                m[(1, 1)] as f32,
                m[(2, 1)] as f32,
                m[(0, 2)] as f32,
                m[(1, 2)] as f32,
                m[(2, 2)] as f32,
            ]);
            MassProperties::with_inertia_matrix(na_to_vector(&p.com), p.mass as f32, inertia)
        })
        .sum()
}

/// The additional mass properties a body had before any rod lumped mass into it.
/// For each body rods lumped into: its own additional mass properties as it had them (given
/// back when the last lump goes), and what they amount to as mass properties.
pub(crate) type Origins =
    HashMap<RigidBodyHandle, (Option<RigidBodyAdditionalMassProps>, MassProperties)>;

/// What a body's own additional mass properties amount to (its URDF `<inertial>`): rapier's
/// `Mass(m)` variant is the body's total minus its colliders' contribution.
fn own_additional(
    world: &PhysicsWorld,
    b: &RigidBody,
    own: Option<RigidBodyAdditionalMassProps>,
) -> MassProperties {
    match own {
        None => MassProperties::default(),
        Some(RigidBodyAdditionalMassProps::MassProps(p)) => p,
        Some(RigidBodyAdditionalMassProps::Mass(_)) => {
            let colliders: MassProperties = b
                .colliders()
                .iter()
                .filter_map(|h| world.colliders.get(*h))
                .map(|c| c.mass_properties())
                .sum();
            b.mass_properties().local_mprops - colliders
        }
    }
}

/// Sets the additional mass properties of `bodies` to their own plus every link's lumps on
/// them, and recomputes their mass properties at once (so that the first update sees them).
/// A body no lump is left on gets its own back.
pub(crate) fn refresh<'a>(
    world: &mut PhysicsWorld,
    links: impl Iterator<Item = &'a RodLink>,
    origins: &mut Origins,
    bodies: &[RigidBodyHandle],
) {
    let all: Vec<Lump> = links.flat_map(|l| l.lumps.iter().copied()).collect();
    for &h in bodies {
        let Some(b) = world.bodies.get(h) else {
            origins.remove(&h);
            continue;
        };
        if !b.is_dynamic() {
            continue;
        }
        // read once, before any lump is in the body's mass properties
        let (own, own_props) = *origins.entry(h).or_insert_with(|| {
            let own = b
                .mass_properties()
                .additional_local_mprops
                .as_deref()
                .copied();
            (own, own_additional(world, b, own))
        });
        let on_body: Vec<Lump> = all.iter().copied().filter(|p| p.body == h).collect();
        let total = own_props + mass_properties(on_body.iter());
        let colliders = &world.colliders;
        let Some(b) = world.bodies.get_mut(h) else {
            continue;
        };
        match (on_body.is_empty(), own) {
            (true, Some(own)) => {
                match own {
                    RigidBodyAdditionalMassProps::MassProps(p) => {
                        b.set_additional_mass_properties(p, true);
                    }
                    RigidBodyAdditionalMassProps::Mass(m) => b.set_additional_mass(m, true),
                }
                origins.remove(&h);
            }
            (true, None) => {
                b.set_additional_mass_properties(MassProperties::default(), true);
                origins.remove(&h);
            }
            (false, _) => b.set_additional_mass_properties(total, true),
        }
        b.recompute_mass_properties_from_colliders(colliders);
    }
}

/// Adds −g·s·m at each lump's centre of mass to its body (s the body's gravity scale): it
/// cancels rapier's gravity on the lumped mass, whose weight the rod's solve already puts on
/// the ends. Called in the apply stage of every update, after the user forces were reset.
pub(crate) fn cancel_weight(world: &mut PhysicsWorld, link: &RodLink) {
    let g = vector_to_na(world.gravity);
    for p in &link.lumps {
        // `get_mut` marks a body modified, and the first mark after a step allocates: only
        // a dynamic body feels user forces
        if !world.bodies.get(p.body).is_some_and(|b| b.is_dynamic()) {
            continue;
        }
        let Some(b) = world.bodies.get_mut(p.body) else {
            continue;
        };
        let point = pose_to_na(b.position()) * Point3::from(p.com);
        let force = -g * p.mass * f64::from(b.gravity_scale());
        b.add_force_at_point(na_to_vector(&force), na_to_vector(&point.coords), true);
    }
}

/// Whether the rod's quasi-static treatment holds at the last update: the motion rate of its
/// ends against its first natural frequency.
///
/// rate = |ω_rel| + |v_rel|/L \[1/s\]: ω_rel, v_rel the tip body's angular velocity and its
/// velocity at the tip point relative to the base body's there (for a pinned tip, whose
/// rotation does not load the rod, |v_rel|/L alone; for a free tip, the base body's angular
/// speed, and in the acceleration its velocity at the base point too); acceleration = |Δω_rel| /dt + |Δv_rel|/(L dt) \[1/s²\] over the last update's
/// time step. The rod's own inertia, which the solve leaves out, matters when either is not
/// small against ω₁, the rod's first natural angular frequency with its ends held: a
/// spring–mass of frequency ω₁ driven at a rate Ω lags it by Ω/ω₁, and driven by an
/// acceleration a deflects by a/ω₁², so [`QuasiStatic::ratio`] =
/// max(rate/ω₁, acceleration/ω₁²). A rod rotating with its ends as one rigid body has no
/// relative motion and reads 0: its own centrifugal load is what lumping misses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuasiStatic {
    /// ω₁ \[rad/s\] ([`RodLink::first_natural_frequency`]; ∞ for a massless rod).
    pub first_frequency: f64,
    /// The ends' relative motion rate \[1/s\] (above).
    pub rate: f64,
    /// The ends' relative acceleration rate \[1/s²\] (above).
    pub acceleration: f64,
}

impl QuasiStatic {
    /// max(rate/ω₁, acceleration/ω₁²): well below 1 where the quasi-static rod is a good
    /// model of the real one; 0 for a massless rod.
    pub fn ratio(&self) -> f64 {
        let w = self.first_frequency;
        if !w.is_finite() {
            return 0.0;
        }
        (self.rate / w).max(self.acceleration / (w * w))
    }
}

/// β₁L, the first root of the Euler–Bernoulli frequency equation of a beam clamped at its
/// base, for each tip (w'''' = β⁴w, β⁴ = ρAω²/EI; Timoshenko, *Vibration problems in
/// engineering*, §5.3; Blevins, *Formulas for natural frequency and mode shape*, table 8-1):
/// free tip, 1 + cos βL cosh βL = 0 → 1.8751; clamped, cos βL cosh βL = 1 → 4.7300; pinned,
/// tan βL = tanh βL → 3.9266.
pub(crate) const BETA_L_FREE: f64 = 1.875_104_068_711_961;
/// See [`BETA_L_FREE`].
pub(crate) const BETA_L_CLAMPED: f64 = 4.730_040_744_862_704;
/// See [`BETA_L_FREE`].
pub(crate) const BETA_L_PINNED: f64 = 3.926_602_312_047_919;

impl RodLink {
    /// ω₁ \[rad/s\], the rod's first bending natural frequency with its ends held where they
    /// are: ω₁ = (β₁L)² √(EI_min/(ρA L⁴)), β₁L = 1.8751 for a free tip (the cantilever),
    /// 4.7300 for a clamped tip or a guide (clamped–clamped in bending, over the effective
    /// length), 3.9266 for a pinned tip (clamped–pinned). ∞ for a massless rod (ρ = 0).
    pub fn first_natural_frequency(&self) -> f64 {
        let rod = &self.desc.rod;
        let beta_l = match self.desc.tip {
            LinkTip::Free { .. } => BETA_L_FREE,
            LinkTip::Clamp(_) | LinkTip::Guide { .. } => BETA_L_CLAMPED,
            LinkTip::Pin(_) => BETA_L_PINNED,
        };
        let length = self.effective_length().unwrap_or(rod.length);
        let ei = rod.bending_stiffness_x().min(rod.bending_stiffness_y());
        let mu = rod.material.density * rod.section.area;
        if mu.is_nan() || mu <= 0.0 {
            return f64::INFINITY;
        }
        beta_l * beta_l * (ei / (mu * length.powi(4))).sqrt()
    }
}

/// Updates the link's [`QuasiStatic`] from the bodies' velocities now; `dt` the time step
/// since the last update.
pub(crate) fn observe(world: &PhysicsWorld, link: &mut RodLink, dt: f64) {
    let Some(base) = world.bodies.get(link.desc.base.body) else {
        return;
    };
    let rel = match &link.desc.tip {
        LinkTip::Free { .. } => {
            let p = (pose_to_na(base.position()) * link.desc.base.body_from_frame)
                .translation
                .vector;
            Some(velocity_at(base, &p))
        }
        LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } => {
            world.bodies.get(a.body).map(|tip| {
                let p = (pose_to_na(tip.position()) * a.body_from_frame)
                    .translation
                    .vector;
                let (vt, wt) = velocity_at(tip, &p);
                let (vb, wb) = velocity_at(base, &p);
                let w = if matches!(link.desc.tip, LinkTip::Pin(_)) {
                    Vector3::zeros()
                } else {
                    wt - wb
                };
                (vt - vb, w)
            })
        }
    };
    let Some((v, w)) = rel else { return };
    let length = link.effective_length().unwrap_or(link.desc.rod.length);
    let acceleration = match link.last_velocity {
        Some((v0, w0)) if dt > 0.0 => ((w - w0).norm() + (v - v0).norm() / length) / dt,
        _ => 0.0,
    };
    link.last_velocity = Some((v, w));
    // a free tip's base moving at a steady velocity does not load the rod: only its turning
    let free = matches!(link.desc.tip, LinkTip::Free { .. });
    link.quasi_static = QuasiStatic {
        first_frequency: link.first_natural_frequency(),
        rate: w.norm() + if free { 0.0 } else { v.norm() / length },
        acceleration,
    };
}

impl super::Rods {
    /// A body's own mass \[kg\] and centre of mass (W) \[m\], without what rods lumped into it
    /// (rapier's `RigidBody::mass` and `center_of_mass` include the lumps, whose weight the
    /// rods cancel: the body's weight is its own, `g·mass` at this point). `None` for a body
    /// not in the world.
    pub fn own_mass(
        &self,
        world: &PhysicsWorld,
        body: RigidBodyHandle,
    ) -> Option<(f64, Point3<f64>)> {
        let b = world.bodies.get(body)?;
        let pose = pose_to_na(b.position());
        let (mut mass, mut moment) = (
            f64::from(b.mass()),
            vector_to_na(b.center_of_mass()) * f64::from(b.mass()),
        );
        for p in self
            .links
            .values()
            .flat_map(|l| l.lumps.iter())
            .filter(|p| p.body == body)
        {
            mass -= p.mass;
            moment -= (pose * Point3::from(p.com)).coords * p.mass;
        }
        let com = if mass > 0.0 {
            Point3::from(moment / mass)
        } else {
            Point3::from(vector_to_na(b.center_of_mass()))
        };
        Some((mass.max(0.0), com))
    }
}
