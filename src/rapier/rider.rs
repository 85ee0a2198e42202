//! Riders condensed into their holders (`docs/coupling.md`, "Riders condensed into their
//! holders").
//!
//! A *rider* is a dynamic body that no joint holds and that exactly one rod touches, the rod
//! clamped to it at its tip and clamped at its base on one other dynamic body, the rider's
//! *holder*, which rapier steps (the shipped arm's payload on its elbow link, the spinner's
//! payload on its hub, the second of two rods in series). The rod is massless and
//! quasi-static, so the rider moves with its holder as one rigid body, offset by the rod's
//! deflection: [`Riders::Condensed`] (the default) joins the two by a fixed impulse joint and
//! lets rapier's rigid solver carry the rider's mass and inertia; each update then
//!
//! 1. poses the rod with its base on the holder and its **tip free under a dead load**, the
//!    rider's weight and its d'Alembert inertia in the holder's rigid motion,
//!    F = m(g − a_c), M_c = −(J α + ω × J ω), moved to the tip point p:
//!    M_p = M_c + (c − p) × F, with the acceleration of the rider's centre of mass c on the
//!    holder's rigid field (the holder's centre of mass c_H, r = c − c_H),
//!    a_c = a_H + α × r + ω × (ω × r) (Euler's rigid-body kinematics): ω the holder's angular
//!    velocity now (no lag in a steady rotation), a_H and α its velocity changes over the
//!    last world step divided by that step (rapier keeps no accelerations; a one-step lag in
//!    the holder's own accelerations only, zero at rest and in steady rotation). m, J and c
//!    are the rider's own, without the rod's lump (the rod's inertia stays out of its
//!    quasi-static solve, as for every rod). The user forces on the rider are reset by every
//!    update and rapier's contacts act after it, so neither is in the load: a rapier contact
//!    on the rider reaches its holder through the joint, not the rod;
//! 2. after a successful solve, sets the joint's frames to the solved tip pose (relative to
//!    the holder) and puts the rider there, with the holder's rigid velocity field at its
//!    new centre of mass, so that rapier's joint has no error to correct. A failed solve
//!    leaves the joint and the rider as they were (the last good state);
//! 3. applies to the holder only the rod's own weight, m_rod·g at the solved rod's centre
//!    of mass (zero for a weightless rod): the rider's weight and inertia reach the holder
//!    through the joint alone, as in the rigid twin, and the rod's inertia is its lumps'
//!    (`mass`, whose weight is cancelled as for every rod). The rod itself is solved under
//!    g − a_H, its weight and its d'Alembert load in the holder's translation: a pair
//!    falling freely does not bend it. (The rider's reaction applied to the rider would be
//!    a force fixed in W over a step in which the pair turns by ωh: in a steady spin it leads
//!    the rider's inward direction by ωh/2 on average, and drove the spinner's hub at
//!    1 rev/s with 0.23 N·m, measured.)
//!
//! What it gives up: a condensed rider does not vibrate on its rod (the rod's modes with the
//! rider's mass are not simulated; [`Riders::Springs`], the implicit springs of `spring`,
//! keep them, damped and lagging).

use nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};
use rapier3d::prelude::{
    FixedJointBuilder, GenericJoint, ImpulseJointHandle, PhysicsWorld, RigidBodyHandle,
};

use super::convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};
use super::handle::Arena;
use super::link::{Coupling, LinkTip, RodLink};
use super::mass;
use super::problem::bodies_of;
use super::spring::held_by_joints;
use crate::math::Wrench;
use crate::solve::{BaseCondition, LoadFrame};

/// The largest turn of a rod's tip from its base \[rad\] at which a condensed rider's load
/// is posed as a follower load in the last tip frame. The fixed point between the load's
/// frame and the tip's turn converges while the load turns the tip by less than it turns
/// the load (a turn of about PL²/2EI): a 20 kg payload bending its rod by PL²/EI = 7 never
/// settled on it (20 to 70 iterations a step), and is posed as a dead load instead.
const FOLLOWER_TURN: f64 = 0.3;

/// The `user_data` of a rider's fixed joint, so that it is not taken for a joint of the
/// mechanism.
pub(crate) const RIDER_TAG: u128 = 0x726f_6463_6861_696e_5f72_6964_6572_0000;

/// How [`Rods`](super::Rods) couples a rider (a dynamic body no joint holds whose one rod
/// is clamped at both ends, its base on another dynamic body, the rider's holder).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Riders {
    /// The rider is joined to its holder by a fixed joint at the rod's deflected tip pose,
    /// and the rod is solved with its tip free under the rider's weight and d'Alembert
    /// inertia in the holder's rigid motion (`docs/coupling.md`, "Riders condensed into
    /// their holders"): centripetal and inertial loads without lag, rapier's rigid cost, the
    /// tip's reported wrench the load itself. The rider does not vibrate on its rod.
    #[default]
    Condensed,
    /// The rod's stiffness carried by implicit springs between rider and holder, as for a
    /// rod between jointed bodies: the rider vibrates on its rod, damped by the springs'
    /// D ⪰ K inflation and [`Rods::damping_ratio`](super::Rods::damping_ratio), its loads
    /// lagging the motion by a step.
    Springs,
}

/// A link's condensed rider: the two bodies, their joint, and the holder's last velocities.
#[derive(Clone, Debug)]
pub(crate) struct Rider {
    pub(crate) body: RigidBodyHandle,
    pub(crate) holder: RigidBodyHandle,
    pub(crate) joint: ImpulseJointHandle,
    /// The holder's rotation and centre of mass (W) at the last update, and the world step
    /// that followed it \[s\].
    last: Option<(UnitQuaternion<f64>, Vector3<f64>, f64)>,
    /// The holder's mean angular and linear velocity over the last world step.
    velocity: Option<(Vector3<f64>, Vector3<f64>)>,
    /// Whether this update's load knew the holder's accelerations (from its third update).
    accelerations: bool,
}

/// The (rider, holder) a link would condense, if it has one (see the module docs).
fn candidate(
    world: &PhysicsWorld,
    links: &Arena<RodLink>,
    link: &RodLink,
) -> Option<(RigidBodyHandle, RigidBodyHandle)> {
    let desc = &link.desc;
    let LinkTip::Clamp(a) = &desc.tip else {
        return None;
    };
    if desc.coupling != Coupling::Implicit
        || desc.base_hold != BaseCondition::Clamp
        || desc.contact.is_some()
    {
        return None;
    }
    let (rider, holder) = (a.body, desc.base.body);
    let dynamic = |h: RigidBodyHandle| world.bodies.get(h).is_some_and(|b| b.is_dynamic());
    if rider == holder || !dynamic(rider) || !dynamic(holder) || held_by_joints(world, rider) {
        return None;
    }
    let touching = links
        .values()
        .filter(|l| bodies_of(&l.desc).any(|(b, _)| b == rider))
        .count();
    (touching == 1).then_some((rider, holder))
}

/// Makes every link's rider state match the world: a fixed joint for each link that now
/// condenses a rider (its springs removed), none for the others. Run at the start of every
/// update.
pub(crate) fn classify(
    world: &mut PhysicsWorld,
    links: &mut Arena<RodLink>,
    mode: Riders,
    wanted: &mut Vec<Option<(RigidBodyHandle, RigidBodyHandle)>>,
) {
    wanted.clear();
    wanted.extend(links.values().map(|l| match mode {
        Riders::Condensed => candidate(world, links, l),
        Riders::Springs => None,
    }));
    for (link, want) in links.values_mut().zip(wanted.iter().copied()) {
        let kept = match (&link.rider, want) {
            (Some(r), Some((body, holder))) => {
                r.body == body && r.holder == holder && world.impulse_joints.get(r.joint).is_some()
            }
            (None, None) => true,
            _ => false,
        };
        if kept {
            continue;
        }
        if let Some(r) = link.rider.take() {
            world.impulse_joints.remove(r.joint, true);
        }
        let (Some((body, holder)), LinkTip::Clamp(a)) = (want, link.desc.tip) else {
            continue;
        };
        let (Some(x_h), Some(x_r)) = (
            world.bodies.get(holder).map(|b| pose_to_na(b.position())),
            world.bodies.get(body).map(|b| pose_to_na(b.position())),
        ) else {
            continue;
        };
        for h in link.spring.drain(..) {
            world.impulse_joints.remove(h, true);
        }
        link.held_spring_rate = 0.0;
        let frame1 = x_h.inverse() * x_r * a.body_from_frame;
        let mut joint: GenericJoint = FixedJointBuilder::new()
            .local_frame1(na_to_pose(&frame1))
            .local_frame2(na_to_pose(&a.body_from_frame))
            .contacts_enabled(false)
            .build()
            .into();
        joint.user_data = RIDER_TAG;
        let joint = world.impulse_joints.insert(holder, body, joint, true);
        link.rider = Some(Rider {
            body,
            holder,
            joint,
            last: None,
            velocity: None,
            accelerations: false,
        });
    }
}

/// A rapier 3×3 matrix in f64.
fn matrix_to_na(m: rapier3d::math::Matrix) -> Matrix3<f64> {
    Matrix3::from_column_slice(&m.to_cols_array().map(f64::from))
}

/// The dead load on the rod's tip (W components, moment about the tip point) for a
/// condensed rider at the world's state now (module docs, point 1); records the holder's
/// velocities for the next update's accelerations, `dt` the world step that follows.
pub(crate) fn load(
    world: &PhysicsWorld,
    link: &mut RodLink,
    dt: f64,
) -> Option<(Wrench, LoadFrame, Vector3<f64>)> {
    let LinkTip::Clamp(a) = link.desc.tip else {
        return None;
    };
    let (lumps, base_frame) = (&link.lumps, link.desc.base.body_from_frame);
    let r = link.rider.as_mut()?;
    let (rb, hb) = (world.bodies.get(r.body)?, world.bodies.get(r.holder)?);
    let x_h = pose_to_na(hb.position());
    let c_h = vector_to_na(hb.center_of_mass());
    // the holder's motion from the poses rapier integrated: its velocities now are the
    // means over the last step, its accelerations their change since the step before
    let mean = r.last.filter(|l| l.2 > 0.0).map(|(q0, c0, dt0)| {
        (
            (x_h.rotation * q0.inverse()).scaled_axis() / dt0,
            (c_h - c0) / dt0,
            dt0,
        )
    });
    let (w_h, alpha, a_h) = match (mean, r.velocity) {
        (Some((w, v, dt0)), Some((w0, v0))) => (w, (w - w0) / dt0, (v - v0) / dt0),
        (Some((w, _, _)), None) => (w, Vector3::zeros(), Vector3::zeros()),
        _ => (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
    };
    r.accelerations = mean.is_some() && r.velocity.is_some();
    r.velocity = mean.map(|(w, v, _)| (w, v));
    r.last = Some((x_h.rotation, c_h, dt));
    // the rider's own mass properties: rapier's less the rod's lump in it
    let own = rb.mass_properties().local_mprops
        - mass::mass_properties(lumps.iter().filter(|p| p.body == r.body));
    let m = f64::from(own.mass());
    if !(m.is_finite() && m >= 0.0) {
        return None;
    }
    // the rider as the rod holds it: rigidly at the last solved tip, carried by the holder
    // (the joint's frame on it), not where rapier's joint tolerance left it
    let tip = x_h * pose_to_na(&world.impulse_joints.get(r.joint)?.data.local_frame1);
    let pose = tip * a.body_from_frame.inverse();
    let c = pose * Point3::from(vector_to_na(own.local_com));
    let turn = pose.rotation.to_rotation_matrix().into_inner();
    let j = turn * matrix_to_na(own.reconstruct_inertia_matrix()) * turn.transpose();
    // a_c = a_H + α × r + ω × (ω × r)
    let arm = c.coords - c_h;
    let a_c = a_h + alpha.cross(&arm) + w_h.cross(&w_h.cross(&arm));
    let g = vector_to_na(world.gravity) * f64::from(rb.gravity_scale());
    let force = (g - a_c) * m;
    let moment_c = -(j * alpha + w_h.cross(&(j * w_h)));
    let moment = moment_c + (c.coords - tip.translation.vector).cross(&force);
    let all = force.iter().chain(moment.iter()).all(|v| v.is_finite());
    // components in that tip frame (a follower load; see the module docs) while the rod's
    // tip turns little from its base, else in W (a dead load)
    let base = x_h * base_frame;
    let turn = (base.rotation.inverse() * tip.rotation).angle();
    let (wrench, frame) = if turn <= FOLLOWER_TURN {
        let back = tip.rotation.inverse();
        (Wrench::new(back * moment, back * force), LoadFrame::Tip)
    } else {
        (Wrench::new(moment, force), LoadFrame::World)
    };
    all.then_some((wrench, frame, a_h))
}

/// Moves a condensed rider's joint frame to its rod's solved tip, and the rider with it
/// (module docs, point 2). Nothing after a failed solve, nor in the first two updates of a
/// rider (its holder's accelerations unknown; a falling pair's rider turned by the rod's
/// whole sag slope, 3e-3 rad, where the lumping leaves 1.3e-4).
pub(crate) fn place(world: &mut PhysicsWorld, link: &RodLink) {
    let (Some(r), None) = (&link.rider, &link.last_error) else {
        return;
    };
    // the holder's accelerations take two steps of its poses: until then the load does not
    // know them (a pair released into free fall would be bent by its weight for a step)
    if !r.accelerations {
        return;
    }
    let Some(s) = link.solution() else { return };
    let Some(hb) = world.bodies.get(r.holder) else {
        return;
    };
    let x_h = pose_to_na(hb.position());
    let frame1 = na_to_pose(&(x_h.inverse() * s.tip));
    let Some(joint) = world.impulse_joints.get_mut(r.joint, false) else {
        return;
    };
    let before = pose_to_na(&joint.data.local_frame1);
    if joint.data.local_frame1 == frame1 {
        return;
    }
    joint.data.set_local_frame1(frame1);
    // the frame's motion in W, x_h·f₁·f₁⁻¹(before)·x_h⁻¹, applied to the rider
    let moved = x_h * pose_to_na(&frame1) * before.inverse() * x_h.inverse();
    let Some(rb) = world.bodies.get_mut(r.body) else {
        return;
    };
    let pose = moved * pose_to_na(rb.position());
    if pose.translation.vector.iter().all(|v| v.is_finite()) {
        rb.set_position(na_to_pose(&pose), false);
    }
}

/// Applies a condensed rider's rod to its holder (module docs, point 3): the rod's weight
/// m_rod·g at the solved rod's centre of mass (its nodes' trapezoidal mean), about the
/// holder's centre of mass. Whether the link is condensed (else nothing is done).
pub(crate) fn apply(world: &mut PhysicsWorld, link: &RodLink) -> bool {
    let Some(r) = &link.rider else {
        return false;
    };
    let Some(s) = link.solution() else {
        return true;
    };
    let rod = &link.desc.rod;
    let mass = rod.mass_per_length() * rod.length;
    let n = s.shape.len();
    let heavy = mass > 0.0 && link.desc.weight; // false for NaN too
    if !heavy || n < 2 {
        return true;
    }
    let sum: Vector3<f64> = s.shape.iter().map(|p| p.coords).sum();
    let ends = (s.shape[0].coords + s.shape[n - 1].coords) * 0.5;
    let centre = (sum - ends) / (n - 1) as f64;
    let g = vector_to_na(world.gravity);
    let Some(hb) = world.bodies.get_mut(r.holder) else {
        return true;
    };
    let force = g * mass;
    let torque = (centre - vector_to_na(hb.center_of_mass())).cross(&force);
    if force.iter().chain(torque.iter()).all(|v| v.is_finite()) {
        hb.add_force(na_to_vector(&force), true);
        hb.add_torque(na_to_vector(&torque), true);
    }
    true
}
