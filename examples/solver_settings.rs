//! How many substeps and sweeps rapier needs where stiff rods load light links: prints the
//! tables of docs/urdf-extension.md ("Solver settings").
//!
//! `cargo run --release --example solver_settings` (about a minute). Three tables:
//! 1. the shipped manipulator (no gravity) driven to q1 = 0.3 for 2 s at each setting: the
//!    q1 reached, the platform's tilt (the parallelogram should keep it level), the q1
//!    motor's torque against the virtual work of the rods' guide forces, and the time per
//!    step;
//! 2. the same with the cranks' rotational inertia set to a thin rod's (m r₀²/12);
//! 3. the shipped wrist (with gravity) with its knuckle's inertia as shipped and as a 2 cm
//!    part's, driven to roll 1.5, pitch 0.6 for 10 s: the roll reached and the largest
//!    |motor − statics| over the largest static torque.

#[path = "scenes/shipped.rs"]
mod shipped;

use std::path::Path;
use std::time::Instant;

use nalgebra::Vector3;
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::convert::pose_to_na;
use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions};
use shipped::motor_error;

/// The manipulator's crank radius r₀ \[m\] (the file's header).
const R0: f64 = 0.075;
/// The settings compared: (substeps, sweeps).
const SETTINGS: [(usize, usize); 6] = [(4, 1), (8, 4), (16, 4), (16, 8), (32, 8), (32, 16)];

fn world(gravity: bool, (substeps, sweeps): (usize, usize)) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: if gravity {
            Vector::new(0.0, 0.0, -9.81)
        } else {
            Vector::ZERO
        },
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

fn shipped(file: &str) -> Result<String, Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(file);
    Ok(std::fs::read_to_string(path)?)
}

/// Replaces the `<inertia …/>` of link `link` by a diagonal one of `value` kg·m².
fn with_inertia(text: &str, link: &str, value: &str) -> Result<String, String> {
    let start = text
        .find(&format!("<link name=\"{link}\">"))
        .ok_or(format!("no link {link}"))?;
    let at = start + text[start..].find("<inertia ").ok_or("no inertia")?;
    let end = at + text[at..].find("/>").ok_or("unclosed inertia")? + 2;
    Ok(format!(
        "{}<inertia ixx=\"{value}\" ixy=\"0\" ixz=\"0\" iyy=\"{value}\" iyz=\"0\" izz=\"{value}\"/>{}",
        &text[..at],
        &text[end..]
    ))
}

/// One manipulator row: q1, tilt, motor torque, virtual work, relative difference, µs/step.
fn manipulator_row(
    text: &str,
    setting: (usize, usize),
) -> Result<String, Box<dyn std::error::Error>> {
    let (mut w, mut rods) = (world(false, setting), Rods::new());
    let scene = load_str(
        text,
        "planar_manipulator.urdf",
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    )?;
    scene.set_joint_target(&mut w, "q1", 0.3)?;
    let start = Instant::now();
    let steps = 120;
    for _ in 0..steps {
        rods.step(&mut w);
    }
    let per_step = start.elapsed().as_secs_f64() / steps as f64;
    let q1 = scene.joint_position(&w, "q1").ok_or("no q1")?;
    let platform = scene.links.get("platform").ok_or("no platform")?;
    let tilt = pose_to_na(w.bodies[*platform].position()).rotation.angle();
    let torque = scene.joint_motor_torque(&w, "q1").ok_or("no q1 motor")?;
    // the platform translates with ∂p/∂q1 = r₀ (cos q1, 0, −sin q1)
    let dp = Vector3::new(R0 * q1.cos(), 0.0, -R0 * q1.sin());
    let virtual_work: f64 = ["rod_left", "rod_right"]
        .iter()
        .filter_map(|n| rods.by_name(n).and_then(|l| l.solution()))
        .map(|s| s.tip_wrench.force.dot(&dp))
        .sum();
    let failed: usize = rods.iter().map(|(_, l)| l.total_failures).sum();
    Ok(format!(
        "| {} × {} | {q1:.5} | {tilt:.1e} | {torque:.4} | {virtual_work:.4} | {:.1e} | {failed} | {:.0} |",
        setting.0,
        setting.1,
        (torque - virtual_work).abs() / virtual_work.abs(),
        per_step * 1e6
    ))
}

/// One wrist row: roll reached, settled motor error.
fn wrist_row(
    text: &str,
    inertia: &str,
    setting: (usize, usize),
) -> Result<String, Box<dyn std::error::Error>> {
    let (mut w, mut rods) = (world(true, setting), Rods::new());
    let scene = load_str(
        text,
        "wrist_twist.urdf",
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    )?;
    scene.set_joint_target(&mut w, "wrist_roll", 1.5)?;
    scene.set_joint_target(&mut w, "wrist_pitch", 0.6)?;
    for _ in 0..600 {
        rods.step(&mut w);
    }
    let roll = scene.joint_position(&w, "wrist_roll").ok_or("no roll")?;
    Ok(format!(
        "| {inertia} | {} × {} | {roll:.4} | {:.1e} |",
        setting.0,
        setting.1,
        motor_error(&w, &rods, &scene)
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let manipulator = shipped("planar_manipulator.urdf")?;
    let head = "| substeps × sweeps | q1 (rad) | platform tilt (rad) | motor τ₁ (N·m) | \
                virtual work (N·m) | relative difference | failed rod steps | µs per step |\n\
                |---|---:|---:|---:|---:|---:|---:|---:|";
    println!("The shipped manipulator, q1 → 0.3, 2 s:\n\n{head}");
    for setting in SETTINGS {
        println!("{}", manipulator_row(&manipulator, setting)?);
    }
    // a 0.05 kg crank of r₀ = 0.075 m as a thin rod: m r₀²/12
    let thin = with_inertia(&manipulator, "crank1", "2.34e-5")?;
    let thin = with_inertia(&thin, "crank2", "2.34e-5")?;
    println!(
        "\nThe same with the cranks' inertia 2.34e-5 kg·m² (a thin rod's), not 1e-3:\n\n{head}"
    );
    for setting in [(8, 4), (32, 8), (32, 16)] {
        println!("{}", manipulator_row(&thin, setting)?);
    }
    let wrist = shipped("wrist_twist.urdf")?;
    let small = with_inertia(&wrist, "knuckle", "2e-5")?;
    println!(
        "\nThe wrist, roll → 1.5 and pitch → 0.6, 10 s, with gravity:\n\n\
         | knuckle inertia (kg·m²) | substeps × sweeps | roll (rad) | settled motor error |\n\
         |---|---|---:|---:|"
    );
    for (text, inertia) in [(&wrist, "2e-3 (shipped)"), (&small, "2e-5 (a 2 cm part)")] {
        for setting in [(8, 4), (32, 8)] {
            println!("{}", wrist_row(text, inertia, setting)?);
        }
    }
    Ok(())
}
