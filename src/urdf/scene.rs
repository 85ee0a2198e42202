//! What a load hands back: every link, joint, rod and motor by name, and the joint readouts
//! (the static effort is in `statics`). The `scene` layer of `urdf`: what `insert` fills;
//! it knows the extension's motor kinds and the joints' coordinates, not the plan.

use std::collections::HashMap;

use nalgebra::Vector3;
use rapier3d::prelude::{
    GenericJoint, ImpulseJointHandle, JointAxis, PhysicsWorld, RigidBodyHandle,
};

use super::error::{list_all, UrdfError};
use super::extension::MotorKind;
pub use super::joint_type::JointDof;
use crate::rapier::convert::pose_to_na;
use crate::rapier::RodHandle;

/// A loaded robot: the rapier handles of everything in the file, by URDF name.
///
/// Joints are impulse joints between the parent link (body 1) and the child link (body 2).
#[derive(Clone, Debug, Default)]
pub struct UrdfScene {
    /// Every rigid link that became a body. Flexible links are rods, not bodies; a link
    /// without `<inertial>`, `<visual>` or `<collision>` that rapier3d-urdf merged away
    /// (`squeeze_empty_fixed_links`) is absent.
    pub links: HashMap<String, RigidBodyHandle>,
    /// Every URDF joint between rigid links and every `<rodchain:loop_joint>`. A joint
    /// rapier3d-urdf merged into another (around an empty link) names the joint that
    /// replaced it. The joints of flexible links and carried links are removed.
    pub joints: HashMap<String, ImpulseJointHandle>,
    /// Every flexible link's rod, by the link's name.
    pub rods: HashMap<String, RodHandle>,
    /// Every joint with a `<rodchain:motor>`.
    pub motors: HashMap<String, ImpulseJointHandle>,
    /// The coordinate of every revolute, continuous or prismatic joint.
    pub joint_dofs: HashMap<String, JointDof>,
    /// The mechanism's plane normal in the world when the rigid mechanism is planar (see
    /// `docs/urdf-extension.md`), else `None`.
    pub planar_axis: Option<Vector3<f64>>,
    pub(crate) motor_kinds: HashMap<String, MotorKind>,
}

impl UrdfScene {
    /// The names of the motorised joints, sorted.
    pub fn motor_names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.motors.keys().map(String::as_str).collect();
        names.sort_unstable();
        names
    }

    /// A motorised joint's handle, motor kind and coordinate.
    fn motor(&self, name: &str) -> Option<(ImpulseJointHandle, MotorKind, JointDof)> {
        Some((
            *self.motors.get(name)?,
            *self.motor_kinds.get(name)?,
            *self.joint_dofs.get(name)?,
        ))
    }

    /// Sets the target of a joint's motor: a position (rad or m) for a position motor, a
    /// velocity (rad/s or m/s) for a velocity motor; stiffness and damping are kept. Wakes
    /// the joint's bodies. A position target beyond the joint's `<limit>` is held at the
    /// limit ([`within_limits`]; [`UrdfScene::joint_target`] reads the target set).
    pub fn set_joint_target(
        &self,
        world: &mut PhysicsWorld,
        name: &str,
        target: f64,
    ) -> Result<(), UrdfError> {
        let Some((handle, kind, dof)) = self.motor(name) else {
            let known = if self.joints.contains_key(name) {
                "has no <rodchain:motor>"
            } else {
                "is not a joint of the robot"
            };
            return Err(UrdfError::joint(
                name,
                format!(
                    "{known}; the motorised joints are {}",
                    list_all(&self.motor_names())
                ),
            ));
        };
        if !target.is_finite() {
            return Err(UrdfError::joint(
                name,
                format!("the target must be a finite number, got {target}"),
            ));
        }
        let joint = world
            .impulse_joints
            .get_mut(handle, true)
            .ok_or_else(|| UrdfError::joint(name, "is no longer in the world"))?;
        let axis = dof.axis();
        let motor = joint.data.motors[axis as usize];
        match kind {
            MotorKind::Position => {
                let target = within_limits(&joint.data, axis, target);
                joint
                    .data
                    .set_motor_position(axis, target as f32, motor.stiffness, motor.damping);
            }
            MotorKind::Velocity => {
                joint
                    .data
                    .set_motor_velocity(axis, target as f32, motor.damping);
            }
        }
        Ok(())
    }

    /// The current target of a joint's motor: a position (rad or m) for a position motor, a
    /// velocity (rad/s or m/s) for a velocity motor.
    pub fn joint_target(&self, world: &PhysicsWorld, name: &str) -> Result<f64, UrdfError> {
        let Some((handle, kind, dof)) = self.motor(name) else {
            return Err(UrdfError::joint(
                name,
                format!(
                    "has no <rodchain:motor>; the motorised joints are {}",
                    list_all(&self.motor_names())
                ),
            ));
        };
        let joint = world
            .impulse_joints
            .get(handle)
            .ok_or_else(|| UrdfError::joint(name, "is no longer in the world"))?;
        let motor = joint.data.motors[dof.axis() as usize];
        Ok(f64::from(match kind {
            MotorKind::Position => motor.target_pos,
            MotorKind::Velocity => motor.target_vel,
        }))
    }

    /// The joint's coordinate (see [`JointDof`]): the relative pose of the joint frames on
    /// the two bodies, formed in f64 from the bodies' f32 poses. The angle is
    /// 2·atan2(q_x, q_w) of the relative rotation q (with q_w ≥ 0), accurate near 0 and
    /// ±π alike, unlike an acos of the quaternion's scalar part (6.9e-4 rad of noise in
    /// f32). `None` if the joint has no single coordinate or is gone.
    pub fn joint_position(&self, world: &PhysicsWorld, name: &str) -> Option<f64> {
        let dof = self.joint_dofs.get(name)?;
        let joint = world.impulse_joints.get(*self.joints.get(name)?)?;
        let b1 = world.bodies.get(joint.body1())?;
        let b2 = world.bodies.get(joint.body2())?;
        let world_from_frame1 = pose_to_na(b1.position()) * pose_to_na(&joint.data.local_frame1);
        let world_from_frame2 = pose_to_na(b2.position()) * pose_to_na(&joint.data.local_frame2);
        let frame1_from_frame2 = world_from_frame1.inverse() * world_from_frame2;
        Some(match dof {
            JointDof::Revolute => {
                let q = frame1_from_frame2.rotation.into_inner();
                let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
                2.0 * (sign * q.i).atan2(sign * q.w)
            }
            JointDof::Prismatic => frame1_from_frame2.translation.vector.x,
        })
    }

    /// The torque (N·m, revolute) or force (N, prismatic) the joint's motor applied to the
    /// child link (body 2) about or along the joint axis in the last step, positive in the
    /// axis's direction: −J·n/dt, with J the motor impulse of the last substep (rapier
    /// applies +J to body 1 and −J to body 2) and n = `num_solver_iterations` substeps of
    /// dt. A body's `additional_solver_iterations` is not accounted for. `None` for a joint
    /// without a motor, or when dt = 0.
    ///
    /// This is the torque that acted in the step's last substep, whatever the convergence
    /// of rapier's iterative solver. In a chain of motors it differs from the motor law
    /// k·(target − q) − c·q̇ evaluated at the joint's state (rapier's joint rows have not
    /// converged to it), so read the torque from here, not from the law; it is the step's
    /// mean torque when the motion is steady over the step (a settled scene) and an
    /// instantaneous value otherwise. After a [`Rods::step`](crate::rapier::Rods::step)
    /// that divided the step into substeps, use [`UrdfScene::joint_motor_effort`] with the
    /// report's `substep_dt`.
    pub fn joint_motor_torque(&self, world: &PhysicsWorld, name: &str) -> Option<f64> {
        self.joint_motor_effort(world, name, f64::from(world.integration_parameters.dt))
    }

    /// [`UrdfScene::joint_motor_torque`] for a last world step of `step_dt` seconds (a
    /// substep of [`Rods::step`](crate::rapier::Rods::step): its report's `substep_dt`).
    pub fn joint_motor_effort(
        &self,
        world: &PhysicsWorld,
        name: &str,
        step_dt: f64,
    ) -> Option<f64> {
        let dof = self.joint_dofs.get(name)?;
        let joint = world.impulse_joints.get(*self.motors.get(name)?)?;
        if step_dt.is_nan() || step_dt <= 0.0 {
            return None;
        }
        let substeps = world.integration_parameters.num_solver_iterations as f64;
        let impulse = f64::from(joint.data.motors[dof.axis() as usize].impulse);
        Some(-impulse * substeps / step_dt)
    }

    /// Whether a joint is prismatic (its coordinate is a length, its motor effort a force).
    pub fn is_prismatic(&self, name: &str) -> bool {
        matches!(self.joint_dofs.get(name), Some(JointDof::Prismatic))
    }
}

/// A position motor's target held within its joint's limits along `axis` (unchanged where
/// the joint has none), as a position controller saturates its commands to the joint's range
/// (ros_control's `joint_limits_interface`, `PositionJointSaturationHandle`).
///
/// Why: rapier enables a limit's row only in a substep that starts at or past the limit (no
/// speculative margin), so a stiff motor whose target lies beyond it throws the link past the
/// limit in every substep that starts inside, and the limit's corrective bias throws it back:
/// the joint chatters about its limit for ever. `urdf/flexible_arm.urdf` with the elbow's
/// target at 3.0 rad (limit 2.5): the elbow hub bounced at up to 8 rad/s and the forearm's
/// force on the 4.9 N payload swung by ±1.6 N; the same arm with a rigid forearm, kept
/// awake, swung its payload at 0.1 m/s (it is calm only once rapier puts it to sleep).
/// Held at the limit, the motor carries the load at its statics, a few mrad inside it
/// (`docs/coupling.md`, "Joint limits, sleep and large steps").
pub fn within_limits(joint: &GenericJoint, axis: JointAxis, target: f64) -> f64 {
    match joint.limits(axis) {
        Some(l) if l.min <= l.max => target.clamp(f64::from(l.min), f64::from(l.max)),
        _ => target,
    }
}
