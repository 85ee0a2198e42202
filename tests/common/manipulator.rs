//! The paper's 2-DOF compliant parallel manipulator (CZ18 §5) as a rapier world.
//!
//! A rigid crank of length r0 = 0.075 m, driven by a position motor q1 about y, carries a
//! mid-platform whose orientation is held fixed (the paper's parallelogram); two identical
//! glass-fibre rods (r = 1 mm, E = 56 GPa, G = 21.5 GPa, l0 = 0.115 m), clamped on a fixed base
//! carriage at (0, ±0.02, 0) and vertical, pass through linear guides on the platform. At
//! q1 = 0 each guide is h0 = 0.08 m above its clamp; in general, relative to the clamp,
//! x = r0 sin q1 and z = h0 − r0 (1 − cos q1).
//!
//! The crank and platform form a multibody tree (reduced coordinates, solved exactly). The
//! parallelogram's second crank would close a loop, which rapier can only close with an
//! impulse joint; its compliance under the rods' 100 N reactions tilted the platform by
//! 0.2 rad (measured), so the platform's orientation is held instead by a second motor on
//! the crank–platform joint with target −q1, which is kinematically the parallelogram. The
//! actuator torque equivalent to the paper's q1 is then τ_q1 − τ_p1 (the second crank would
//! carry τ_p1). The rods couple explicitly: the platform is held by the motors' implicit
//! stiffness (10⁴ N·m/rad), far above the rods' (≈ 6 N·m/rad at the crank).
#![allow(dead_code, reason = "each test binary uses part of the scene")]

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::*;
use rodchain::rapier::convert::{na_to_pose, pose_to_na};
use rodchain::rapier::{
    Attachment, Coupling, LinkTip, RodHandle, RodLinkDesc, RodResolution, Rods,
};
use rodchain::rod::{ElementModel, Material, Rod, Section};

/// r0, the crank length [m].
pub const R0: f64 = 0.075;
/// h0, the guide's height above the clamps at q1 = 0 [m].
pub const H0: f64 = 0.08;
/// l0, the rods' total length [m].
pub const L0: f64 = 0.115;
/// The motors' stiffness [N·m/rad] and damping [N·m·s/rad].
pub const MOTOR: (f32, f32) = (1e4, 1e2);
/// The rods' lateral offsets from the mechanism plane [m].
pub const RODS: [(&str, f64); 2] = [("rod_left", 0.02), ("rod_right", -0.02)];
/// Where the crank pivot sits, relative to the world origin (the clamps' plane) [m].
pub const PIVOT: [f64; 3] = [0.0, 0.05, H0 - R0];

/// The mechanism in a world.
pub struct Manipulator {
    pub world: PhysicsWorld,
    pub rods: Rods,
    pub crank: RigidBodyHandle,
    pub platform: RigidBodyHandle,
    pub end_effector: RigidBodyHandle,
    pub q1: MultibodyJointHandle,
    pub p1: MultibodyJointHandle,
    pub rod_handles: Vec<RodHandle>,
}

/// The glass-fibre rod of the paper's Table 1, its length the starting guess for l.
pub fn rod() -> Rod {
    Rod {
        length: H0,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 1900.0,
        },
    }
}

fn v(x: [f64; 3]) -> Vector {
    Vector::new(x[0] as f32, x[1] as f32, x[2] as f32)
}

/// Builds the mechanism at q1 = 0 with `segments` elements per rod.
pub fn build(segments: usize) -> Manipulator {
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 8;
    world.integration_parameters.num_internal_pgs_iterations = 4;
    let base = world.insert_body(RigidBodyBuilder::fixed());
    let at = |p: [f64; 3]| {
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(&Isometry3::translation(p[0], p[1], p[2])))
            .can_sleep(false)
    };
    let none = InteractionGroups::none();
    // a 0.1 kg steel-like crank and a 0.3 kg platform (visual only: no collisions)
    let (crank, _) = world.insert(
        at(PIVOT),
        ColliderBuilder::cuboid(0.004, 0.004, (R0 / 2.0) as f32)
            .translation(Vector::new(0.0, 0.0, (R0 / 2.0) as f32))
            .mass(0.1)
            .collision_groups(none),
    );
    let top = [PIVOT[0], PIVOT[1], PIVOT[2] + R0];
    let (platform, _) = world.insert(
        at(top),
        ColliderBuilder::cuboid(0.02, 0.05, 0.005)
            .translation(Vector::new(0.0, -0.05, 0.0))
            .mass(0.3)
            .collision_groups(none),
    );
    let end_effector = world.insert_body(
        RigidBodyBuilder::kinematic_position_based()
            .pose(na_to_pose(&Isometry3::translation(0.0, 0.0, L0))),
    );
    let (k, c) = MOTOR;
    let revolute = |anchor1: Vector| {
        RevoluteJointBuilder::new(Vector::Y)
            .local_anchor1(anchor1)
            .local_anchor2(Vector::ZERO)
            .motor_position(0.0, k, c)
            .motor_model(MotorModel::ForceBased)
            .build()
    };
    let q1 = world
        .multibody_joints
        .insert(base, crank, revolute(v(PIVOT)), true)
        .expect("tree joint q1");
    let p1 = world
        .multibody_joints
        .insert(
            crank,
            platform,
            revolute(Vector::new(0.0, 0.0, R0 as f32)),
            true,
        )
        .expect("tree joint p1");
    let mut rods = Rods::new();
    let mut rod_handles = Vec::new();
    for (i, (name, y)) in RODS.iter().enumerate() {
        let guide = Isometry3::translation(0.0, y - PIVOT[1], 0.0); // in the platform frame
        let desc = RodLinkDesc {
            name: (*name).into(),
            rod: rod(),
            model: Some(ElementModel::Planar),
            resolution: RodResolution::Segments(segments),
            weight: false,
            base_hold: rodchain::solve::BaseCondition::Clamp,
            base: Attachment {
                body: base,
                body_from_frame: Isometry3::translation(0.0, *y, 0.0),
            },
            tip: LinkTip::Guide {
                guide: Attachment {
                    body: platform,
                    body_from_frame: guide,
                },
                total_length: L0,
                carried: (i == 0).then_some(end_effector),
            },
            coupling: Coupling::Explicit,
            damping: 0.0,
            contact: None,
            stress: None,
        };
        rod_handles.push(rods.insert(&mut world, desc).expect("rod link"));
    }
    Manipulator {
        world,
        rods,
        crank,
        platform,
        end_effector,
        q1,
        p1,
        rod_handles,
    }
}

impl Manipulator {
    /// Sets the q1 motor's target and the platform motor's (−q1, the parallelogram).
    pub fn set_q1(&mut self, target: f64) {
        let (k, c) = MOTOR;
        for (h, t) in [(self.q1, target), (self.p1, -target)] {
            if let Some((mb, id)) = self.world.multibody_joints.get_mut(h) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint
                        .data
                        .set_motor_position(JointAxis::AngX, t as f32, k, c);
                }
            }
        }
    }

    /// A multibody joint's coordinate and motor target.
    fn joint(&self, h: MultibodyJointHandle) -> (f64, f64) {
        let Some((mb, id)) = self.world.multibody_joints.get(h) else {
            return (f64::NAN, f64::NAN);
        };
        let Some(link) = mb.link(id) else {
            return (f64::NAN, f64::NAN);
        };
        let motor = link.joint.data.motors[JointAxis::AngX as usize];
        (
            f64::from(link.joint().coords()[3]),
            f64::from(motor.target_pos),
        )
    }

    /// q1 as rapier has it [rad].
    pub fn q1(&self) -> f64 {
        self.joint(self.q1).0
    }

    /// The actuator torque read from rapier: the motors' spring torques k (target − q)
    /// (exact for ForceBased motors of a multibody tree at rest), τ_q1 − τ_p1.
    pub fn actuator_torque(&self) -> f64 {
        let k = f64::from(MOTOR.0);
        let (q, t) = self.joint(self.q1);
        let (p, tp) = self.joint(self.p1);
        k * (t - q) - k * (tp - p)
    }

    /// The guide frame of rod i in W.
    pub fn guide(&self, i: usize) -> Isometry3<f64> {
        pose_to_na(self.world.bodies[self.platform].position())
            * Isometry3::translation(0.0, RODS[i].1 - PIVOT[1], 0.0)
    }

    /// Steps until q1 and the rods settle (at most `max` steps), returning the steps taken.
    pub fn settle(&mut self, max: usize) -> usize {
        let mut last = f64::NAN;
        for step in 0..max {
            self.rods.step(&mut self.world);
            let q = self.q1();
            if step > 30 && (q - last).abs() < 1e-9 {
                return step + 1;
            }
            last = q;
        }
        max
    }

    /// The world position of the end-effector relative to rod 0's base clamp.
    pub fn end_effector(&self) -> Vector3<f64> {
        pose_to_na(self.world.bodies[self.end_effector].position())
            .translation
            .vector
            - Vector3::new(0.0, RODS[0].1, 0.0)
    }
}
