//! The shipped arm moved and settled at rapier's substeps × sweeps, with its flexible forearm and with the forearm made rigid: settled tip error against a Reissner shooting, motor torques against statics, and the cost of a step.
//!
//! `cargo run --release --example coupling_cost`: `urdf/flexible_arm.urdf`, its three motors
//! ramped over 1 s (yaw 1 rad, shoulder −0.6 rad, elbow 1.2 rad) and held to 6 s, at
//! dt = 1/60 and 1/240 and several rapier settings (`num_solver_iterations` substeps ×
//! `num_internal_pgs_iterations` sweeps). Settled: the payload's position against the
//! equilibrium of a Reissner rod by shooting (the `rodchain-reference` crate, no solver code)
//! at the run's own elbow pose, under the payload's weight and the rod's own; the rod's tip
//! force against the payload's weight; how far rapier's joints leave the payload's
//! attachment from the rod's tip (a condensed rider's fixed joint, `Riders::Condensed`, is
//! rapier's, with its tolerance); each motor's torque against the static torque of what
//! it carries. The same arm with the forearm a rigid link (the `rodchain:flexible` element
//! removed) gives the rigid scene's motor error and cost at the same settings.

#[path = "scenes/shipped.rs"]
mod shipped;
#[path = "scenes/shooting.rs"]
mod shooting;

use std::time::Instant;

use nalgebra::{DVector, Vector3};
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::convert::{pose_to_na, vector_to_na};
use rodchain::rapier::{LinkTip, Rods};
use rodchain::urdf::{load_str, UrdfLoadOptions, UrdfScene};
use rodchain_reference::kirchhoff;
use shooting::{newton, ShotRod, FINE_STEPS};

const TARGETS: [(&str, f64); 3] = [("yaw", 1.0), ("shoulder", -0.6), ("elbow", 1.2)];

/// One run's settled figures.
struct Settled {
    bounded: bool,
    failed: usize,
    tip_error: Option<f64>,
    force_error: Option<f64>,
    /// How far rapier's fixed joint leaves the payload's attachment from the rod's tip (m).
    joint_gap: Option<f64>,
    motor_error: f64,
    micros: f64,
}

fn world_with(dt: f64, substeps: usize, sweeps: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = substeps;
    world.integration_parameters.num_internal_pgs_iterations = sweeps;
    world
}

/// The payload's position at equilibrium of the forearm by shooting, at the rod's base pose
/// in the world now: n(0) = m g + ρ A g L (all that hangs beyond the base), m(0) from
/// Newton on m(L) = 0 (the payload's weight acts at its centre, the rod's tip).
fn shot_tip(world: &PhysicsWorld, rods: &Rods, scene: &UrdfScene) -> Option<Vector3<f64>> {
    let link = rods.by_name("forearm")?;
    let rod = &link.desc.rod;
    let base = pose_to_na(world.bodies.get(link.desc.base.body)?.position())
        * link.desc.base.body_from_frame;
    let g = vector_to_na(world.gravity);
    // the payload's own mass: rapier's includes the half rod lumped into it, whose weight
    // the rod carries
    let payload = rods.own_mass(world, scene.links["payload"])?.0;
    let (ei_x, ei_y, gj) = (
        rod.bending_stiffness_x(),
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
    );
    let shot = ShotRod {
        rod: kirchhoff::Rod::new(rod.length, ei_x, ei_y, gj)
            .ok()?
            .with_strains(
                rod.axial_stiffness(),
                rod.shear_stiffness(),
                rod.shear_stiffness(),
            )
            .ok()?,
        world_from_base: base,
        weight_per_length: g * rod.mass_per_length(),
    };
    let n0 = g * (payload + rod.mass_per_length() * rod.length);
    let (_, ms) = shot.scales();
    let residual = |x: &DVector<f64>, fine: bool| {
        let m0 = Vector3::new(x[0], x[1], x[2]) * ms;
        let tip = shot.tip(&n0, &m0, if fine { FINE_STEPS } else { 128 }, fine);
        DVector::from_column_slice((tip.moment / ms).as_slice())
    };
    let guess = link
        .solution()
        .map_or(Vector3::zeros(), |s| -s.base_wrench.moment / ms);
    let (x, _) = newton(
        DVector::from_column_slice(guess.as_slice()),
        residual,
        1e-11,
    )
    .ok()?;
    let m0 = Vector3::new(x[0], x[1], x[2]) * ms;
    Some(shot.tip(&n0, &m0, FINE_STEPS, true).pose.translation.vector)
}

fn run(
    text: &str,
    dt: f64,
    substeps: usize,
    sweeps: usize,
    flexible: bool,
) -> Result<Settled, String> {
    let mut world = world_with(dt, substeps, sweeps);
    let mut rods = Rods::new();
    let scene = load_str(
        text,
        "flexible_arm.urdf",
        &mut world,
        &mut rods,
        &UrdfLoadOptions::default(),
    )
    .map_err(|e| e.to_string())?;
    let steps = (6.0 / dt).round() as usize;
    let (mut failed, mut seconds, mut last_dt) = (0, 0.0, dt);
    for step in 1..=steps {
        let t = step as f64 * dt;
        for (joint, target) in TARGETS {
            scene
                .set_joint_target(&mut world, joint, target * t.min(1.0))
                .map_err(|e| e.to_string())?;
        }
        let start = Instant::now();
        if flexible {
            let report = rods.step(&mut world);
            failed += report.failed;
            last_dt = report.substep_dt;
        } else {
            world.step();
        }
        seconds += start.elapsed().as_secs_f64();
    }
    let payload = vector_to_na(world.bodies[scene.links["payload"]].translation());
    let bounded = payload.iter().all(|v| v.is_finite()) && payload.norm() < 10.0;
    let weight = vector_to_na(world.gravity)
        * rods
            .own_mass(&world, scene.links["payload"])
            .map_or(f64::NAN, |m| m.0);
    let solution = rods.by_name("forearm").and_then(|l| l.solution());
    let tip = solution.map(|s| s.tip.translation.vector);
    let joint_gap = rods.by_name("forearm").and_then(|l| match l.desc.tip {
        LinkTip::Clamp(a) => {
            let at = pose_to_na(world.bodies[a.body].position()) * a.body_from_frame;
            l.solution()
                .map(|s| (at.translation.vector - s.tip.translation.vector).norm())
        }
        _ => None,
    });
    let (tip_error, force_error) = if flexible {
        let reference = shot_tip(&world, &rods, &scene);
        (
            reference
                .zip(tip)
                .map(|(r, t)| (r - t).norm())
                .or(Some(f64::NAN)),
            solution.map(|s| (s.tip_wrench.force - weight).norm() / weight.norm()),
        )
    } else {
        (None, None)
    };
    Ok(Settled {
        bounded,
        failed,
        tip_error,
        force_error,
        joint_gap,
        motor_error: shipped::motor_error_after(&world, &rods, &scene, last_dt),
        micros: seconds / steps as f64 * 1e6,
    })
}

fn cell(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| format!("{v:.1e}"))
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/flexible_arm.urdf");
    let flexible = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{}: {e}", path.display());
            std::process::exit(2);
        }
    };
    // the rigid arm: the forearm an ordinary link between its two fixed joints, with the
    // tube's mass (ρAL = 2700 · 2.8274e-5 · 0.4 = 0.0305 kg) at its middle
    let inertial = r#"<link name="forearm">
    <inertial><origin xyz="0 0 0.2"/><mass value="0.0305"/>
      <inertia ixx="4.1e-4" ixy="0" ixz="0" iyy="4.1e-4" iyz="0" izz="1e-6"/></inertial>"#;
    let rigid = match (
        flexible.find("<rodchain:flexible"),
        flexible.find("</rodchain:flexible>"),
    ) {
        (Some(a), Some(b)) => format!(
            "{}{}",
            &flexible[..a],
            &flexible[b + "</rodchain:flexible>".len()..]
        )
        .replacen(r#"<link name="forearm">"#, inertial, 1),
        _ => {
            eprintln!("flexible_arm.urdf: no rodchain:flexible element");
            std::process::exit(2);
        }
    };
    println!("| dt (s) | substeps × sweeps | flexible: bounded, failed rod steps | tip error vs shooting (m) | tip force vs payload weight | payload's attachment off the rod's tip (m) | motors vs statics | µs per step | rigid forearm: motors vs statics | µs per step | flexible / rigid cost |");
    println!("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (label, dt) in [("1/60", 1.0 / 60.0), ("1/240", 1.0 / 240.0)] {
        for (substeps, sweeps) in [(4, 1), (8, 1), (4, 4), (32, 8)] {
            let (f, r) = match (
                run(&flexible, dt, substeps, sweeps, true),
                run(&rigid, dt, substeps, sweeps, false),
            ) {
                (Ok(f), Ok(r)) => (f, r),
                (Err(e), _) | (_, Err(e)) => {
                    eprintln!("coupling_cost: {e}");
                    std::process::exit(1);
                }
            };
            println!(
                "| {label} | {substeps} × {sweeps} | {}, {} | {} | {} | {} | {:.1e} | {:.0} | {:.1e} | {:.0} | {:.2} |",
                if f.bounded { "yes" } else { "no" },
                f.failed,
                cell(f.tip_error),
                cell(f.force_error),
                cell(f.joint_gap),
                f.motor_error,
                f.micros,
                r.motor_error,
                r.micros,
                f.micros / r.micros
            );
        }
    }
}
