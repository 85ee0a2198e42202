//! Per-step cost of rod links in a rapier world, beside rapier's own step: one n = 50 rod
//! (a steel cantilever clamping a 0.1 kg ball, implicit coupling) and the paper's manipulator
//! (two guided rods, n = 50), measured after the scene has settled.
//!
//! `cargo bench --bench engine_step`

#[path = "../tests/common/manipulator.rs"]
mod manipulator;

#[path = "../tests/common/stiff_rod.rs"]
mod stiff_rod;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Translation3;
use rapier3d::prelude::*;
use rodchain::rapier::convert::na_to_pose;
use rodchain::rapier::{Coupling, Rods};

fn cantilever() -> (PhysicsWorld, Rods) {
    let rod = stiff_rod::rod();
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let base = stiff_rod::base();
    let tip = base * Translation3::new(0.0, 0.0, rod.length);
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(&tip))
            .can_sleep(false),
        ColliderBuilder::ball(0.01).mass(0.1),
    );
    let mut rods = Rods::new();
    let desc = stiff_rod::clamp_desc(wall, ball, 50, Coupling::Implicit);
    rods.insert(&mut world, desc).expect("rod");
    for _ in 0..120 {
        rods.step(&mut world);
    }
    (world, rods)
}

fn engine_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine_step");
    let (mut world, mut rods) = cantilever();
    group.bench_function("cantilever_n50/rods_update", |b| {
        b.iter(|| rods.update(&mut world))
    });
    group.bench_function("cantilever_n50/rapier_step", |b| b.iter(|| world.step()));
    let mut m = manipulator::build(50);
    m.set_q1(0.4);
    m.settle(300);
    group.bench_function("manipulator_2x_n50/rods_update", |b| {
        b.iter(|| m.rods.update(&mut m.world))
    });
    group.bench_function("manipulator_2x_n50/rapier_step", |b| {
        b.iter(|| m.world.step())
    });
    group.finish();
}

criterion_group!(benches, engine_step);
criterion_main!(benches);
