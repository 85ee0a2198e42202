//! Joint limits, a sleeping world and large time steps (issue 17, item 7): an elbow driven
//! beyond its limit beside a rod settles; a motor whose target moves keeps its bodies awake
//! whatever dt; dt up to 0.1 s either settles on the statics of dt = 1/60 or is refused at
//! load, naming the largest dt that would work.
#![cfg(feature = "urdf")]

use std::path::Path;

use crate::motion::scenes::joint_limit;
use rapier3d::prelude::{PhysicsWorld, RigidBodyActivation};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, load_str, UrdfLoadOptions, UrdfScene};

/// `urdf/NAME` in a world as `rodchain simulate` makes it (gravity −z, 32 × 8).
fn shipped(name: &str, dt: f64) -> Result<(PhysicsWorld, Rods, UrdfScene), String> {
    let mut world = crate::simulate_world(dt);
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(name);
    let scene = load(&path, &mut world, &mut rods, &UrdfLoadOptions::default())
        .map_err(|e| e.to_string())?;
    Ok((world, rods, scene))
}

/// At dt = 0.5 s, at least rapier's `time_until_sleep` (0.5 s), a body at rest passes
/// rapier's sleep check in one step, before its motor acts: `urdf/cantilever_arm.urdf`'s
/// arm, its shoulder ramped from 0 to 0.5 rad over 5 s, slept from the second step at
/// 0.0587 rad while every rod step converged on the frozen pose. Kept awake
/// (`StepReport::kept_awake`), the arm follows the ramp: each step it turns by the target's
/// 0.05 rad to 2e-3 (its motor, k = 200 N·m/rad, carries a load that changes by cos 0.05
/// between steps: 1e-4 rad of offset), and after the ramp it rests near where the motor's
/// law k·(q − target) carries the static torque of the arm, its rod and the rod's load
/// (`static_joint_effort`); then rapier may put it to sleep.
#[test]
fn a_motor_whose_target_moves_keeps_its_bodies_awake_at_large_steps() {
    let dt = 0.5;
    let (mut w, mut rods, scene) = shipped("cantilever_arm.urdf", dt).expect("loads");
    let (k, ramp) = (200.0, 0.5);
    let mut last = scene.joint_position(&w, "shoulder").expect("a shoulder");
    for step in 1..=16 {
        let target = ramp * (step as f64 * dt / 5.0).min(1.0);
        scene
            .set_joint_target(&mut w, "shoulder", target)
            .expect("a motor");
        let r = rods.step(&mut w);
        assert_eq!(r.failed, 0, "step {step}: {r:?}");
        let q = scene.joint_position(&w, "shoulder").expect("a shoulder");
        if (2..=10).contains(&step) {
            assert!(r.kept_awake >= 1, "step {step}: {r:?}");
            assert!(
                ((q - last) - 0.05).abs() < 2e-3,
                "step {step}: the arm turned by {} for a target step of 0.05",
                q - last
            );
        }
        last = q;
    }
    // at rest past the ramp: the motor's offset k·(q − target) carries the static torque
    // (0.876 N·m: 4.4e-3 rad) and, at this dt, 3.2e-3 rad more (1.52 N·m awake or asleep,
    // the same run kept from sleeping: a large-step error beyond this check's 0.1 s; at
    // dt = 0.1 the arm rests at 0.5045, statics 0.5044)
    let q = scene.joint_position(&w, "shoulder").expect("a shoulder");
    let statics = scene
        .static_joint_effort(&w, &rods, "shoulder")
        .expect("statics");
    let rest = ramp + statics.abs() / k;
    assert!(
        q >= rest - 1e-3 && q - rest < 4e-3,
        "the arm rests at {q} rad; statics puts it at {rest}"
    );
}

/// The shipped arm's payload hangs on its forearm alone: k = 3EI/L³ = 950.9 N/m on
/// m = 0.5153 kg (its 0.5 kg and half the tube, lumped) gives ω = 42.96 rad/s, and ω·dt ≤ 2
/// allows dt ≤ 0.0466 s. Loaded at dt = 0.05 or 0.1 it is refused, the message naming the
/// payload and that dt; at 1/30 it loads. (At 32 × 8 its tip is 8.5e-5 m from the shooting
/// at 0.05 and 2.5e-4 m at 0.1, 3 and 9 times its 2.8e-5 at 1/60; 5.9e-5 at 1/30:
/// `examples/large_steps.rs`.)
#[test]
fn a_time_step_too_large_for_a_rod_held_payload_is_refused_at_load() {
    for dt in [0.05, 0.1] {
        let e = shipped("flexible_arm.urdf", dt).err().expect("refused");
        assert!(e.contains("link `payload`"), "{e}");
        assert!(
            e.contains("the largest dt that would work is 0.0466 s"),
            "{e}"
        );
    }
    assert!(shipped("flexible_arm.urdf", 1.0 / 30.0).is_ok());
}

/// A light payload's mode is faster than 1/60 resolves by ω·dt ≤ 2 (the arm's payload at
/// 5 g: ω = √(950.9 / 0.0203) = 216 rad/s, ω·dt = 3.6), and it settles there (the envelope's
/// 5 g rows): 1/60 is never refused; 1/30 is, naming 1/60.
#[test]
fn the_reference_step_is_never_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/flexible_arm.urdf");
    let text = std::fs::read_to_string(path).expect("the shipped arm");
    let light = text.replace(
        r#"<mass value="0.5"/>
      <inertia ixx="1.8e-4""#,
        r#"<mass value="0.005"/>
      <inertia ixx="1.8e-6""#,
    );
    assert_ne!(light, text, "the payload's mass was not replaced");
    let load_at = |dt: f64| {
        let mut world = PhysicsWorld::default();
        world.integration_parameters.dt = dt as f32;
        load_str(
            &light,
            "light",
            &mut world,
            &mut Rods::new(),
            &UrdfLoadOptions::default(),
        )
        .map(|_| ())
        .map_err(|e| e.to_string())
    };
    assert!(load_at(1.0 / 60.0).is_ok());
    let e = load_at(1.0 / 30.0).expect_err("refused at 1/30");
    assert!(
        e.contains("the largest dt that would work is 0.0167 s"),
        "{e}"
    );
}

/// The cantilever arm's rod has a free tip: no body rests on rods alone, and dt = 0.1 loads.
/// Settled there for 5 s at a target of 0.5 rad (kept awake, as the per-scene table runs,
/// since rapier zeroes a sleeping motor's impulse), its motor's torque meets the static
/// torque of the arm, its rod and the rod's load (`static_joint_effort`) to 1e-5 of it (the
/// table reads 1.3e-7 at 0.1 as at 1/60, at the initial target). Its angle does not meet
/// the motor's law exactly: q − target = 4.54e-3 rad where τ_static/k = 4.39e-3, rapier's
/// ForceBased motor resting off its law by a part that grows as dt² (3.2e-3 rad at
/// dt = 0.5), asserted here to 3e-4 rad.
#[test]
fn a_scene_without_rod_held_bodies_loads_and_settles_at_a_tenth_of_a_second() {
    let (mut w, mut rods, scene) = shipped("cantilever_arm.urdf", 0.1).expect("loads at 0.1");
    for (_, body) in w.bodies.iter_mut() {
        *body.activation_mut() = RigidBodyActivation::cannot_sleep();
    }
    let target = 0.5;
    scene
        .set_joint_target(&mut w, "shoulder", target)
        .expect("a motor");
    let mut substep_dt = 0.1;
    for _ in 0..50 {
        let r = rods.step(&mut w);
        assert_eq!(r.failed, 0);
        substep_dt = r.substep_dt;
    }
    let statics = scene
        .static_joint_effort(&w, &rods, "shoulder")
        .expect("statics");
    let torque = scene
        .joint_motor_effort(&w, "shoulder", substep_dt)
        .expect("a motor");
    assert!(
        (torque - statics).abs() < 1e-5 * statics.abs(),
        "motor {torque} N·m, statics {statics} N·m"
    );
    let q = scene.joint_position(&w, "shoulder").expect("a shoulder");
    let rest = target + statics.abs() / 200.0;
    assert!(
        (q - rest).abs() < 3e-4,
        "q = {q}, the motor law's rest {rest}"
    );
}

/// Issue 17: an elbow driven beyond its limit beside a rod settles. Its target (3.0 rad,
/// limit 2.5) is held at the limit (`rodchain::urdf::within_limits`): rapier enables a
/// limit's row only in a substep that starts past it, so a motor preloaded beyond it
/// chattered (±1.6 N on the 4.9 N payload, the elbow hub bouncing; the rigid arm as well
/// while awake). Over the last 100 steps of 10 s: the force's load-bearing part (across the
/// rod's tip tangent) is steady to 1e-3 of the payload's weight (measured 3.9e-4, 1.8e-4)
/// and its mean across the tangent is the weight's to 1e-3 (statics: the rod alone holds the
/// payload; measured 1.5e-4, 6.7e-5). The axial part carries the f32 noise of the poses,
/// EA/L·ulp(0.3 m) = 0.18 N (3.6 % of the weight; `docs/coupling.md`, Limits): its mean
/// bias is within 2 of those (measured 0.79, 0.29). The elbow sits within 1e-2 rad of its
/// limit (the motor's k = 400 N·m/rad carries the forearm's 1.8 N·m there: 4.5e-3 rad) and
/// still to 1e-5 rad. Set beyond the limit on rapier's joint directly, the same run swings
/// by 0.3 of the weight: the assertions are not met without the hold.
#[test]
fn an_elbow_held_at_its_limit_beside_a_rod_settles() {
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let j = joint_limit(dt, 32, 8, 10.0, true).expect("the scene loads");
        assert_eq!(j.failed, 0, "dt = {dt}: {j:?}");
        assert!(j.transverse_swing < 1e-3 * j.weight, "dt = {dt}: {j:?}");
        assert!(j.weight_error_across < 1e-3, "dt = {dt}: {j:?}");
        assert!(j.axial_bias < 2.0 * j.axial_noise, "dt = {dt}: {j:?}");
        assert!(
            j.elbow < j.limit && j.limit - j.elbow < 1e-2,
            "dt = {dt}: {j:?}"
        );
        assert!(j.elbow_swing < 1e-5, "dt = {dt}: {j:?}");
    }
    let chatter = joint_limit(1.0 / 60.0, 32, 8, 10.0, false).expect("the scene loads");
    assert!(
        chatter.transverse_swing > 0.1 * chatter.weight,
        "{chatter:?}"
    );
}
