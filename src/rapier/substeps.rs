//! Subdividing a world step when the rods' boundaries move too far in it.
//!
//! The coupling linearises each rod about its state at the start of a step (see `spring`).
//! When the bodies holding a rod move far relative to each other within one step (a motor
//! whipping an arm: tens of centimetres per step at 60 Hz), that linearisation no longer
//! describes the rod over the step, and the next solve starts from a configuration far from
//! its warm state. [`Rods::step`](super::Rods::step) then splits the step into m equal
//! substeps, each a rod update and a rapier step of dt/m, with
//! m = ⌈δ / `max_step_motion`⌉ (at most `max_substeps`), δ the largest relative motion of
//! any rod's two ends per step: from the bodies' velocities, δ = dt·(|v_rel|/L + |ω_rel|)
//! (v_rel the tip body's velocity at the tip point relative to the base body's there), and
//! not less than what it was in the last step.
//!
//! It also raises rapier's Gauss–Seidel sweeps per substep where a rod's springs join two
//! bodies that joints hold ([`sweeps_needed`]).

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBody, RigidBodyHandle};

use super::convert::{pose_to_na, vector_to_na};
use super::link::{LinkTip, RodLink};

/// A body's velocity at the world point `p` and its angular velocity, f64.
pub(crate) fn velocity_at(b: &RigidBody, p: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let w = vector_to_na(b.angvel());
    let v = vector_to_na(b.linvel()) + w.cross(&(p - vector_to_na(b.center_of_mass())));
    (v, w)
}

/// base_from_tip of a link at the world's poses (the tip body's frame, or the base's own
/// frame for a free end).
pub(crate) fn relative_pose(world: &PhysicsWorld, link: &RodLink) -> Option<Isometry3<f64>> {
    let frame = |h: RigidBodyHandle, f: &Isometry3<f64>| {
        world.bodies.get(h).map(|b| pose_to_na(b.position()) * f)
    };
    let base = frame(link.desc.base.body, &link.desc.base.body_from_frame)?;
    let tip = match &link.desc.tip {
        LinkTip::Free { .. } => base,
        LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } => {
            frame(a.body, &a.body_from_frame)?
        }
    };
    Some(base.inverse() * tip)
}

/// The relative motion δ (over the rod length, plus radians) between two relative poses.
pub(crate) fn motion(a: &Isometry3<f64>, b: &Isometry3<f64>, length: f64) -> f64 {
    let d = a.inverse() * b;
    d.translation.vector.norm() / length + d.rotation.angle()
}

/// δ of one link for a step of `dt`: predicted from the velocities, and at least the last
/// (sub)step's, scaled to `dt` (its relative pose and time step at the last update are
/// `link.last_relative`).
pub(crate) fn link_motion(world: &PhysicsWorld, link: &RodLink, dt: f64) -> f64 {
    let length = link.desc.rod.length;
    let Some(base) = world.bodies.get(link.desc.base.body) else {
        return 0.0;
    };
    let predicted = match &link.desc.tip {
        // a free end's loads and weight are fixed in the world: turning the base turns them
        LinkTip::Free { .. } => vector_to_na(base.angvel()).norm() * dt,
        LinkTip::Clamp(a) | LinkTip::Pin(a) | LinkTip::Guide { guide: a, .. } => {
            match world.bodies.get(a.body) {
                Some(tip) => {
                    let p = (pose_to_na(tip.position())
                        * Point3::from(a.body_from_frame.translation.vector))
                    .coords;
                    let (vt, wt) = velocity_at(tip, &p);
                    let (vb, wb) = velocity_at(base, &p);
                    dt * ((vt - vb).norm() / length + (wt - wb).norm())
                }
                None => 0.0,
            }
        }
    };
    let last = match (&link.last_relative, relative_pose(world, link)) {
        (Some((before, last_dt)), Some(now)) if *last_dt > 0.0 => {
            motion(before, &now, length) * dt / last_dt
        }
        _ => 0.0,
    };
    predicted.max(last)
}

/// The substeps a world step needs for these links: for their motion (δ over
/// `max_step_motion`), and for their springs between held bodies, so that a = k·w·h² of
/// the stiffest is at most 1 in rapier's substeps h (see [`sweeps_needed`]).
pub(crate) fn substeps_needed<'a>(
    world: &PhysicsWorld,
    links: impl Iterator<Item = &'a RodLink>,
    max_step_motion: f64,
    max_substeps: usize,
    held_sweeps: usize,
) -> usize {
    let dt = f64::from(world.integration_parameters.dt);
    let h = if held_sweeps > 0 {
        dt / world.integration_parameters.num_solver_iterations.max(1) as f64
    } else {
        0.0
    };
    // a condensed rider moves rigidly with its holder in rapier (`rider`): its rod's ends
    // move relative to each other only by the change of its deflection
    let (delta, a) = links
        .filter(|l| l.rider.is_none())
        .map(|l| (link_motion(world, l, dt), l.held_spring_rate * h * h))
        .fold((0.0, 0.0), |(d, a), (dl, al)| {
            (f64::max(d, dl), f64::max(a, al))
        });
    let stiff = if a.is_finite() { a.sqrt().ceil() } else { 1.0 };
    if !(delta.is_finite() && max_step_motion > 0.0) {
        return max_substeps.max(1);
    }
    ((delta / max_step_motion).ceil().max(stiff) as usize).clamp(1, max_substeps.max(1))
}

/// a = k·w·h² at or below which the world's own sweeps converge (measured: 5e-5 of the
/// load left in the springs at 8 sweeps and a = 0.23).
const LOOSE: f64 = 0.25;

/// Gauss–Seidel sweeps per rapier substep of length `h` for these links: the world's
/// `base`, raised to `held` where a link's springs join two bodies that joints hold and
/// a = k·w·h² of its stiffest spring row (k its stiffness, w the inverse mass the row sees)
/// is above 0.25. There rapier's projected Gauss–Seidel iteration, restarted in every
/// substep, first puts the rod's load on the stiff spring rows and moves it to the joints'
/// motors over the sweeps; what is left acts as a spring force with no deflection and biases
/// the settled state. Measured on a taut glass-fibre rod between two motor arms
/// (`docs/coupling.md`, "Rods between jointed bodies"): 6 % of the load left at a = 3.7 and
/// 8 sweeps; below 1e-4 at a ≤ 1 (which [`substeps_needed`] ensures) and 32 sweeps, for arms
/// of 0.03 to 3 kg.
pub(crate) fn sweeps_needed<'a>(
    links: impl Iterator<Item = &'a RodLink>,
    h: f64,
    base: usize,
    held: usize,
) -> usize {
    let a = links
        .map(|l| l.held_spring_rate * h * h)
        .fold(0.0, f64::max);
    if a > LOOSE || !a.is_finite() {
        base.max(held)
    } else {
        base
    }
}
