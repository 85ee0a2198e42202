//! The rig's settled state against independent answers, both ways round as in the paper's
//! experiment (CZ18 §4: one measurement checks the pose problem and the load problem): the
//! rod's wrench at the flange against `rodchain::solve` of the same pose case (the scene's
//! model at n and 2n) and against Reissner and Kirchhoff rods by shooting; the pose that
//! the inextensible `thin` chain (the paper's model) and a Kirchhoff rod take under the
//! sensor's wrench as a dead load, against the pose rapier holds; the motors' torques
//! against statics (`UrdfScene::static_joint_effort`) and against virtual work of the arm's
//! own kinematics, τ = −Jᵀ·W.
#![allow(
    dead_code,
    reason = "shared by the example and the test; each uses part"
)]

use nalgebra::{Isometry3, Point3, Vector3};
use rodchain::math::Wrench;
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, TipCondition};
use rodchain_reference::kirchhoff;

use super::rig::{Rig, JOINTS};
use super::shooting::{clamped, ShotRod};

/// A wrench the flange applies to the rod's tip (W axes, moment about the tip point), by one
/// method.
#[derive(Clone, Debug)]
pub struct TipWrench {
    /// The method.
    pub name: String,
    /// The wrench.
    pub wrench: Wrench,
}

/// The rod's base frame W_from_B and tip frame W_from_T where rapier's bodies are now.
pub fn poses(rig: &Rig) -> (Isometry3<f64>, Isometry3<f64>) {
    let desc = &rig.rod().desc;
    let base = pose_to_na(rig.world.bodies[desc.base.body].position()) * desc.base.body_from_frame;
    let tip =
        pose_to_na(rig.world.bodies[rig.scene.links["flange"]].position()) * rig.flange_from_tip;
    (base, tip)
}

/// The tip wrench at the current poses by every method: the scene's last solution; `solve`
/// of the pose case, cold, with the scene's model at n and 2n (`thin` is refused for a pose
/// case: see [`tip_poses`]);
/// Reissner's extensible rod (EA; shear rigid) and Kirchhoff's inextensible one, by shooting
/// from the chain's base wrench. With `weight` false, everything without the rod's weight.
pub fn tip_wrenches(rig: &Rig, weight: bool) -> Result<Vec<TipWrench>, String> {
    let link = rig.rod();
    let (base, tip) = poses(rig);
    let gravity = if weight {
        vector_to_na(rig.world.gravity)
    } else {
        Vector3::zeros()
    };
    let mut out = Vec::new();
    if weight {
        let s = link.solution().ok_or("the rod has no solution")?;
        out.push(TipWrench {
            name: format!("scene ({}, n = {})", link.model.name(), link.segments),
            wrench: s.tip_wrench,
        });
    }
    let case = |model: ElementModel, n: usize| Problem {
        world_from_base: base,
        gravity,
        ..Problem::new(link.desc.rod, model, n, TipCondition::Pose(tip))
    };
    let mut chain_base = None;
    for (model, n) in [(link.model, link.segments), (link.model, 2 * link.segments)] {
        let s = solve(&case(model, n), &SolveParams::default(), None)
            .map_err(|e| format!("solve {} n = {n}: {e}", model.name()))?;
        chain_base.get_or_insert((s.base_wrench.force, s.base_wrench.moment));
        out.push(TipWrench {
            name: format!("solve ({}, n = {n})", model.name()),
            wrench: s.tip_wrench,
        });
    }
    let rod = link.desc.rod;
    let kr = kirchhoff::Rod::isotropic(
        rod.length,
        rod.bending_stiffness_x(),
        rod.torsional_stiffness(),
    )
    .map_err(|e| e.to_string())?;
    let (f0, m0) = chain_base.ok_or("no chain solve")?;
    for (name, kr) in [
        (
            "Reissner (EA) shooting",
            kr.with_strains(rod.axial_stiffness(), f64::INFINITY, f64::INFINITY)
                .map_err(|e| e.to_string())?,
        ),
        ("Kirchhoff shooting", kr),
    ] {
        let shot = ShotRod {
            rod: kr,
            world_from_base: base,
            weight_per_length: gravity * rod.mass_per_length(),
        };
        let (t, _) = clamped(&shot, &tip, (&f0, &m0))?;
        out.push(TipWrench {
            name: name.into(),
            wrench: Wrench::new(t.moment, t.force),
        });
    }
    Ok(out)
}

/// A tip pose by one method.
#[derive(Clone, Debug)]
pub struct TipPose {
    /// The method.
    pub name: String,
    /// W_from_T.
    pub pose: Isometry3<f64>,
}

/// The load problem (CZ18 §3.2) of the settled rig: where the tip goes under the rod's
/// weight and the wrench the sensor reads (the scene's tip wrench, as a dead load), by
/// `solve` with the inextensible `thin` model (the paper's) and with the scene's model, and
/// by Kirchhoff's rod (`solve_load`, continuation from the straight rod); first the pose
/// rapier holds.
pub fn tip_poses(rig: &Rig) -> Result<Vec<TipPose>, String> {
    let link = rig.rod();
    let s = link.solution().ok_or("the rod has no solution")?;
    let (base, tip) = poses(rig);
    let gravity = vector_to_na(rig.world.gravity);
    let mut out = vec![TipPose {
        name: "rapier (settled)".into(),
        pose: tip,
    }];
    let load = TipCondition::Load {
        wrench: s.tip_wrench,
        frame: rodchain::solve::LoadFrame::World,
    };
    for model in [ElementModel::Thin, link.model] {
        let case = Problem {
            world_from_base: base,
            gravity,
            ..Problem::new(link.desc.rod, model, link.segments, load)
        };
        let sol = solve(&case, &SolveParams::default(), None)
            .map_err(|e| format!("solve {} under the load: {e}", model.name()))?;
        out.push(TipPose {
            name: format!("solve ({}, n = {}), load", model.name(), link.segments),
            pose: sol.tip,
        });
    }
    let rod = link.desc.rod;
    let kr = kirchhoff::Rod::isotropic(
        rod.length,
        rod.bending_stiffness_x(),
        rod.torsional_stiffness(),
    )
    .map_err(|e| e.to_string())?;
    let local = |v: &Vector3<f64>| base.rotation.inverse() * v;
    let k = kirchhoff::solve_load(
        &kr,
        &local(&s.tip_wrench.force),
        &local(&s.tip_wrench.moment),
        &local(&(gravity * rod.mass_per_length())),
    )
    .map_err(|e| format!("Kirchhoff under the load: {e}"))?;
    out.push(TipPose {
        name: "Kirchhoff solve_load".into(),
        pose: base
            * Isometry3::from_parts(
                k.tip_position.into(),
                nalgebra::UnitQuaternion::from_rotation_matrix(&k.tip_rotation),
            ),
    });
    Ok(out)
}

/// The distance of two poses: |Δp| / `length` + the angle between them \[rad\].
pub fn pose_distance(a: &Isometry3<f64>, b: &Isometry3<f64>, length: f64) -> f64 {
    (a.translation.vector - b.translation.vector).norm() / length
        + (a.rotation.inverse() * b.rotation).angle()
}

/// The relative difference of two wrenches: |Δm|/|m| + |Δf|/|f| of the first.
pub fn relative(a: &Wrench, b: &Wrench) -> f64 {
    (a.moment - b.moment).norm() / b.moment.norm() + (a.force - b.force).norm() / b.force.norm()
}

/// One joint's torque three ways \[N·m\].
#[derive(Clone, Debug)]
pub struct JointTorque {
    /// The joint.
    pub joint: &'static str,
    /// The motor's torque read from rapier (`UrdfScene::joint_motor_torque`), as given.
    pub motor: f64,
    /// `UrdfScene::static_joint_effort`: statics of what the joint carries, at rapier's poses.
    pub statics: f64,
    /// −Jᵀ·W by the arm's own kinematics at rapier's joint coordinates: the links' weights
    /// and the rod's reaction on the flange.
    pub virtual_work: f64,
}

/// The joints' torques: `motor` (e.g. averaged over a settled second) against statics and
/// virtual work.
pub fn joint_torques(rig: &Rig, motor: &[f64]) -> Result<Vec<JointTorque>, String> {
    let link = rig.rod();
    let s = link.solution().ok_or("the rod has no solution")?;
    let reaction = link.tip_reaction().ok_or("no reaction")?;
    let q = rig.joint_positions();
    let vw = rig.arm.static_torques(
        &q,
        &vector_to_na(rig.world.gravity),
        &Point3::from(s.tip.translation.vector),
        &reaction.moment,
        &reaction.force,
    );
    JOINTS
        .iter()
        .zip(motor)
        .zip(vw)
        .map(|((&joint, &m), v)| {
            Ok(JointTorque {
                joint,
                motor: m,
                statics: rig
                    .scene
                    .static_joint_effort(&rig.world, &rig.rods, joint)
                    .ok_or_else(|| format!("no statics for `{joint}`"))?,
                virtual_work: v,
            })
        })
        .collect()
}
