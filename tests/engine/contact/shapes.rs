//! In rapier, colliders as they are (issue 19, item 5): a heavy rod lowered onto a fixed
//! cylinder settles, and is held as by a capsule of the same radius (whose side is the
//! cylinder's: the same surface where the rod lies on it). The cylinder was met as its
//! tangent plane before, refreshed every step, and (issue 19) a rod lowered onto one
//! never settled.

use rapier3d::prelude::*;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};

/// Aluminium-sized but heavy (density 2·10⁴ kg/m³: q = 15.4 N/m), 0.5 m, r = 5 mm.
fn rod() -> Rod {
    Rod {
        length: 0.5,
        section: Section::circle(0.005),
        material: Material {
            density: 2.0e4,
            ..Material::ALUMINIUM
        },
    }
}

/// Steps of the run: lowered over the first 100, held for the rest.
const STEPS: usize = 400;

/// What a run shows: the contact forces' sum at each step and the tip at the end.
struct Run {
    forces: Vec<nalgebra::Vector3<f64>>,
    tip: nalgebra::Vector3<f64>,
}

/// The rod along W's +x from a kinematic base lowered by 1 cm over 100 steps, a fixed
/// `obstacle` (axis along W's y) under x = 0.35 m whose top is 1 mm under the straight
/// rod's underside at the end of the lowering; `facets` \[m\] how far a faceted obstacle's
/// surface is inside the circle of its radius.
fn run(obstacle: ColliderBuilder, facets: f64) -> Run {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let base = world.insert_body(
        RigidBodyBuilder::kinematic_position_based().translation(Vector::new(0.0, 0.0, 0.01)),
    );
    let post = world.insert_body(RigidBodyBuilder::fixed());
    let (radius, r) = (0.02, 0.005);
    world.insert_collider(
        obstacle.translation(Vector::new(0.35, 0.0, -(r + radius + 1e-3) as f32)),
        Some(post),
    );
    let frame = Pose::from_parts(
        Vector::ZERO,
        Rotation::from_axis_angle(Vector::Y, std::f32::consts::FRAC_PI_2),
    );
    let mut rods = Rods::new();
    let handle = rods
        .insert(
            &mut world,
            RodLinkBuilder::free(rod(), base)
                .base_frame(frame)
                .segments(50)
                .collides(true),
        )
        .expect("the rod is inserted");
    let mut forces = Vec::new();
    for step in 0..STEPS {
        let z = 0.01 * (1.0 - (step as f32 / 100.0).min(1.0));
        world.bodies[base].set_next_kinematic_translation(Vector::new(0.0, 0.0, z));
        let report = rods.step(&mut world);
        let link = rods.get(handle).expect("the rod");
        assert_eq!(report.failed, 0, "step {step}: {:?}", link.last_error);
        forces.push(link.contacts.iter().map(|c| c.contact.force).sum());
    }
    let link = rods.get(handle).expect("the rod");
    let tip = link.solution().expect("solved").tip.translation.vector;
    // the shape carries the contacts for drawing: each touching point on the obstacle's
    // side, `radius` from its axis (the line x = 0.35, z = −(r + radius + 1 mm) along y;
    // f32 poses: 1e-7 m)
    let shape = link.shape().expect("a shape");
    assert_eq!(shape.contacts, link.contacts);
    assert!(!shape.contacts.is_empty());
    for c in &shape.contacts {
        let p = c.contact.position;
        let off_axis = (p.x - 0.35).hypot(p.z + r + radius + 1e-3);
        assert!((off_axis - radius).abs() < 1e-6 + facets, "{c:?}");
    }
    Run { forces, tip }
}

#[test]
fn a_heavy_rod_lowered_onto_a_cylinder_settles_as_on_a_capsule_of_its_radius() {
    let (half, radius) = (0.1, 0.02);
    let cylinder = run(ColliderBuilder::cylinder(half, radius), 0.0);
    let capsule = run(ColliderBuilder::capsule_y(half, radius), 0.0);
    let w = rod().material.density * rod().section.area * rod().length * 9.81;
    for (name, r) in [("cylinder", &cylinder), ("capsule", &capsule)] {
        // settled: the force steady over the last 100 steps (the base has stopped for 200),
        // and carrying part of the weight upwards
        let last = &r.forces[STEPS - 100..];
        let mean = last.iter().sum::<nalgebra::Vector3<f64>>() / 100.0;
        let spread = last.iter().map(|f| (f - mean).norm()).fold(0.0, f64::max);
        assert!(
            mean.z > 0.1 * w && spread < 1e-3 * mean.norm(),
            "{name}: force {mean:?} spread {spread}"
        );
    }
    // a 64-sided prism (a convex hull) is the cylinder to within its facets' sagitta,
    // R(1 − cos(π/64)) = 2.4e-5 m (its top here is an edge, at the full radius, and the rod
    // touches beside it on a facet): measured tip 7.9e-7 L and force 2.0e-4 off the
    // cylinder's
    let prism: Vec<Vector> = (0..64)
        .flat_map(|k| {
            let t = std::f32::consts::TAU * k as f32 / 64.0;
            [-half, half].map(|y| Vector::new(radius * t.cos(), y, radius * t.sin()))
        })
        .collect();
    let hull = run(
        ColliderBuilder::convex_hull(&prism).expect("a prism"),
        f64::from(radius) * (1.0 - (std::f64::consts::PI / 64.0).cos()),
    );
    let last = &hull.forces[STEPS - 100..];
    let spread = last
        .iter()
        .map(|f| (f - hull.forces[STEPS - 1]).norm())
        .fold(0.0, f64::max);
    assert!(
        spread < 1e-3 * hull.forces[STEPS - 1].norm(),
        "hull settles: {spread}"
    );
    assert!(
        (hull.tip - cylinder.tip).norm() < 1e-5 * rod().length,
        "tip {:?} vs {:?}",
        hull.tip,
        cylinder.tip
    );
    assert!(
        (hull.forces[STEPS - 1] - cylinder.forces[STEPS - 1]).norm()
            < 1e-3 * cylinder.forces[STEPS - 1].norm()
    );
    // the same surface under the rod: the same equilibrium up to rounding (measured: the
    // force 7e-15 apart, the tips equal; each steady to 2e-15 over the last 100 steps)
    let (fc, fk) = (cylinder.forces[STEPS - 1], capsule.forces[STEPS - 1]);
    assert!((fc - fk).norm() < 1e-9 * fk.norm(), "{fc:?} vs {fk:?}");
    assert!(
        (cylinder.tip - capsule.tip).norm() < 1e-9 * rod().length,
        "tip {:?} vs {:?}",
        cylinder.tip,
        capsule.tip
    );
}
