//! The joints the extension adds after rapier3d-urdf has built the tree (steps 3 and 4 of
//! [`insert`](crate::urdf::insert())): loop closures and motors. Part of the `insert` layer.

use nalgebra::Isometry3;
use rapier3d::prelude::{GenericJointBuilder, JointAxesMask, MotorModel, PhysicsWorld};

use crate::rapier::convert::na_to_pose;
use crate::urdf::extension::MotorKind;
use crate::urdf::frames::axis_basis;
use crate::urdf::joint_type::{loop_joint_type, mobility, JointDof, Mobility};
use crate::urdf::plan::Plan;
use crate::urdf::scene::{within_limits, UrdfScene};

/// Inserts every `<rodchain:loop_joint>` as an impulse joint from the parent link (body 1)
/// to the child link (body 2).
pub(crate) fn insert_loop_joints(
    world: &mut PhysicsWorld,
    plan: &Plan,
    world_from_root: &Isometry3<f64>,
    scene: &mut UrdfScene,
) {
    let world_from = |link: &str| plan.world_from(world_from_root, link);
    // frame 1 = origin · axis basis, on the parent; frame 2 is the same frame seen from the
    // child at the assembled poses, so that the joint holds at load
    for l in &plan.loops {
        let moves = mobility(&loop_joint_type(l.kind));
        let mask = match moves {
            Mobility::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
            Mobility::One(JointDof::Revolute) => JointAxesMask::LOCKED_REVOLUTE_AXES,
            Mobility::One(JointDof::Prismatic) => JointAxesMask::LOCKED_PRISMATIC_AXES,
            // the one loop joint type with several coordinates is `spherical`
            Mobility::Several => JointAxesMask::LOCKED_SPHERICAL_AXES,
        };
        let parent_from_frame = l.parent_from_joint * axis_basis(&l.axis);
        let child_from_frame =
            world_from(&l.child).inverse() * world_from(&l.parent) * parent_from_frame;
        let joint = GenericJointBuilder::new(mask)
            .local_frame1(na_to_pose(&parent_from_frame))
            .local_frame2(na_to_pose(&child_from_frame))
            .contacts_enabled(false)
            .build();
        let h =
            world
                .impulse_joints
                .insert(scene.links[&l.parent], scene.links[&l.child], joint, true);
        scene.joints.insert(l.name.clone(), h);
        if let Some(dof) = moves.dof() {
            scene.joint_dofs.insert(l.name.clone(), dof);
        }
    }
}

/// Sets every `<rodchain:motor>` (ForceBased: stiffness in N·m/rad or N/m). The loader
/// has checked that every motor's joint is in `scene.joints`.
pub(crate) fn apply_motors(world: &mut PhysicsWorld, plan: &Plan, scene: &mut UrdfScene) {
    for (m, dof) in &plan.motors {
        let Some(&handle) = scene.joints.get(&m.joint) else {
            continue;
        };
        if let Some(joint) = world.impulse_joints.get_mut(handle, true) {
            let axis = dof.axis();
            joint.data.set_motor_model(axis, MotorModel::ForceBased);
            match m.kind {
                MotorKind::Position => joint.data.set_motor_position(
                    axis,
                    within_limits(&joint.data, axis, m.target) as f32,
                    m.stiffness as f32,
                    m.damping as f32,
                ),
                MotorKind::Velocity => {
                    joint
                        .data
                        .set_motor_velocity(axis, m.target as f32, m.damping as f32)
                }
            };
            if let Some(f) = m.max_force {
                joint.data.set_motor_max_force(axis, f as f32);
            }
        }
        scene.motors.insert(m.joint.clone(), handle);
        scene.motor_kinds.insert(m.joint.clone(), m.kind);
    }
}
