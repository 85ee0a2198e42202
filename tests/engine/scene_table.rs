//! The per-scene coupling table's claims (`cargo run --release --example coupling_scenes`,
//! docs/coupling.md, "Every shipped scene, with its rods and rigid"), on a quick subset: at
//! dt = 0.1 s with rapier at 32 substeps × 8 sweeps the cantilever arm and the contact finger
//! settle on their statics, and the shipped arm stays bounded and converged near its
//! statics; and the table's rigid twin carries the rods' mass.
#![cfg(feature = "urdf")]

#[path = "../../examples/scenes/settle.rs"]
pub(crate) mod settle;

use rapier3d::prelude::PhysicsWorld;
use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions};
use settle::{rigid_twin, settle, shipped_scenes, world_with, Settled};

/// `urdf/FILE` settled at dt = 0.1 s, 32 × 8, for the table's 5 s, with its rods.
fn at_a_tenth(file: &str) -> Settled {
    let scenes = shipped_scenes().expect("urdf/");
    let (_, text) = scenes
        .iter()
        .find(|(f, _)| f == file)
        .unwrap_or_else(|| panic!("no urdf/{file}"));
    settle(text, file, 0.1, (32, 8), 5.0, true).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The table reads 1.3e-7 (cantilever arm) and 1.2e-7 (finger) at dt = 0.1, 32 × 8, with no
/// extra substeps or sweeps: rapier's f32 impulses resolve a torque to ~6e-8 of itself per
/// substep, so 1e-5 is a margin of ~80 over the table and still 7e3 below what the arm reads
/// unsettled at 4 × 1 (7.6e-2): the claim that dt = 0.1 settles these scenes on statics.
#[test]
fn the_cantilever_arm_and_the_finger_settle_on_statics_at_a_tenth_of_a_second() {
    for file in ["cantilever_arm.urdf", "contact_finger.urdf"] {
        let s = at_a_tenth(file);
        assert!(s.bounded, "{file}: unbounded");
        assert_eq!(s.failed, 0, "{file}: failed rod steps");
        assert_eq!(
            s.used,
            (32, 8),
            "{file}: Rods::step raised rapier's settings"
        );
        let m = s.motors.expect("a motor that statics determines");
        assert!(m.relative, "{file}: a loaded motor");
        assert!(m.error < 1e-5, "{file}: motors vs statics {:.2e}", m.error);
    }
}

/// The shipped arm at dt = 0.1, 32 × 8: bounded, every rod step converged, the motors 6.9e-4
/// from statics and the payload 2.5e-4 m from the shooting in the table (the springs' load
/// at so large a step: at 1/60 the same columns read 2.2e-4 and 2.8e-5 m). Bounds of 5e-3
/// and 2e-3 m (a margin of ~7 and 8) pin that dt = 0.1 works there, not that it is as
/// accurate as 1/60; at 8 × 4 the same step is unbounded (the table).
#[test]
fn the_shipped_arm_at_a_tenth_of_a_second_stays_bounded_and_near_statics() {
    let s = at_a_tenth("flexible_arm.urdf");
    assert!(s.bounded && s.failed == 0, "{s:?}");
    let m = s.motors.expect("the arm's motors");
    assert!(m.relative && m.error < 5e-3, "motors vs statics {m:?}");
    let tip = s.tip.expect("the payload on one rod");
    assert!(tip < 2e-3, "tip vs shooting {tip:.2e} m");
}

/// Total mass of a world's dynamic bodies \[kg\] (rapier's: with what rods lumped into them).
fn dynamic_mass(world: &PhysicsWorld) -> f64 {
    world
        .bodies
        .iter()
        .filter(|(_, b)| b.is_dynamic())
        .map(|(_, b)| f64::from(b.mass()))
        .sum()
}

/// The rigid twin has no rods, and its dynamic mass is the flexible scene's bodies' own
/// (`Rods::own_mass`: without the rods' mass lumped into them) plus ρAL for each rod, which
/// the twin's `<inertial>` gives the rod's link (the arm: 0.0305 kg of tube; the tripod: three
/// rods of 2.4 g; each rod's base body is dynamic, so its link's mass is counted), to the f32
/// rounding of rapier's masses (1e-6 relative).
#[test]
fn the_rigid_twin_carries_the_rods_mass_and_no_rod() {
    let scenes = shipped_scenes().expect("urdf/");
    for file in ["flexible_arm.urdf", "tripod.urdf", "cantilever_arm.urdf"] {
        let (_, text) = scenes.iter().find(|(f, _)| f == file).expect(file);
        let (mut world, mut rods) = (world_with(1.0 / 60.0, 4, 1), Rods::new());
        let scene = load_str(
            text,
            file,
            &mut world,
            &mut rods,
            &UrdfLoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{file}: {e}"));
        let rod_mass: f64 = rods
            .iter()
            .map(|(_, l)| l.desc.rod.mass_per_length() * l.desc.rod.length)
            .sum();
        let twin = rigid_twin(text, &rods, &scene).expect("twin");
        assert!(!twin.contains("rodchain:flexible"), "{file}");
        let (mut rigid_world, mut rigid_rods) = (world_with(1.0 / 60.0, 4, 1), Rods::new());
        load_str(
            &twin,
            file,
            &mut rigid_world,
            &mut rigid_rods,
            &UrdfLoadOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{file} rigid: {e}"));
        assert_eq!(rigid_rods.iter().count(), 0, "{file}");
        // rapier computes a new body's mass properties in its first step
        rigid_world.step();
        // the flexible bodies' own masses, without what the rods lumped into them
        let own: f64 = world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .filter_map(|(h, _)| rods.own_mass(&world, h).map(|m| m.0))
            .sum();
        let (flexible, rigid) = (dynamic_mass(&world), dynamic_mass(&rigid_world));
        let expected = own + rod_mass;
        assert!(
            (rigid - expected).abs() < 1e-6 * expected,
            "{file}: rigid {rigid} kg, flexible {flexible} kg (own {own}), rods {rod_mass}"
        );
    }
}
