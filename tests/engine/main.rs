//! The engine tests: rods in rapier worlds, in URDF scenes and in bevy_ecs schedules, each
//! module one concern, all in one binary so that rapier and bevy are linked once.
//!
//! `cargo test --release --test engine` runs them all; a module's name filters them, e.g.
//! `cargo test --release --test engine spatial_scenes`. The solver's own tests are the other
//! binaries in `tests/`.

use rapier3d::prelude::{PhysicsWorld, Vector};

/// A world as `rodchain simulate` makes it: gravity −z, 32 substeps × 8 sweeps, time step dt.
pub(crate) fn simulate_world(dt: f64) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    world
}

/// A column pushed past its Euler load in a scene buckles onto the stable branch.
mod columns;
/// Rods colliding with the world: a ball on a rod, a finger pressed onto a table.
mod contact;
/// The rod systems on a bare bevy_ecs `World` and `Schedule`.
mod ecs_schedule;
/// A heavy rod hanging between two grippers by ball joints (pinned base and tip).
mod hanging;
/// A stiff rod in high tension between two light motor-driven arms: bounded, converged, statics.
mod held_ends;
/// Joint limits beside a rod, a sleeping world's motors, dt up to 0.1 s settled or refused.
mod large_steps;
/// Motion against closed forms (issue 17): ring-down, spinner, a falling heavy rod; the
/// rod's lumped mass and its first natural frequency.
mod motion;
/// Rods between moving bodies: an arm's flexible forearm, a hub's payloads, a wrist.
mod moving_bodies;
/// The paper's compliant parallel manipulator against the fixed–guided closed form.
mod paper_mechanism;
/// A stiff rod on a light body: implicit coupling bounded and settled, explicit refused.
mod rapier_coupling;
/// A body released from a bent rod: it rings, a free pair keeps its momentum.
mod release;
/// Riders condensed into their holders: the spinner, the shipped arm at 4 × 1, Newton's
/// law on a free holder and its rider, a failed solve.
mod riders;
/// The per-scene coupling table's claims: dt = 0.1 s settles on statics; the rigid twin.
mod scene_table;
/// The paper's glass-fibre rig and the tripod against shooting and virtual work.
mod spatial_scenes;
/// Section forces and stresses: the builder, `RodShape`, URDF attributes, `simulate --sections`.
#[cfg(all(feature = "urdf", feature = "cli"))]
mod stresses;
/// The URDF extension: loading, other tools' reading, rejections, `rodchain simulate`.
mod urdf_loading;
