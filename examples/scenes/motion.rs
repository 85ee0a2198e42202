//! Motion scenes that judge the coupling the way a dynamics person would, each against a
//! closed form that knows nothing of the coupling (issue 17, "What it must show"): a
//! payload ringing on a cantilever (`urdf/ring_down.urdf`), a payload spun on a horizontal
//! rod (`urdf/spinner.urdf`), two free bodies falling on a heavy rod (built in Rust), and an
//! elbow pushed into its limit beside a rod (`urdf/flexible_arm.urdf`). Each run returns
//! its measurements; the examples print them as tables and `tests/engine/motion.rs` asserts
//! the targets on them. Worlds are set up as `rodchain simulate` sets them: gravity
//! −9.81 m/s² along z, rapier at `substeps` × `sweeps`, `Rods::step` every step.
#![allow(
    dead_code,
    unused_imports,
    reason = "shared by examples and tests; each uses part"
)]

use std::path::Path;

use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::Rods;
use rodchain::urdf::{load, UrdfLoadOptions, UrdfScene};

#[path = "motion_fall.rs"]
mod fall;
#[path = "motion_ring.rs"]
mod ring;
#[path = "motion_spin.rs"]
mod spin;

pub use fall::{fall, joint_limit, Fall, JointLimit};
pub use ring::{ring_down, Ring, RingDown, RingReference};
pub use spin::{spinner, Spinner};

/// g \[m/s²\], along −z.
pub const G: f64 = 9.81;

/// A world as `rodchain simulate` makes it, with `dt` and `substeps` × `sweeps`.
pub fn world(dt: f64, substeps: usize, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -G as f32),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

/// `urdf/FILE` loaded into [`world`]`(dt, substeps, sweeps)`.
pub fn load_scene(
    file: &str,
    dt: f64,
    substeps: usize,
    sweeps: usize,
) -> Result<(PhysicsWorld, Rods, UrdfScene), String> {
    let mut w = world(dt, substeps, sweeps);
    let mut rods = Rods::new();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    let scene = load(&path, &mut w, &mut rods, &UrdfLoadOptions::default())
        .map_err(|e| format!("{file}: {e}"))?;
    Ok((w, rods, scene))
}

/// The time steps an example runs: 1/60 and 1/240 s, or those given as `--dt S` (repeatable)
/// on its command line. An unreadable value ends the example with its message, exit code 2.
pub fn steps_from_args() -> Vec<f64> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut steps = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match (a.as_str(), it.next().map(|v| v.parse::<f64>())) {
            ("--dt", Some(Ok(dt))) if dt > 0.0 && dt.is_finite() => steps.push(dt),
            _ => {
                eprintln!("usage: [--dt SECONDS]... (a positive time step; got `{a}`)");
                std::process::exit(2);
            }
        }
    }
    if steps.is_empty() {
        steps = vec![1.0 / 60.0, 1.0 / 240.0];
    }
    steps
}

/// "1/60" for dt = 1/60.
pub fn dt_label(dt: f64) -> String {
    format!("1/{:.0}", 1.0 / dt)
}
