//! Loading a shipped scene for an example, and checking its motors by statics.
#![allow(dead_code, reason = "shared by the examples; each uses part")]

use std::path::Path;

use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};

/// A world under gravity −9.81 m/s² along z with `substeps` × `sweeps` (rapier's
/// `num_solver_iterations` × `num_internal_pgs_iterations`), and `urdf/FILE` loaded into it.
/// An invalid scene ends the example with its message and exit code 2.
pub fn load_shipped(file: &str, substeps: usize, sweeps: usize) -> (PhysicsWorld, Rods, UrdfScene) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    match load(&path, &mut world, &mut rods, &UrdfLoadOptions::default()) {
        Ok(scene) => (world, rods, scene),
        Err(error) => {
            eprintln!("{file}: {error}");
            std::process::exit(2);
        }
    }
}

/// The largest |motor − statics| over the largest static torque.
pub fn motor_error(world: &PhysicsWorld, rods: &Rods, scene: &UrdfScene) -> f64 {
    motor_error_after(
        world,
        rods,
        scene,
        f64::from(world.integration_parameters.dt),
    )
}

/// [`motor_error`] after a last world step of `step_dt` (a `Rods::step` report's
/// `substep_dt`: the step may have been divided).
pub fn motor_error_after(
    world: &PhysicsWorld,
    rods: &Rods,
    scene: &UrdfScene,
    step_dt: f64,
) -> f64 {
    let pairs = motor_pairs(world, rods, scene, step_dt);
    let scale = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    pairs.iter().map(|(m, s)| (m - s).abs()).fold(0.0, f64::max) / scale
}

/// Each motor's effort in the last world step (of `step_dt`) beside its effort by statics,
/// for the motors whose static effort statics determines.
pub fn motor_pairs(
    world: &PhysicsWorld,
    rods: &Rods,
    scene: &UrdfScene,
    step_dt: f64,
) -> Vec<(f64, f64)> {
    scene
        .motor_names()
        .into_iter()
        .filter_map(|j| {
            Some((
                scene.joint_motor_effort(world, j, step_dt)?,
                scene.static_joint_effort(world, rods, j)?,
            ))
        })
        .collect()
}
