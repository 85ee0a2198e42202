//! In rapier: a ball resting on a horizontal flexible rod (contact, not a joint) settles
//! where the cantilever with that point load puts it (the elastica of the loaded length,
//! `rodchain_reference::elastica`), and the ball's weight is the rod's contact force.

use rapier3d::prelude::*;
use rodchain::rapier::{RodContact, RodHandle, RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};
use rodchain_reference::elastica::cantilever_tip_force;

/// The rod: aluminium, 0.5 m, r = 5 mm (EI = 34.4 N·m²), weightless, along W's +x from a
/// wall at the origin.
pub(crate) fn rod() -> Rod {
    Rod {
        length: 0.5,
        section: Section::circle(0.005),
        material: Material::ALUMINIUM,
    }
}

/// Ball: radius 3 cm, 1.6 kg, at x = 0.4 m, free to move vertically only (its horizontal
/// position and rotation locked: a frictionless contact would let it roll off the slope),
/// damped to settle.
pub(crate) const BALL_RADIUS: f64 = 0.03;
pub(crate) const BALL_MASS: f64 = 1.6;
pub(crate) const BALL_X: f64 = 0.4;

/// The scene: the world, the rods, the rod and the ball; the rod collides frictionless.
pub(crate) fn scene(n: usize) -> (PhysicsWorld, Rods, RodHandle, RigidBodyHandle) {
    scene_with_friction(n, 0.0)
}

/// [`scene`] with the rod's friction coefficient `friction` (combined with the ball
/// collider's, rapier's default 0.5, by the minimum).
fn scene_with_friction(
    n: usize,
    friction: f64,
) -> (PhysicsWorld, Rods, RodHandle, RigidBodyHandle) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let ball_body = RigidBodyBuilder::dynamic()
        .translation(Vector::new(
            BALL_X as f32,
            0.0,
            (0.005 + BALL_RADIUS + 1e-3) as f32,
        ))
        .locked_axes(
            LockedAxes::TRANSLATION_LOCKED_X
                | LockedAxes::TRANSLATION_LOCKED_Y
                | LockedAxes::ROTATION_LOCKED,
        )
        .linear_damping(30.0)
        .can_sleep(false);
    let collider = ColliderBuilder::ball(BALL_RADIUS as f32).mass(BALL_MASS as f32);
    let (ball, _) = world.insert(ball_body, collider);
    // the rod's +z along W's +x: a quarter turn about y
    let base = Pose::from_parts(
        Vector::ZERO,
        Rotation::from_axis_angle(Vector::Y, std::f32::consts::FRAC_PI_2),
    );
    let mut rods = Rods::new();
    let handle = rods
        .insert(
            &mut world,
            RodLinkBuilder::free(rod(), wall)
                .base_frame(base)
                .weight(false)
                .segments(n)
                .contact(RodContact {
                    friction,
                    ..RodContact::for_section(&rod().section)
                }),
        )
        .expect("the rod is inserted");
    (world, rods, handle, ball)
}

/// The ball's centre height where the cantilever under the ball's weight holds it: the
/// contact at arc length s on the rod, its normal through the ball's centre, whose x is
/// locked; the load is the contact force along the normal with vertical part m g.
pub(crate) fn settled_height() -> (f64, f64) {
    let (ei, w) = (rod().bending_stiffness_y(), BALL_MASS * 9.81);
    let rho = BALL_RADIUS + 0.005;
    let (mut s, mut theta) = (BALL_X, 0.0_f64);
    let mut height = 0.0;
    for _ in 0..50 {
        // in the rod's frame: x_B down (W's −z), z_B along the rod (W's x)
        let p = w / theta.cos();
        let tip = cantilever_tip_force(s, ei, p * theta.cos(), -p * theta.sin()).expect("elastica");
        theta = tip.angle;
        // centre = point + ρ (sin θ, cos θ) in (x_W, z_W); its x_W is the locked BALL_X
        s += BALL_X - (tip.position.z + rho * theta.sin());
        height = -tip.position.x + rho * theta.cos();
    }
    (height, s)
}

#[test]
fn a_ball_on_a_flexible_rod_settles_where_the_loaded_cantilever_puts_it() {
    let (mut world, mut rods, handle, ball) = scene(50);
    for step in 0..600 {
        let report = rods.step(&mut world);
        assert_eq!(
            report.failed,
            0,
            "step {step}: {:?}",
            rods.get(handle).and_then(|l| l.last_error.clone())
        );
    }
    let (height, s) = settled_height();
    let z = f64::from(world.bodies[ball].translation().z);
    // f32 poses (ulp 4e-9 m here) and the tube about the rod's centreline: measured 1e-5 m
    assert!(
        (z - height).abs() < 1e-4,
        "ball at z = {z}, the cantilever puts it at {height}"
    );
    let link = rods.get(handle).expect("the rod");
    assert_eq!(link.contacts.len(), 1, "{:?}", link.contacts);
    let c = link.contacts[0];
    assert_eq!(c.body, Some(ball));
    assert!(
        (c.contact.arc_length - s).abs() < 2e-3,
        "contact at s = {}, expected {s}",
        c.contact.arc_length
    );
    // the rod carries the ball's weight: the contact force's vertical part is −m g
    let w = BALL_MASS * 9.81;
    assert!(
        (c.contact.force.z + w).abs() < 1e-3 * w,
        "contact force {:?}",
        c.contact.force
    );
    // and the wall carries it in turn
    let base = link.solution().expect("solved").base_wrench;
    assert!(
        (base.force.z - w).abs() < 1e-3 * w,
        "wall force {:?}",
        base.force
    );
}

#[test]
fn a_ball_lifted_off_the_rod_no_longer_feels_its_reaction() {
    let (mut world, mut rods, handle, ball) = scene(20);
    for _ in 0..300 {
        rods.step(&mut world);
    }
    assert_eq!(rods.get(handle).expect("the rod").contacts.len(), 1);
    assert!(
        world.bodies[ball].user_force().z > 0.0,
        "the rod holds the ball up"
    );
    // lifted 0.2 m, beyond the rod's reach (0.1·L = 5 cm); the world's colliders and broad
    // phase follow at its next step, then the rod touches nothing and pushes nothing
    let lifted = world.bodies[ball].translation() + Vector::new(0.0, 0.0, 0.2);
    world.bodies[ball].set_translation(lifted, true);
    rods.step(&mut world);
    rods.update(&mut world);
    assert!(rods.get(handle).expect("the rod").contacts.is_empty());
    assert_eq!(world.bodies[ball].user_force(), Vector::ZERO);
    assert_eq!(world.bodies[ball].user_torque(), Vector::ZERO);
}

#[test]
fn with_friction_the_balls_reaction_is_equal_and_opposite_normal_and_tangential() {
    // μ = min(0.5, the ball's 0.5): as the rod bends under the ball its material point at
    // the contact is drawn towards the wall, and friction holds it, so the contact force
    // has a tangential part; the ball (x locked as in the frictionless scene: the anchors
    // stay in W, so a ball moving along the rod would be seen as the rod slipping) feels
    // exactly the opposite of the rod's force, and the rod still carries its weight
    let (mut world, mut rods, handle, ball) = scene_with_friction(30, 0.5);
    for step in 0..600 {
        assert_eq!(
            rods.step(&mut world).failed,
            0,
            "step {step}: {:?}",
            rods.get(handle).and_then(|l| l.last_error.clone())
        );
    }
    let link = rods.get(handle).expect("the rod");
    assert_eq!(link.contacts.len(), 1, "{:?}", link.contacts);
    let c = link.contacts[0].contact;
    let w = BALL_MASS * 9.81;
    let normal = c.force.dot(&c.normal);
    let tangential = (c.force - c.normal * normal).norm();
    assert!(
        tangential > 1e-3 * w && tangential <= 0.5 * normal * (1.0 + 1e-9),
        "friction acts, within the cone: {c:?}"
    );
    // (measured 1.1 % over the weight: not settled to 1e-3 as without friction)
    assert!(
        (c.force.z + w).abs() < 2e-2 * w,
        "the rod carries the weight: {:?}",
        c.force
    );
    // equal and opposite: the ball's force is −f, its torque that of −f at the touching
    // point about its centre
    let on_ball = world.bodies[ball].user_force();
    let f = nalgebra::Vector3::new(
        f64::from(on_ball.x),
        f64::from(on_ball.y),
        f64::from(on_ball.z),
    );
    assert!((f + c.force).norm() < 1e-5 * w, "{f} vs {:?}", -c.force);
    let centre = world.bodies[ball].translation();
    let arm = c.position
        - nalgebra::Vector3::new(
            f64::from(centre.x),
            f64::from(centre.y),
            f64::from(centre.z),
        );
    let torque = world.bodies[ball].user_torque();
    let expected = arm.cross(&-c.force);
    assert!(
        (f64::from(torque.y) - expected.y).abs() < 1e-4 * w * BALL_RADIUS,
        "torque {torque:?} vs {expected}"
    );
}
