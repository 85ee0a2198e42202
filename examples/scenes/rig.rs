//! The glass-fibre rig (`urdf/glass_fiber_rig.urdf`) as a running scene: the world, the arm's
//! own kinematics from the file, the path of the rod's tip, the motor targets by inverse
//! kinematics with the static feed-forward, and the flange sensor's reading.
//!
//! Frames: W the world (the floor's frame), B the rod's base frame on the stand, T the rod's
//! tip frame (its z the rod's tangent, pointing into the clamp), F the flange link's frame,
//! S the sensor's frame (on its tool face, z along the flange normal).
#![allow(
    dead_code,
    reason = "shared by the example and the test; each uses part"
)]

use std::f64::consts::{PI, TAU};
use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::math::Wrench;
use rodchain::rapier::convert::pose_to_na;
use rodchain::rapier::{RodLink, Rods, StepReport};
use rodchain::urdf::{insert, parse, UrdfDescription, UrdfLoadOptions, UrdfScene};
use rodchain_reference::kirchhoff;

use super::serial_arm::{urdf_pose, SerialArm};

/// The scene file, relative to the crate's root.
pub const FILE: &str = "urdf/glass_fiber_rig.urdf";
/// The arm's joints, base first.
pub const JOINTS: [&str; 6] = ["a1", "a2", "a3", "a4", "a5", "a6"];
/// The path: each leg's duration \[s\], from the load pose through P1, P2 to P3, then held.
pub const LEG_SECONDS: f64 = 1.5;
/// How long P3 is held \[s\]: the controller's integral term settles in about 2 s.
pub const HOLD_SECONDS: f64 = 4.0;
/// The settled readings are averaged over the hold's last seconds \[s\] (as the paper
/// averaged its sensor's readings: eq. (23)'s footnote).
pub const AVERAGE_SECONDS: f64 = 2.0;

/// The wrench of CZ18 eq. (23) that the paper's method predicts for its rig, F_p:
/// (moment \[N·m\], force \[N\]).
pub const PAPER_PREDICTED: ([f64; 3], [f64; 3]) = ([0.089, 0.003, -0.030], [-0.423, -0.379, 0.271]);
/// The wrench the paper's sensor measured, F_m (eq. 23, mean over an interval).
pub const PAPER_MEASURED: ([f64; 3], [f64; 3]) = ([0.085, -0.002, -0.022], [-0.472, -0.385, 0.334]);

/// The rig in a world.
pub struct Rig {
    /// The rapier world.
    pub world: PhysicsWorld,
    /// The rod.
    pub rods: Rods,
    /// What the loader handed back.
    pub scene: UrdfScene,
    /// The parsed file.
    pub description: UrdfDescription,
    /// The arm from `floor` to `flange`, from the file's joints.
    pub arm: SerialArm,
    /// F_from_T: the clamp's tip frame on the flange (`<rodchain:tip xyz rpy>`).
    pub flange_from_tip: Isometry3<f64>,
    /// F_from_S: the sensor's frame on the flange (joint `ft_sensor_mount`).
    pub flange_from_sensor: Isometry3<f64>,
    /// W_from_B: the rod's base frame (joint `rod_clamp`).
    pub world_from_base: Isometry3<f64>,
    /// The motors' stiffness k \[N·m/rad\], in [`JOINTS`] order.
    pub stiffness: [f64; 6],
    /// The joint coordinates last commanded.
    pub q: Vec<f64>,
    /// The controller's integral term per joint \[rad\]: the targets' offset that removes
    /// the joints' steady error (rapier's ForceBased motors are about 4 % softer than their
    /// nominal k at 60 Hz, so the feed-forward τ/k alone leaves the arm 2e-4 rad low).
    pub integral: Vec<f64>,
}

/// The integral action's time constant \[s\].
pub const INTEGRAL_SECONDS: f64 = 0.3;

/// A world with gravity −z and `sweeps` Gauss–Seidel sweeps in each of 32 substeps.
pub fn world(dt: f64, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

fn joint_origin(description: &UrdfDescription, name: &str) -> Result<Isometry3<f64>, String> {
    description
        .robot()
        .joints
        .iter()
        .find(|j| j.name == name)
        .map(|j| urdf_pose(&j.origin))
        .ok_or_else(|| format!("{FILE}: no joint `{name}`"))
}

impl Rig {
    /// Loads the shipped file into a world with time step `dt` and `sweeps` sweeps.
    pub fn load(dt: f64, sweeps: usize) -> Result<Self, String> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{FILE}: {e}"))?;
        let description = parse(&text, FILE).map_err(|e| e.to_string())?;
        let (mut world, mut rods) = (world(dt, sweeps), Rods::new());
        let scene = insert(
            description.clone(),
            &mut world,
            &mut rods,
            &UrdfLoadOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        let arm = SerialArm::from_robot(description.robot(), "floor", "flange")?;
        let ext = description.extension();
        let flange_from_tip = ext
            .flexible
            .first()
            .and_then(|f| f.tip.as_ref())
            .map(|t| t.link_from_frame)
            .ok_or("the rod's <rodchain:tip>")?;
        let mut stiffness = [0.0; 6];
        for (k, joint) in stiffness.iter_mut().zip(JOINTS) {
            *k = ext
                .motors
                .iter()
                .find(|m| m.joint == joint)
                .map(|m| m.stiffness)
                .ok_or_else(|| format!("no motor on `{joint}`"))?;
        }
        Ok(Self {
            flange_from_sensor: joint_origin(&description, "ft_sensor_mount")?,
            world_from_base: joint_origin(&description, "rod_clamp")?,
            world,
            rods,
            scene,
            description,
            arm,
            flange_from_tip,
            stiffness,
            q: vec![0.0; 6],
            integral: vec![0.0; 6],
        })
    }

    /// The rod's link.
    pub fn rod(&self) -> &RodLink {
        self.rods.by_name("rod").expect("the rig's rod")
    }

    /// W_from_T at joint coordinates `q`, by the arm's own kinematics.
    pub fn tip_at(&self, q: &[f64]) -> Isometry3<f64> {
        self.arm.end_pose(q) * self.flange_from_tip
    }

    /// The tip frame's pose in W that the paper's wrench implies: where a weightless
    /// Kirchhoff rod's tip goes under the predicted wrench F_p applied to it (read in B's axes,
    /// moment about the tip; the paper gives its experiment's wrench but neither the pose nor
    /// the sensor's axes).
    pub fn paper_pose(&self) -> Result<Isometry3<f64>, String> {
        let rod = self.rod().desc.rod;
        let kr = kirchhoff::Rod::isotropic(
            rod.length,
            rod.bending_stiffness_x(),
            rod.torsional_stiffness(),
        )
        .map_err(|e| e.to_string())?;
        let (m, f) = PAPER_PREDICTED;
        let paper =
            kirchhoff::solve_load(&kr, &Vector3::from(f), &Vector3::from(m), &Vector3::zeros())
                .map_err(|e| format!("the paper's pose: {e}"))?;
        Ok(self.world_from_base
            * Isometry3::from_parts(
                Translation3::from(paper.tip_position),
                UnitQuaternion::from_rotation_matrix(&paper.tip_rotation),
            ))
    }

    /// The path's waypoints in joint coordinates: P0, the load pose (zero coordinates: a
    /// planar 90° bend); P1, the arm turned about a1 by 0.4 rad and its elbow lowered by
    /// 0.25 rad, carrying the tip 0.23 m sideways and 0.14 m down, turning its tangent by
    /// 0.4 rad and tilting it down by 0.25 rad (the rod bends about both axes and twists);
    /// P2, the flange rolled by −0.7 rad about its normal, the rod's tangent at the tip
    /// (twist); P3, the
    /// paper's pose ([`Rig::paper_pose`]) by inverse kinematics, with the wrist solution
    /// a5 > 0 (a4 = 1.44, a5 = 1.62, a6 = 1.45 rad): the other, (a4 − π, −a5, a6 − π), takes
    /// the rod to another equilibrium with the same tip pose, a different shape and wrench
    /// (a clamped rod's pose does not fix its equilibrium), which `solve` from the straight
    /// rod does not find.
    pub fn waypoints(&self) -> Result<[Vec<f64>; 4], String> {
        self.waypoints_with(false)
    }

    /// [`Rig::waypoints`], or with `other_wrist` the wrist's other solution at P3.
    pub fn waypoints_with(&self, other_wrist: bool) -> Result<[Vec<f64>; 4], String> {
        let p0 = vec![0.0; 6];
        let p1 = vec![0.4, 0.0, 0.25, 0.0, 0.0, 0.0];
        let p2 = vec![0.4, 0.0, 0.25, 0.0, 0.0, -0.7];
        let flange = self.paper_pose()? * self.flange_from_tip.inverse();
        // follow the straight line in SE(3) from P2's flange pose, to stay on one branch
        let from = self.arm.end_pose(&p2);
        let mut q = p2.clone();
        for k in 1..=20 {
            let s = f64::from(k) / 20.0;
            let pose = Isometry3::from_parts(
                Translation3::from(from.translation.vector.lerp(&flange.translation.vector, s)),
                from.rotation.slerp(&flange.rotation, s),
            );
            q = self.arm.inverse(&pose, &q)?;
        }
        // the spherical wrist's other solution; keep the one with a5 > 0 (see above)
        let wrap = |a: f64| (a + PI).rem_euclid(TAU) - PI;
        let p3 = if (q[4] > 0.0) != other_wrist {
            q
        } else {
            vec![q[0], q[1], q[2], wrap(q[3] + PI), -q[4], wrap(q[5] + PI)]
        };
        Ok([p0, p1, p2, p3])
    }

    /// The joint coordinates at time `t` \[s\]: each leg from one waypoint to the next a
    /// smooth step (3s² − 2s³) in joint space, as an industrial arm moves point to point; then
    /// P3 held.
    pub fn path(waypoints: &[Vec<f64>; 4], t: f64) -> Vec<f64> {
        let leg = ((t / LEG_SECONDS).floor().max(0.0) as usize).min(3);
        if leg >= 3 {
            return waypoints[3].clone();
        }
        let s = (t / LEG_SECONDS - leg as f64).clamp(0.0, 1.0);
        let s = s * s * (3.0 - 2.0 * s);
        waypoints[leg]
            .iter()
            .zip(&waypoints[leg + 1])
            .map(|(a, b)| a + (b - a) * s)
            .collect()
    }

    /// The motor targets that hold the arm at joint coordinates `q`: q plus the feed-forward
    /// τ/k of the static torques there (the links' weights, and the rod's reaction on the
    /// flange as the sensor reads it now), so that the arm does not sag under them.
    pub fn targets_for(&self, q: &[f64]) -> Vec<f64> {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let (point, reaction) = match (self.rod().solution(), self.rod().tip_reaction()) {
            (Some(s), Some(w)) => (Point3::from(s.tip.translation.vector), w),
            _ => (
                Point3::from(self.tip_at(q).translation.vector),
                Wrench::default(),
            ),
        };
        let tau = self
            .arm
            .static_torques(q, &g, &point, &reaction.moment, &reaction.force);
        q.iter()
            .zip(&tau)
            .zip(&self.stiffness)
            .map(|((q, t), k)| q + t / k)
            .collect()
    }

    /// Sets the motors to hold the arm at `q` (with the feed-forward and the integral term,
    /// which integrates the joints' error q − q_rapier with the time constant
    /// [`INTEGRAL_SECONDS`]) and steps the world.
    pub fn step_to(&mut self, q: &[f64]) -> Result<StepReport, String> {
        self.q = q.to_vec();
        let gain = f64::from(self.world.integration_parameters.dt) / INTEGRAL_SECONDS;
        let measured = self.joint_positions();
        for ((i, m), want) in self.integral.iter_mut().zip(&measured).zip(q) {
            *i += gain * (want - m);
        }
        let targets: Vec<f64> = self
            .targets_for(q)
            .iter()
            .zip(&self.integral)
            .map(|(t, i)| t + i)
            .collect();
        for (joint, target) in JOINTS.iter().zip(targets) {
            self.scene
                .set_joint_target(&mut self.world, joint, target)
                .map_err(|e| e.to_string())?;
        }
        Ok(self.rods.step(&mut self.world))
    }

    /// W_from_S, the sensor frame where the flange body is now.
    pub fn world_from_sensor(&self) -> Isometry3<f64> {
        pose_to_na(self.world.bodies[self.scene.links["flange"]].position())
            * self.flange_from_sensor
    }

    /// What the sensor reads: the wrench the rod applies to the flange, in S's axes, moment
    /// about S's origin.
    pub fn sensor(&self) -> Option<Wrench> {
        let s = self.rod().solution()?;
        let w = self.rod().tip_reaction()?;
        let sensor = self.world_from_sensor();
        let lever = s.tip.translation.vector - sensor.translation.vector;
        let moment = w.moment + lever.cross(&w.force);
        Some(Wrench::new(
            sensor.rotation.inverse() * moment,
            sensor.rotation.inverse() * w.force,
        ))
    }

    /// The arm drawn as a polyline through its links' frames as rapier has them (the joints,
    /// base first) to the rod's tip.
    pub fn arm_polyline(&self) -> Vec<Point3<f64>> {
        let mut points = vec![Point3::origin()];
        for link in ["column", "upper_arm", "elbow", "forearm", "wrist", "flange"] {
            let p = pose_to_na(self.world.bodies[self.scene.links[link]].position());
            points.push(Point3::from(p.translation.vector));
        }
        let tip = pose_to_na(self.world.bodies[self.scene.links["flange"]].position())
            * self.flange_from_tip;
        points.push(Point3::from(tip.translation.vector));
        points
    }

    /// The arm's joint coordinates as rapier has them.
    pub fn joint_positions(&self) -> Vec<f64> {
        JOINTS
            .iter()
            .map(|j| {
                self.scene
                    .joint_position(&self.world, j)
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// The motors' torques in the last step of `report` (on the child link, about the axis).
    pub fn motor_torques(&self, report: &StepReport) -> Vec<f64> {
        JOINTS
            .iter()
            .map(|j| {
                self.scene
                    .joint_motor_effort(&self.world, j, report.substep_dt)
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }
}
