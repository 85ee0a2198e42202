//! A stiff rod in high tension between two light motor-driven bodies: both ends on revolute
//! arms, so that no point decouples the springs' rows in the bodies' inverse mass and
//! rapier's joints carry the rod's load (`docs/coupling.md`, "Rods between jointed bodies").
//!
//! `urdf/two_arms.urdf`: two 0.3 kg arms on revolute position motors
//! (k = 50 N·m/rad) 0.3 m apart, a 0.3 m glass-fibre rod (EA/L ≈ 590 kN/m) clamped to both
//! arm tips; targets ∓0.6 rad pull the arms apart and the rod carries ~300 N. Driven by step
//! targets and ramps, at 60 and 240 Hz, with the arms' masses scaled over two decades, at
//! `rodchain simulate`'s 32 substeps × 8 sweeps: every run stays bounded, every rod step
//! converges, and the settled state is statics: each motor's torque (rapier's impulse) equals
//! the motor law k·(target − q) and the moment of the rod's end wrench and the arm's weight
//! about the joint axis, within 1e-3.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::PhysicsWorld;
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions, UrdfScene};

const STIFFNESS: f64 = 50.0;
const TARGETS: [(&str, f64); 2] = [("q1", -0.6), ("q2", 0.6)];

/// The scene with both arms' masses and inertias scaled by `factor`.
fn scene_text(factor: f64) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/two_arms.urdf");
    let text = std::fs::read_to_string(path).expect("the scene");
    let arm =
        r#"<mass value="0.3"/><inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="1e-4"/>"#;
    assert_eq!(text.matches(arm).count(), 2, "both arms' inertials");
    text.replace(
        arm,
        &format!(
            r#"<mass value="{}"/><inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/>"#,
            0.3 * factor,
            3e-4 * factor,
            3e-4 * factor,
            1e-4 * factor
        ),
    )
}

/// The moment about a joint's axis of the loads on its arm at rest: the rod's end wrench
/// (the negated wrench the rod's end feels, force at the attachment point, moment about it)
/// and the arm's weight; the motor balances it, so statics gives the motor −(this).
fn load_moment(
    w: &PhysicsWorld,
    scene: &UrdfScene,
    rods: &Rods,
    joint: &str,
    arm: &str,
    pivot: Vector3<f64>,
) -> f64 {
    let (_, link) = rods.iter().next().expect("the rod");
    let s = link.solution().expect("a solution");
    let (wrench, point) = if joint == "q1" {
        (
            &s.base_wrench,
            s.shape.first().copied().unwrap_or_else(Point3::origin),
        )
    } else {
        (&s.tip_wrench, Point3::from(s.tip.translation.vector))
    };
    // the arm's own mass (rapier's includes the rod's lumped half, whose weight the rod carries)
    let (mass, com) = rods.own_mass(w, scene.links[arm]).expect("the arm");
    let weight = vector_to_na(w.gravity) * mass;
    let com = com.coords;
    let axis = Vector3::y();
    let rod = -wrench.moment + (point.coords - pivot).cross(&-wrench.force);
    axis.dot(&(rod + (com - pivot).cross(&weight)))
}

/// Runs the scene and checks it; `ramp` reaches the targets linearly in 2 s.
fn check(factor: f64, dt: f64, ramp: bool, seconds: f64) {
    let what = format!(
        "arms ×{factor}, dt {dt:.5}, {}",
        if ramp { "ramp" } else { "step" }
    );
    let mut w = crate::simulate_world(dt);
    let mut rods = Rods::new();
    let scene = load_str(
        &scene_text(factor),
        "two_arms.urdf",
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{what}: {e}"));
    let steps = (seconds / dt).round() as usize;
    let mut tensions = Vec::with_capacity(steps);
    let mut last_substep_dt = dt;
    for step in 0..steps {
        let t = step as f64 * dt;
        for (joint, target) in TARGETS {
            let value = if ramp {
                target * (t / 2.0).min(1.0)
            } else {
                target
            };
            scene
                .set_joint_target(&mut w, joint, value)
                .expect("a motor");
        }
        let report = rods.step(&mut w);
        assert_eq!(report.failed, 0, "{what}: a rod step failed at step {step}");
        last_substep_dt = report.substep_dt;
        let (_, link) = rods.iter().next().expect("the rod");
        let s = link.solution().expect("a solution");
        let tension = s.tip_wrench.force.norm();
        assert!(
            tension.is_finite() && tension < 1e3,
            "{what}: step {step}: {tension} N"
        );
        tensions.push(s.tip_wrench.force.x);
        for arm in ["arm1", "arm2"] {
            let p = vector_to_na(w.bodies[scene.links[arm]].translation());
            assert!(p.norm() < 1.0, "{what}: step {step}: {arm} at {p:?}");
        }
    }
    // settled: the tension steady over the last second, then statics
    let last: Vec<f64> = tensions[steps - (1.0 / dt) as usize..].to_vec();
    let (lo, hi) = last
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    assert!(hi - lo < 1e-3 * hi.abs(), "{what}: tension {lo}..{hi} N");
    for ((joint, target), (arm, pivot)) in TARGETS.iter().zip([
        ("arm1", Vector3::zeros()),
        ("arm2", Vector3::new(0.3, 0.0, 0.0)),
    ]) {
        let q = scene.joint_position(&w, joint).expect("a position");
        let motor = scene
            .joint_motor_effort(&w, joint, last_substep_dt)
            .expect("a torque");
        let law = STIFFNESS * (target - q);
        let statics = -load_moment(&w, &scene, &rods, joint, arm, pivot);
        assert!(
            law.abs() > 25.0,
            "{what}: {joint}: the motor carries {law} N·m"
        );
        for (name, reference) in [("the motor law", law), ("statics", statics)] {
            assert!(
                (motor - reference).abs() < 1e-3 * reference.abs(),
                "{what}: {joint}: motor {motor} N·m, {name} {reference} N·m (q = {q})"
            );
        }
    }
}

#[test]
fn taut_rod_between_motor_arms_step_targets_at_60_hz() {
    check(1.0, 1.0 / 60.0, false, 5.0);
}

#[test]
fn taut_rod_between_motor_arms_ramps_at_60_hz() {
    check(1.0, 1.0 / 60.0, true, 6.0);
}

#[test]
fn taut_rod_between_motor_arms_step_targets_and_ramps_at_240_hz() {
    check(1.0, 1.0 / 240.0, false, 4.0);
    check(1.0, 1.0 / 240.0, true, 5.0);
}

#[test]
fn taut_rod_between_motor_arms_over_two_decades_of_arm_mass() {
    for factor in [0.1, 10.0] {
        check(factor, 1.0 / 60.0, false, 6.0);
        check(factor, 1.0 / 240.0, true, 5.0);
    }
}
