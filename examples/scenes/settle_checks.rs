//! The accuracy of a settled scene, for any scene (part of `settle`): its motors against
//! statics, the bodies that rods alone hold against their weight, and a body on a single
//! clamped rod against an independent shooting of that rod.

use nalgebra::{DVector, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rapier::{is_rod_spring, LinkTip, RodLink, Rods};
use rodchain::urdf::UrdfScene;
use rodchain_reference::kirchhoff;

#[allow(
    clippy::duplicate_mod,
    reason = "tests/engine loads the shooting for its spatial scenes too"
)]
#[path = "shooting.rs"]
mod shooting;

#[allow(
    clippy::duplicate_mod,
    reason = "the examples load the shipped scenes' helpers too"
)]
#[path = "shipped.rs"]
mod shipped;

use shooting::{newton, ShotRod, FINE_STEPS};

/// Motors against statics: the largest |motor − `static_joint_effort`| over the largest
/// static effort, or, where every static effort is zero (a spinner's vertical axis), that
/// largest difference itself \[N·m or N\] (`relative` false).
#[derive(Clone, Copy, Debug)]
pub struct MotorError {
    /// The error.
    pub error: f64,
    /// Whether `error` is relative to the largest static effort.
    pub relative: bool,
}

/// The motors' error against statics after a last world step of `step_dt` (the step's
/// `substep_dt`); `None` where statics determines no motor's effort (no motors, or each in
/// a loop of joints).
pub fn motor_error(
    world: &PhysicsWorld,
    rods: &Rods,
    scene: &UrdfScene,
    step_dt: f64,
) -> Option<MotorError> {
    let pairs = shipped::motor_pairs(world, rods, scene, step_dt);
    if pairs.is_empty() {
        return None;
    }
    let scale = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let worst = pairs
        .iter()
        .map(|(m, s)| (m - s).abs())
        .fold(
            0.0,
            |a: f64, e| if e.is_nan() { f64::NAN } else { a.max(e) },
        );
    // a static effort below 1e-9 N·m is zero to rounding: no scale to divide by
    Some(if scale > 1e-9 {
        MotorError {
            error: worst / scale,
            relative: true,
        }
    } else {
        MotorError {
            error: worst,
            relative: false,
        }
    })
}

/// The dynamic bodies that rods alone hold (no joint but the rods' own springs), each with
/// the rods that end on it.
fn hanging<'a>(world: &PhysicsWorld, rods: &'a Rods) -> Vec<(RigidBodyHandle, Vec<&'a RodLink>)> {
    let mut bodies: Vec<(RigidBodyHandle, Vec<&RodLink>)> = Vec::new();
    for (_, link) in rods.iter() {
        for b in [Some(link.desc.base.body), link.desc.tip.body()]
            .into_iter()
            .flatten()
        {
            let free = world.bodies.get(b).is_some_and(|r| r.is_dynamic())
                && world
                    .impulse_joints
                    .attached_joints(b)
                    .all(|(_, _, _, j)| is_rod_spring(j));
            match bodies.iter_mut().find(|(h, _)| *h == b) {
                Some((_, links)) => links.push(link),
                None if free => bodies.push((b, vec![link])),
                None => {}
            }
        }
    }
    bodies
}

/// For every body that rods alone hold: |Σ the rods' reactions on it + its own weight| /
/// its weight (force only; its own weight g·m without the rods' lumped mass, whose weight
/// the rods carry), the largest over such bodies; `None` where there is none.
pub fn hanging_force_error(world: &PhysicsWorld, rods: &Rods) -> Option<f64> {
    let g = vector_to_na(world.gravity);
    hanging(world, rods)
        .into_iter()
        .map(|(b, links)| {
            let weight = g * rods.own_mass(world, b).map_or(f64::NAN, |m| m.0);
            let mut total = weight;
            for l in links {
                if l.desc.base.body == b {
                    total += l
                        .base_reaction()
                        .map_or(Vector3::repeat(f64::NAN), |r| r.force);
                }
                if l.desc.tip.body() == Some(b) {
                    total += l
                        .tip_reaction()
                        .map_or(Vector3::repeat(f64::NAN), |r| r.force);
                }
            }
            total.norm() / weight.norm()
        })
        .reduce(|a, e| if e.is_nan() { e } else { a.max(e) })
}

/// For every body that one rod alone holds by a clamp of its tip (a payload on a
/// cantilever): the distance \[m\] between the rod's tip and the tip of the same rod (a
/// Reissner rod, its weight if it carries it) solved by shooting from its base pose in the
/// world now, under the body's own weight at its centre of mass; the largest over such
/// bodies, `None` where there is none (NaN where the shooting does not converge).
///
/// The shooting's unknowns are the base's internal moment m(0); the internal force there is
/// all that hangs beyond it, n(0) = g(m + ρAL) (ρAL only for a rod carrying its weight), and
/// the tip condition is the body's weight moved to the tip: m(L) = (c − p(L)) × m g, c the
/// centre of mass, at the offset from the tip frame that the scene has now.
pub fn shot_tip_error(world: &PhysicsWorld, rods: &Rods) -> Option<f64> {
    hanging(world, rods)
        .into_iter()
        .filter(|(_, links)| links.len() == 1)
        .filter_map(|(b, links)| {
            let link = links[0];
            let single = matches!(link.desc.tip, LinkTip::Clamp(a) if a.body == b)
                && link.desc.contact.is_none();
            single.then(|| shot_error(world, rods, link, b).unwrap_or(f64::NAN))
        })
        .reduce(|a, e| if e.is_nan() { e } else { a.max(e) })
}

/// [`shot_tip_error`] for one body and its rod.
fn shot_error(
    world: &PhysicsWorld,
    rods: &Rods,
    link: &RodLink,
    body: RigidBodyHandle,
) -> Option<f64> {
    let rod = &link.desc.rod;
    let solution = link.solution()?;
    let base = pose_to_na(world.bodies.get(link.desc.base.body)?.position())
        * link.desc.base.body_from_frame;
    let g = vector_to_na(world.gravity);
    let (mass, com) = rods.own_mass(world, body)?;
    let weight = g * mass;
    // the centre of mass in the rod's tip frame, as the body holds it (its attachment
    // frame): where rapier's joints leave a condensed rider off its rod's tip (a fixed
    // joint's tolerance, `docs/coupling.md`) is not the rod's load
    let LinkTip::Clamp(a) = &link.desc.tip else {
        return None;
    };
    let local = pose_to_na(world.bodies.get(body)?.position()).inverse() * com;
    let offset = a.body_from_frame.inverse() * local;
    let per_length = if link.desc.weight {
        g * rod.mass_per_length()
    } else {
        Vector3::zeros()
    };
    let shot = ShotRod {
        rod: kirchhoff::Rod::new(
            rod.length,
            rod.bending_stiffness_x(),
            rod.bending_stiffness_y(),
            rod.torsional_stiffness(),
        )
        .ok()?
        .with_strains(
            rod.axial_stiffness(),
            rod.shear_stiffness(),
            rod.shear_stiffness(),
        )
        .ok()?,
        world_from_base: base,
        weight_per_length: per_length,
    };
    let n0 = weight + per_length * rod.length;
    let (_, ms) = shot.scales();
    let tip_moment = |tip: &shooting::ShotTip| {
        let lever = tip.pose.rotation * offset.coords;
        tip.moment - lever.cross(&weight)
    };
    let residual = |x: &DVector<f64>, fine: bool| {
        let m0 = Vector3::new(x[0], x[1], x[2]) * ms;
        let tip = shot.tip(&n0, &m0, if fine { FINE_STEPS } else { 128 }, fine);
        DVector::from_column_slice((tip_moment(&tip) / ms).as_slice())
    };
    let guess = -solution.base_wrench.moment / ms;
    let (x, _) = newton(
        DVector::from_column_slice(guess.as_slice()),
        residual,
        1e-11,
    )
    .ok()?;
    let m0 = Vector3::new(x[0], x[1], x[2]) * ms;
    let shot_tip = shot.tip(&n0, &m0, FINE_STEPS, true).pose.translation.vector;
    Some((shot_tip - solution.tip.translation.vector).norm())
}
