//! Riders condensed into their holders (`rodchain::rapier::Riders`, docs/coupling.md,
//! "Riders condensed into their holders"): a body one rod holds from another dynamic body
//! moves with it as one rigid body in rapier, and the rod carries the rider's weight and
//! d'Alembert inertia. Each claim against a closed form: the spinner's Newton's law for its
//! orbit, the shipped arm's shooting and statics, Newton's law on a free holder and its
//! rider under a force ramp; and a failed rod solve leaves the rider as it was.
#![cfg(feature = "urdf")]

use std::f64::consts::TAU;

use nalgebra::Vector3;
use rapier3d::prelude::{
    ColliderBuilder, PhysicsWorld, Pose, RigidBodyBuilder, RigidBodyHandle, Rotation, Vector,
};
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rapier::{is_rod_spring, Riders, RodHandle, RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};

use super::motion::scenes::spinner;
use super::scene_table::settle;

/// The spinner's steady rotation (1 rev/s and 20 rad/s) at 1/60 and 1/240 s, at
/// `rodchain simulate`'s 32 substeps × 8 sweeps: the rod's force on the payload is m ω² r
/// inwards and m g upwards within 2 %, its tangential part and the motor's torque (as a
/// force at the payload) within 2 % of the radial force. Newton's law for the measured orbit
/// is the reference; the condensed rider's load is m(g − ω × (ω × r)) from the hub's own
/// rotation over its last step, so what is left is that rate against the payload's orbital
/// rate (the example prints 6e-5 and below). At rapier's default 4 × 1 the rod's three
/// claims hold too; the motor's torque there is rapier's own: the rigid pair's joints
/// dissipate (3.1 % of the lever force at 20 rad/s and 1/60, the hub 1.8 % short of its
/// target), which the rod does not see.
#[test]
fn a_condensed_spinner_meets_newtons_law_at_both_steps() {
    for (dt, substeps, sweeps) in [
        (1.0 / 60.0, 32, 8),
        (1.0 / 240.0, 32, 8),
        (1.0 / 60.0, 4, 1),
    ] {
        for target in [TAU, 20.0] {
            let s = spinner(dt, substeps, sweeps, target, 2.0, 6.0).expect("the scene loads");
            assert_eq!(s.failed, 0, "{s:?}");
            assert!((s.omega - target).abs() < 0.02 * target, "{s:?}");
            assert!(s.radial_error().abs() <= 0.02, "{s:?}");
            assert!(s.vertical_error().abs() <= 0.02, "{s:?}");
            assert!(s.tangential_error().abs() <= 0.02, "{s:?}");
            if substeps == 32 {
                assert!(s.torque_error().abs() <= 0.02, "{s:?}");
            }
        }
    }
}

/// The shipped arm (`urdf/flexible_arm.urdf`) held at its initial targets for 10 s at 1/60,
/// rapier's default 4 × 1: the payload, a condensed rider on its elbow hub, is where a
/// Reissner rod by shooting at the run's own base pose puts it (its weight at its centre as
/// its attachment holds it) within 1e-5 m: the shooting's own error is below 1e-9 m and
/// n = 20 elements leave ~3e-6 m (`examples/coupling_cost` at 4 × 4); 5 s were not enough
/// (1.6e-5 m), rapier's arm at one sweep still swinging. The rod carries the payload's
/// weight within 1e-4 (measured 4e-5: the d'Alembert load of that residual swing, which the
/// rod rightly carries); the motors meet statics as the rigid twin's do at the same
/// settings, within twice its error and 1e-3 (rapier's Gauss–Seidel leaves both short of
/// statics at one sweep).
#[test]
fn the_arm_condensed_settles_on_its_shooting_and_its_motors_as_the_rigid_twin_at_4_by_1() {
    let scenes = settle::shipped_scenes().expect("urdf/");
    let (file, text) = scenes
        .iter()
        .find(|(f, _)| f == "flexible_arm.urdf")
        .expect("the arm");
    let dt = 1.0 / 60.0;
    let flexible = settle::settle(text, file, dt, (4, 1), 10.0, true).expect("flexible");
    assert!(flexible.bounded && flexible.failed == 0, "{flexible:?}");
    assert_eq!(flexible.used, (4, 1), "no extra substeps or sweeps");
    let tip = flexible.tip.expect("the payload on one rod");
    assert!(tip <= 1e-5, "tip vs shooting {tip:.2e} m");
    let hanging = flexible.hanging.expect("the payload is rod-held");
    assert!(hanging <= 1e-4, "rod's force vs weight {hanging:.2e}");
    let (mut w, mut rods) = (settle::world_with(dt, 4, 1), Rods::new());
    let scene = rodchain::urdf::load_str(text, file, &mut w, &mut rods, &Default::default())
        .expect("loads");
    let twin = settle::rigid_twin(text, &rods, &scene).expect("twin");
    let rigid = settle::settle(&twin, file, dt, (4, 1), 10.0, false).expect("rigid");
    let (f, r) = (
        flexible.motors.expect("motors").error,
        rigid.motors.expect("motors").error,
    );
    assert!(
        f <= 2.0 * r + 1e-3,
        "motors vs statics: {f:.2e}, rigid {r:.2e}"
    );
}

fn along_x() -> Pose {
    Pose::from_parts(
        Vector::ZERO,
        Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
    )
}

/// A free holder (1 kg) and its rider (0.5 kg) on a 0.3 m steel rod along x, no gravity,
/// no joint: the rider is condensed into the holder.
fn free_pair() -> (PhysicsWorld, Rods, RodHandle, [RigidBodyHandle; 2]) {
    let mut w = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    w.integration_parameters.dt = 1.0 / 60.0;
    let mut ball = |x: f32, m: f32| {
        w.insert(
            RigidBodyBuilder::dynamic().translation(Vector::new(x, 0.0, 0.0)),
            ColliderBuilder::ball(0.02).mass(m),
        )
        .0
    };
    let (holder, rider) = (ball(0.0, 1.0), ball(0.3, 0.5));
    let rod = Rod::new(0.3, Section::circle(4e-3), Material::STEEL);
    let mut rods = Rods::new();
    let link = rods
        .insert(
            &mut w,
            RodLinkBuilder::clamp(rod, holder, rider)
                .base_frame(along_x())
                .segments(20),
        )
        .expect("rod");
    (w, rods, link, [holder, rider])
}

/// Newton's law on holder + rider: the holder pulled along −x by F(t) = F₀ min(t/T, 1)
/// (F₀ = 0.6 N, T = 1 s; through both centres of mass, so the pair only translates). The
/// pair's momentum changes by F·dt a step, to f32 (1e-4 of it: rapier's velocities carry
/// ulp(0.4 m/s) = 3e-8); and the rod pulls the rider with its share of the push,
/// m_R F/(m_H + m_R), the rider's inertia and nothing else. The load's acceleration is the
/// holder's from its last two steps' poses, one step late: on the ramp it is short by
/// m_R ΔF/M, ΔF = F₀ dt/T a step (allowed 1.5 times, plus the f32 positions' second
/// difference, ulp(0.5 m)/dt² = 2e-4 m/s², 5e-4 of F/M); after the ramp exact to that.
#[test]
fn newtons_law_holds_on_a_free_holder_and_its_rider_under_a_force_ramp() {
    let (mut w, mut rods, link, [holder, rider]) = free_pair();
    let dt = 1.0 / 60.0;
    let (f0, ramp) = (0.6, 1.0);
    let mass = |w: &PhysicsWorld, h: RigidBodyHandle| f64::from(w.bodies[h].mass());
    let total = mass(&w, holder) + mass(&w, rider);
    let momentum = |w: &PhysicsWorld| {
        [holder, rider]
            .iter()
            .map(|h| vector_to_na(w.bodies[*h].linvel()) * mass(w, *h))
            .sum::<Vector3<f64>>()
    };
    for step in 1..=90 {
        let f = f0 * (step as f64 * dt / ramp).min(1.0);
        let before = momentum(&w);
        let report = rods.update(&mut w);
        assert_eq!(report.failed, 0, "step {step}");
        w.bodies[holder].add_force(Vector::new(-f as f32, 0.0, 0.0), true);
        w.step();
        let rate = (momentum(&w) - before) / dt;
        let expected = Vector3::new(-f, 0.0, 0.0);
        assert!(
            (rate - expected).norm() <= 1e-4 * f0,
            "step {step}: dP/dt {rate:?} against F {expected:?}"
        );
        let l = rods.get(link).expect("link");
        assert!(l.condensed(), "the rider is condensed");
        let pull = -l.tip_reaction().expect("solved").force.x;
        let share = 0.5 * f / total;
        let lag = if step as f64 * dt <= ramp + 2.0 * dt {
            1.5 * 0.5 * f0 * dt / (ramp * total)
        } else {
            0.0
        };
        let tolerance = lag + 5e-4 * 0.5 * f0 / total;
        if step > 3 {
            assert!(
                (pull - share).abs() <= tolerance,
                "step {step}: the rod pulls the rider with {pull:.6} N, its share {share:.6} N"
            );
        }
    }
    // one fixed joint between the two, no springs
    let joints: Vec<_> = w.impulse_joints.attached_joints(rider).collect();
    assert_eq!(joints.len(), 1);
    assert!(joints.iter().all(|(_, _, _, j)| is_rod_spring(j)));
    // the springs of old on request
    rods.riders = Riders::Springs;
    rods.step(&mut w);
    assert!(!rods.get(link).expect("link").condensed());
}

/// A failed rod solve keeps the rider's last joint frame and leaves the rider where it was
/// (the last good state): with no Newton iteration allowed, a holder turned by 0.2 rad in
/// one step (a centripetal load of m ω² r = 22 N on the rider) cannot be solved; the next
/// update with the budget back recovers and moves the joint's frame.
#[test]
fn a_failed_rod_solve_leaves_the_rider_and_its_joint_as_they_were() {
    let (mut w, mut rods, link, [holder, rider]) = free_pair();
    for _ in 0..5 {
        rods.step(&mut w);
    }
    let frame = |w: &PhysicsWorld| {
        let (_, _, _, j) = w
            .impulse_joints
            .attached_joints(rider)
            .next()
            .expect("the rider's joint");
        pose_to_na(&j.data.local_frame1)
    };
    let (frame_before, rider_before) = (frame(&w), pose_to_na(w.bodies[rider].position()));
    let turned =
        pose_to_na(w.bodies[holder].position()) * nalgebra::Isometry3::rotation(Vector3::z() * 0.2);
    w.bodies[holder].set_position(rodchain::rapier::convert::na_to_pose(&turned), true);
    (rods.iteration_budget, rods.recovery_budget) = (0, 0);
    let report = rods.update(&mut w);
    assert_eq!(report.failed, 1, "{report:?}");
    assert!(rods.get(link).expect("link").last_error.is_some());
    assert_eq!(frame(&w), frame_before, "the joint's frame kept");
    assert_eq!(
        pose_to_na(w.bodies[rider].position()),
        rider_before,
        "the rider not moved"
    );
    (rods.iteration_budget, rods.recovery_budget) = (30, 400);
    let report = rods.update(&mut w);
    assert_eq!(report.failed, 0, "{report:?}");
    assert_ne!(frame(&w), frame_before, "the frame follows the new solve");
}
