//! The contact scene `urdf/contact_finger.urdf` (run by `examples/contact_finger.rs`): a
//! flexible finger on a revolute knuckle pressed onto a table and lifted, over and over,
//! without a failed rod step; while it presses, the table holds the finger's tube on its
//! top and pushes it up, and a finger lifted clear of the table touches nothing.

use std::path::Path;

use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfLoadOptions};

/// The finger's contact radius \[m\] (its `<collision>` cylinder).
const RADIUS: f64 = 0.0015;

/// What `steps` steps of the pressing cycle did.
#[derive(Debug, Default)]
struct Run {
    failed: usize,
    in_contact: usize,
    /// The lowest centreline point in contact, below the tube's radius over the table.
    deepest: f64,
    /// The smallest vertical contact force \[N\] (positive: the table pushes up).
    weakest_push: f64,
    /// Contacts while the knuckle was above the angle where the straight finger touches.
    contacts_while_clear: usize,
    /// The largest ‖f_t‖/f_n of a contact.
    most_tangential: f64,
    /// Steps in which a contact stuck (‖f_t‖ < 0.9 μ f_n) on the element it touched at
    /// the step before, and the largest distance its centreline point moved in W then.
    stuck: usize,
    stuck_drift: f64,
}

/// `steps` steps with the finger's friction coefficient μ_rod = `friction` (combined with
/// the table's, rapier's default 0.5 by `Average`, by the rod's rule `Min`).
fn run(steps: usize, friction: f64) -> Run {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/contact_finger.urdf");
    let scene =
        load(&path, &mut world, &mut rods, &UrdfLoadOptions::default()).expect("the scene loads");
    assert!(
        rods.by_name("finger")
            .and_then(|l| l.desc.contact)
            .is_some_and(|c| (c.radius - RADIUS).abs() < 1e-12),
        "a flexible link with a <collision> collides, with its cylinder's radius"
    );
    let handle = rods.handle("finger").expect("the finger");
    if let Some(c) = rods.get_mut(handle).and_then(|l| l.desc.contact.as_mut()) {
        c.friction = friction;
    }
    let dt = f64::from(world.integration_parameters.dt);
    let mut out = Run {
        weakest_push: f64::INFINITY,
        ..Run::default()
    };
    let mut before: Vec<(usize, nalgebra::Vector3<f64>)> = Vec::new();
    for step in 1..=steps {
        let t = step as f64 * dt;
        let target = 0.75 * 0.5 * (1.0 - (std::f64::consts::TAU * t / 4.0).cos());
        scene
            .set_joint_target(&mut world, "knuckle", target)
            .expect("the knuckle has a motor");
        out.failed += rods.step(&mut world).failed;
        let finger = rods.by_name("finger").expect("the finger");
        let angle = scene.joint_position(&world, "knuckle").expect("knuckle");
        let now: Vec<(usize, nalgebra::Vector3<f64>)> = finger
            .contacts
            .iter()
            .map(|c| (c.contact.element, c.contact.rod_point))
            .collect();
        for c in &finger.contacts {
            let f = c.contact.force;
            let normal = f.dot(&c.contact.normal);
            let sticks = (f - c.contact.normal * normal).norm() < 0.9 * friction * normal;
            let last = before.iter().find(|(e, _)| *e == c.contact.element);
            if let (true, Some((_, p))) = (sticks, last) {
                out.stuck += 1;
                out.stuck_drift = out.stuck_drift.max((c.contact.rod_point - p).norm());
            }
        }
        before = now;
        if finger.contacts.is_empty() {
            continue;
        }
        out.in_contact += 1;
        // the straight finger's tip reaches the tube's radius over the table at
        // sin θ = (0.15 − r)/0.3: well above that angle nothing can touch
        if angle < ((0.15 - RADIUS) / 0.3_f64).asin() - 0.05 {
            out.contacts_while_clear += 1;
        }
        let shape = &finger.solution().expect("solved").shape;
        for c in &finger.contacts {
            let z = shape[c.contact.element + 1]
                .z
                .min(shape[c.contact.element].z);
            out.deepest = out.deepest.max(RADIUS - z);
            out.weakest_push = out.weakest_push.min(c.contact.force.z);
            let f = c.contact.force;
            let normal = f.dot(&c.contact.normal);
            let tangential = (f - c.contact.normal * normal).norm() / normal;
            out.most_tangential = out.most_tangential.max(tangential);
        }
    }
    out
}

#[test]
fn the_finger_presses_the_table_and_lifts_off_for_ten_thousand_steps_without_a_failed_step() {
    // 41 presses of 4 s at 60 Hz (about 1.5 s in release)
    let r = run(10_000, 0.0);
    assert_eq!(r.failed, 0, "{r:?}");
    assert!(r.most_tangential < 1e-12, "frictionless: {r:?}");
    // about 40 % of each press is in contact
    assert!(r.in_contact > 3000, "{r:?}");
    assert_eq!(r.contacts_while_clear, 0, "{r:?}");
    // the table pushes up, and the finger's nodes stay on its top
    assert!(r.weakest_push > 0.0, "{r:?}");
    assert!(r.deepest < 2e-4, "{r:?}");
}

#[test]
fn with_friction_the_finger_presses_for_ten_thousand_steps_within_the_cone() {
    // μ = min(0.3, 0.5): friction holds the tip where it touched until the cone's edge
    let r = run(10_000, 0.3);
    assert_eq!(r.failed, 0, "{r:?}");
    assert!(r.in_contact > 3000, "{r:?}");
    assert_eq!(r.contacts_while_clear, 0, "{r:?}");
    assert!(r.weakest_push > 0.0, "{r:?}");
    assert!(r.deepest < 2e-4, "{r:?}");
    assert!(
        r.most_tangential <= 0.3 * (1.0 + 1e-6),
        "outside the cone: {r:?}"
    );
    assert!(r.most_tangential > 0.05, "friction must act: {r:?}");
    // a sticking contact stays where it touched in W while the knuckle turns: its anchor
    // is carried from step to step in W, not in the rotating base frame
    assert!(r.stuck > 100, "{r:?}");
    assert!(r.stuck_drift < 1e-6, "{r:?}");
}

#[test]
fn only_flexible_links_with_a_collision_collide_and_only_when_collisions_are_colliders() {
    let load_finger = |options: &UrdfLoadOptions, file: &str, rod: &str| {
        let mut world = PhysicsWorld::default();
        let mut rods = Rods::new();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        load(&path, &mut world, &mut rods, options).expect("the scene loads");
        rods.by_name(rod).expect("the rod").desc.contact
    };
    let defaults = UrdfLoadOptions::default();
    assert!(load_finger(&defaults, "urdf/contact_finger.urdf", "finger").is_some());
    // the cantilever arm's forearm has a <visual> only
    assert!(load_finger(&defaults, "urdf/cantilever_arm.urdf", "forearm").is_none());
    let no_colliders = UrdfLoadOptions {
        collision_shapes: false,
        ..UrdfLoadOptions::default()
    };
    assert!(load_finger(&no_colliders, "urdf/contact_finger.urdf", "finger").is_none());
}
