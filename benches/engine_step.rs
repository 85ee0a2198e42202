//! Per-step cost of rod links in a rapier world, beside rapier's own step, after each scene
//! has settled: one n = 50 steel cantilever clamping a 0.1 kg ball to a wall; the paper's
//! manipulator from `urdf/planar_manipulator.urdf` (two guided planar rods, n = 50); the
//! flexible arm from `urdf/flexible_arm.urdf` (one spatial rod, n = 40, between the elbow
//! and the payload).
//!
//! `cargo bench --bench engine_step`

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rapier3d::prelude::*;
use rodchain::rapier::{RodLinkBuilder, Rods};
use rodchain::rod::{Material, Rod, Section};
use rodchain::urdf::{load, UrdfLoadOptions};

/// A 0.1 m steel rod (r = 2 mm) along +x from a wall at x = −0.1, clamping a 0.1 kg ball at
/// the origin, gravity −z.
fn cantilever() -> (PhysicsWorld, Rods) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let base = Pose::from_parts(
        Vector::new(-0.1, 0.0, 0.0),
        Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
    );
    let wall = world.insert_body(RigidBodyBuilder::fixed().pose(base));
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic().can_sleep(false),
        ColliderBuilder::ball(0.01).mass(0.1),
    );
    let rod = Rod::new(
        0.1,
        Section::circle(2e-3),
        Material {
            density: 0.0,
            ..Material::STEEL
        },
    );
    let mut rods = Rods::new();
    rods.insert(
        &mut world,
        RodLinkBuilder::clamp(rod, wall, ball).segments(50),
    )
    .expect("rod");
    for _ in 0..120 {
        rods.step(&mut world);
    }
    (world, rods)
}

/// A shipped scene at `simulate`'s settings, its motors at `targets`, settled for 300 steps.
fn shipped(file: &str, targets: &[(&str, f64)]) -> (PhysicsWorld, Rods) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    let scene =
        load(&path, &mut world, &mut rods, &UrdfLoadOptions::default()).expect("a shipped scene");
    for (joint, target) in targets {
        scene
            .set_joint_target(&mut world, joint, *target)
            .expect("a motor");
    }
    for _ in 0..300 {
        rods.step(&mut world);
    }
    (world, rods)
}

fn engine_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine_step");
    let scenes = [
        ("cantilever_n50", cantilever()),
        (
            "manipulator_2x_n50",
            shipped("planar_manipulator.urdf", &[("q1", 0.4)]),
        ),
        (
            "flexible_arm_n40",
            shipped("flexible_arm.urdf", &[("shoulder", -0.5), ("elbow", 1.0)]),
        ),
    ];
    for (name, (mut world, mut rods)) in scenes {
        group.bench_function(format!("{name}/rods_update"), |b| {
            b.iter(|| rods.update(&mut world))
        });
        group.bench_function(format!("{name}/rapier_step"), |b| b.iter(|| world.step()));
    }
    group.finish();
}

criterion_group!(benches, engine_step);
criterion_main!(benches);
