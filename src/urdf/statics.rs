//! The static effort of a joint's motor, from the loads on everything it carries: the check
//! of a motor's torque by statics (virtual work) at a settled state. Part of the `scene`
//! layer of `urdf`: a readout of a loaded scene, [`UrdfScene::static_joint_effort`].

use std::collections::HashSet;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{ImpulseJointHandle, PhysicsWorld, RigidBodyHandle};

use super::joint_type::JointDof;
use super::scene::UrdfScene;
use crate::math::Wrench;
use crate::rapier::convert::{pose_to_na, vector_to_na};
use crate::rapier::{RodLink, Rods};

/// The bodies a joint carries: every dynamic body reached from its child (body 2) through
/// joints other than this one (not the rods' springs) and through rods, without passing a
/// fixed or kinematic body or the joint's parent. A rod that leads back to the parent is a
/// load, not a path: its reaction on the set is known. `None` when the parent is reached
/// through joints (the joint is in a loop of joints: statics alone does not determine its
/// effort).
fn carried(
    world: &PhysicsWorld,
    rods: &Rods,
    joint: ImpulseJointHandle,
) -> Option<HashSet<RigidBodyHandle>> {
    let j = world.impulse_joints.get(joint)?;
    let (parent, child) = (j.body1(), j.body2());
    let mut set = HashSet::from([child]);
    let mut queue = vec![child];
    let rod_ends: Vec<(RigidBodyHandle, RigidBodyHandle)> = rods
        .iter()
        .filter_map(|(_, l)| l.desc.tip.body().map(|t| (l.desc.base.body, t)))
        .collect();
    while let Some(b) = queue.pop() {
        let by_joints = world
            .impulse_joints
            .attached_joints(b)
            .filter(|(_, _, h, j)| *h != joint && !crate::rapier::is_rod_spring(j))
            .map(|(a, c, _, _)| (if a == b { c } else { a }, true));
        let by_rods = rod_ends
            .iter()
            .filter_map(|&(base, tip)| match (base == b, tip == b) {
                (true, false) => Some((tip, false)),
                (false, true) => Some((base, false)),
                _ => None,
            });
        let next: Vec<(RigidBodyHandle, bool)> = by_joints.chain(by_rods).collect();
        for (n, through_joint) in next {
            if n == parent {
                if through_joint {
                    return None;
                }
                continue;
            }
            let movable = world.bodies.get(n).is_some_and(|r| r.is_dynamic());
            if movable && set.insert(n) {
                queue.push(n);
            }
        }
    }
    Some(set)
}

/// The sum of two wrenches about the same point.
fn sum(a: Wrench, b: Wrench) -> Wrench {
    Wrench::new(a.moment + b.moment, a.force + b.force)
}

/// The wrench the rod applies to the bodies of `set` that it touches, about W's origin: its
/// reactions at the ends in the set.
fn rod_on(link: &RodLink, set: &HashSet<RigidBodyHandle>) -> Wrench {
    let Some(s) = link.solution() else {
        return Wrench::default();
    };
    let mut total = Wrench::default();
    if let Some(r) = link
        .base_reaction()
        .filter(|_| set.contains(&link.desc.base.body))
    {
        let p = s.shape.first().copied().unwrap_or_else(Point3::origin);
        total = sum(total, Wrench::at_point(r.force, r.moment, &p.coords));
    }
    let tip_in_set = link.desc.tip.body().is_some_and(|t| set.contains(&t));
    if let Some(r) = link.tip_reaction().filter(|_| tip_in_set) {
        let p = s.tip.translation.vector;
        total = sum(total, Wrench::at_point(r.force, r.moment, &p));
    }
    total
}

impl UrdfScene {
    /// The torque (N·m) or force (N) a joint's motor must apply to its child link at
    /// static equilibrium at the current poses, by statics of everything the joint carries:
    /// the weights of the bodies reached from its child through other joints and through
    /// rods (a payload on a flexible forearm; not past a fixed body or the joint's parent)
    /// and the rods' reactions on those bodies from outside them (a rod's weight, or its
    /// reaction where it ends on the parent or a fixed body), about (along) the joint axis,
    /// positive in the axis's direction. At a settled state it equals
    /// [`UrdfScene::joint_motor_torque`] (virtual work: the motor balances the loads it
    /// carries). `None` for a joint without a single coordinate, or one that closes a loop
    /// (then statics alone does not determine its effort).
    pub fn static_joint_effort(
        &self,
        world: &PhysicsWorld,
        rods: &Rods,
        name: &str,
    ) -> Option<f64> {
        let dof = *self.joint_dofs.get(name)?;
        let handle = *self.joints.get(name)?;
        let joint = world.impulse_joints.get(handle)?;
        let body1 = world.bodies.get(joint.body1())?;
        let frame = pose_to_na(body1.position()) * pose_to_na(&joint.data.local_frame1);
        let axis = frame.rotation * Vector3::x();
        let origin = frame.translation.vector;
        let set = carried(world, rods, handle)?;
        let gravity = vector_to_na(world.gravity);
        let mut load = Wrench::default();
        for h in &set {
            let Some(b) = world.bodies.get(*h) else {
                continue;
            };
            let com = vector_to_na(b.center_of_mass());
            let weight = gravity * f64::from(b.mass());
            load = sum(load, Wrench::at_point(weight, Vector3::zeros(), &com));
        }
        for (_, link) in rods.iter() {
            load = sum(load, rod_on(link, &set));
            // a rod's mass lumped into a body is in its mass, but its weight is cancelled
            // there: the rod's reactions carry it (`rapier::mass`)
            for p in link.lumps.iter().filter(|p| set.contains(&p.body)) {
                let Some(b) = world.bodies.get(p.body) else {
                    continue;
                };
                let at = pose_to_na(b.position()) * Point3::from(p.com);
                load = sum(
                    load,
                    Wrench::at_point(-gravity * p.mass, Vector3::zeros(), &at.coords),
                );
            }
        }
        // the motor balances the loads: its effort on the child is minus their moment about
        // the axis (or their force along it)
        Some(match dof {
            JointDof::Revolute => -axis.dot(&load.moment_about(&origin)),
            JointDof::Prismatic => -axis.dot(&load.force),
        })
    }
}
