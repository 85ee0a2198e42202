//! A serial arm's kinematics and statics from its URDF description, in f64, independent of
//! rapier: forward kinematics by the joint origins and axes of the file, the geometric
//! Jacobian, inverse kinematics by damped Newton, and joint torques by virtual work
//! (τ = −Jᵀ·W for the loads W the links carry).
//!
//! Conventions as in URDF: a joint's `<origin>` is the child link's frame in the parent's at
//! zero coordinate, and the child turns about (slides along) `<axis>` in that frame. Twists
//! are (ω, v), wrenches (moment, force), both in world axes; a joint's torque is positive
//! about its axis, the torque its motor applies to the child.
#![allow(dead_code, reason = "shared by examples and tests; each uses part")]

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use rapier3d_urdf::urdf_rs::{self, Robot};

/// One revolute joint of the chain and the rigid link it moves.
#[derive(Clone, Debug)]
pub struct ArmJoint {
    /// The URDF joint's name.
    pub name: String,
    /// The child link's name.
    pub link: String,
    /// The joint's `<origin>`: the child's frame in the parent's at zero coordinate.
    pub parent_from_child: Isometry3<f64>,
    /// The joint axis in the child's (and, at zero, the parent's) frame.
    pub axis: Unit<Vector3<f64>>,
    /// The child link's mass \[kg\] and centre of mass in its frame \[m\].
    pub mass: f64,
    /// The child link's centre of mass in its own frame \[m\].
    pub com: Point3<f64>,
}

/// A chain of revolute joints from a fixed root link to an end link.
#[derive(Clone, Debug)]
pub struct SerialArm {
    /// The joints, root first.
    pub joints: Vec<ArmJoint>,
    /// The root link's pose in the world.
    pub world_from_root: Isometry3<f64>,
}

/// A URDF pose as an isometry: R = R_z(yaw) R_y(pitch) R_x(roll), then the translation.
pub fn urdf_pose(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let (xyz, rpy) = (pose.xyz.0, pose.rpy.0);
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

impl SerialArm {
    /// The chain of joints from `root` to `end` in `robot`: each a revolute (or continuous)
    /// joint; fixed joints between them are not allowed (a chain of motors, as the rig's).
    pub fn from_robot(robot: &Robot, root: &str, end: &str) -> Result<Self, String> {
        let mut chain = Vec::new();
        let mut link = end.to_string();
        while link != root {
            let joint = robot
                .joints
                .iter()
                .find(|j| j.child.link == link)
                .ok_or_else(|| format!("link `{link}` has no parent joint"))?;
            if !matches!(
                joint.joint_type,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous
            ) {
                return Err(format!("joint `{}` is not revolute", joint.name));
            }
            let body = robot
                .links
                .iter()
                .find(|l| l.name == link)
                .ok_or_else(|| format!("no link `{link}`"))?;
            let com = urdf_pose(&body.inertial.origin).translation.vector;
            let a = joint.axis.xyz.0;
            chain.push(ArmJoint {
                name: joint.name.clone(),
                link: link.clone(),
                parent_from_child: urdf_pose(&joint.origin),
                axis: Unit::new_normalize(Vector3::new(a[0], a[1], a[2])),
                mass: body.inertial.mass.value,
                com: Point3::from(com),
            });
            link.clone_from(&joint.parent.link);
        }
        chain.reverse();
        Ok(Self {
            joints: chain,
            world_from_root: Isometry3::identity(),
        })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// world_from_link of every moving link at joint coordinates `q`, root side first.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut pose = self.world_from_root;
        self.joints
            .iter()
            .zip(q)
            .map(|(j, &qi)| {
                pose = pose * j.parent_from_child * UnitQuaternion::from_axis_angle(&j.axis, qi);
                pose
            })
            .collect()
    }

    /// world_from_end: the last link's frame.
    pub fn end_pose(&self, q: &[f64]) -> Isometry3<f64> {
        *self.link_poses(q).last().expect("a joint")
    }

    /// Each joint's axis and a point on it, in the world.
    fn axes(&self, poses: &[Isometry3<f64>]) -> Vec<(Vector3<f64>, Point3<f64>)> {
        self.joints
            .iter()
            .zip(poses)
            .map(|(j, p)| {
                (
                    p.rotation * j.axis.into_inner(),
                    Point3::from(p.translation.vector),
                )
            })
            .collect()
    }

    /// The geometric Jacobian at a point fixed on the last link: column i is the twist
    /// (ω, v at `point`) of the last link per unit rate of joint i.
    pub fn jacobian(&self, q: &[f64], point: &Point3<f64>) -> DMatrix<f64> {
        let poses = self.link_poses(q);
        let mut jac = DMatrix::zeros(6, self.dof());
        for (i, (a, o)) in self.axes(&poses).into_iter().enumerate() {
            let v = a.cross(&(point - o));
            jac.fixed_view_mut::<3, 1>(0, i).copy_from(&a);
            jac.fixed_view_mut::<3, 1>(3, i).copy_from(&v);
        }
        jac
    }

    /// The joint torques that hold the links' weights under gravity `g` \[m/s²\] and a
    /// wrench (`moment` about `point`, `force`, world axes) that the outside applies to the
    /// last link: τ = −Σ_b J_bᵀ [0; m_b g] − J_endᵀ [moment; force] (virtual work).
    pub fn static_torques(
        &self,
        q: &[f64],
        g: &Vector3<f64>,
        point: &Point3<f64>,
        moment: &Vector3<f64>,
        force: &Vector3<f64>,
    ) -> Vec<f64> {
        let poses = self.link_poses(q);
        let axes = self.axes(&poses);
        (0..self.dof())
            .map(|i| {
                let (a, o) = axes[i];
                // the weights of the links the joint carries (its own link and beyond)
                let gravity: f64 = (i..self.dof())
                    .map(|b| {
                        let c = poses[b] * self.joints[b].com;
                        a.dot(&(c - o).cross(&(g * self.joints[b].mass)))
                    })
                    .sum();
                let load = a.dot(&(moment + (point - o).cross(force)));
                -(gravity + load)
            })
            .collect()
    }

    /// Joint coordinates that put the last link at `world_from_end`, by damped Newton on
    /// the pose error from `start` (near the wanted solution: the path is followed by
    /// warm starts). Error: ‖Δp‖ + ‖Δθ‖ below `1e-12` (m, rad).
    pub fn inverse(
        &self,
        world_from_end: &Isometry3<f64>,
        start: &[f64],
    ) -> Result<Vec<f64>, String> {
        let mut q = start.to_vec();
        for _ in 0..100 {
            let pose = self.end_pose(&q);
            let dp = world_from_end.translation.vector - pose.translation.vector;
            let dr = (world_from_end.rotation * pose.rotation.inverse()).scaled_axis();
            if dp.norm() + dr.norm() < 1e-12 {
                return Ok(q);
            }
            let jac = self.jacobian(&q, &Point3::from(pose.translation.vector));
            let e = DVector::from_iterator(6, dr.iter().chain(dp.iter()).copied());
            // damped least squares: δq = Jᵀ (J Jᵀ + μ² I)⁻¹ e, μ small away from singularities
            let jjt = &jac * jac.transpose() + DMatrix::identity(6, 6) * 1e-10;
            let y = jjt.lu().solve(&e).ok_or("a singular arm Jacobian")?;
            let dq = jac.transpose() * y;
            let cap = dq.amax().max(0.2) / 0.2;
            for (qi, d) in q.iter_mut().zip(dq.iter()) {
                *qi += d / cap;
            }
        }
        Err(format!(
            "inverse kinematics did not converge to {world_from_end:?}"
        ))
    }
}
