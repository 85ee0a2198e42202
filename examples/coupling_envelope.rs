//! Measures the stepping envelope of the shipped scenes with rods between moving bodies (scene × dt × drive × coupling), and prints it as the table of docs/coupling.md ("What the shipped scenes show").
//!
//! `cargo run --release --example coupling_envelope` (10⁵ steps per arm row, a few minutes;
//! `-- --steps N` for a shorter run). Each row: whether every body stayed bounded, the rod
//! steps that failed, the most and the median Newton iterations of a step, the settled
//! error (the largest |motor − statics| over the largest static torque, and for the arm the
//! forearm's transverse tip force against the payload's weight, averaged over the last
//! second), and the wall time per step in the rods and in rapier. One row's run is also
//! `rodchain simulate` with the options in its last column (which prints the same failures,
//! iterations and times in its summary).

#[path = "scenes/shipped.rs"]
mod shipped;

use std::path::Path;

use nalgebra::Vector3;
use rapier3d::prelude::{PhysicsWorld, Vector};
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::Rods;
use rodchain::urdf::{load_str, UrdfLoadOptions, UrdfScene};
use shipped::motor_error_after;

/// How the motors are driven.
#[derive(Clone, Copy)]
enum Drive {
    /// Every target set at t = 0.
    Step(&'static [(&'static str, f64)]),
    /// Every target reached linearly at t = 2 s.
    Ramp(&'static [(&'static str, f64)]),
}

impl Drive {
    fn targets(&self, t: f64) -> Vec<(&'static str, f64)> {
        match self {
            Drive::Step(j) => j.to_vec(),
            Drive::Ramp(j) => j
                .iter()
                .map(|(n, v)| (*n, v * (t / 2.0).min(1.0)))
                .collect(),
        }
    }
    fn name(&self) -> &'static str {
        match self {
            Drive::Step(_) => "step",
            Drive::Ramp(_) => "ramp 2 s",
        }
    }
    fn options(&self) -> String {
        match self {
            Drive::Step(j) => j
                .iter()
                .map(|(n, v)| format!("--target {n}={v}"))
                .collect::<Vec<_>>()
                .join(" "),
            Drive::Ramp(j) => j
                .iter()
                .map(|(n, v)| format!("--ramp {n}={v}@2"))
                .collect::<Vec<_>>()
                .join(" "),
        }
    }
}

const ARM_STEP: Drive = Drive::Step(&[("shoulder", -0.5), ("elbow", 0.5)]);
const ARM_RAMP: Drive = Drive::Ramp(&[("yaw", 1.0), ("shoulder", -0.6), ("elbow", 1.2)]);
const WRIST_STEP: Drive = Drive::Step(&[("wrist_roll", 1.5), ("wrist_pitch", 0.6)]);
const WRIST_RAMP: Drive = Drive::Ramp(&[("wrist_roll", 1.5), ("wrist_pitch", 0.6)]);
const ARMS_STEP: Drive = Drive::Step(&[("q1", -0.6), ("q2", 0.6)]);
const ARMS_RAMP: Drive = Drive::Ramp(&[("q1", -0.6), ("q2", 0.6)]);

/// One row of the table.
struct Row {
    scene: String,
    file: &'static str,
    text: String,
    dt: f64,
    drive: Drive,
    steps: usize,
    payload: Option<&'static str>,
    /// `implicit` or `explicit`.
    coupling: &'static str,
    /// Whether `text` is the shipped file (then `rodchain simulate` reproduces the row).
    shipped: bool,
}

fn world(dt: f64) -> PhysicsWorld {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    world
}

fn run(row: &Row) -> String {
    let (mut w, mut rods) = (world(row.dt), Rods::new());
    let scene = match load_str(
        &row.text,
        row.file,
        &mut w,
        &mut rods,
        &UrdfLoadOptions::default(),
    ) {
        Ok(scene) => scene,
        Err(e) => {
            return format!(
                "| {} | 1/{:.0} | {} | {} | — | refused at load: {e} | | | | | | |",
                row.scene,
                1.0 / row.dt,
                row.drive.name(),
                row.coupling
            )
        }
    };
    let start: Vec<Vector3<f64>> = scene
        .links
        .values()
        .map(|h| vector_to_na(w.bodies[*h].translation()))
        .collect();
    let (mut failed, mut iterations, mut bounded) = (0, Vec::with_capacity(row.steps), true);
    let (mut solve_s, mut world_s) = (0.0, 0.0);
    let mut substep_dt = row.dt;
    let last_second = (1.0 / row.dt) as usize;
    let mut transverse = Vector3::zeros();
    for step in 0..row.steps {
        for (joint, target) in row.drive.targets(step as f64 * row.dt) {
            let _ = scene.set_joint_target(&mut w, joint, target);
        }
        let report = rods.step(&mut w);
        substep_dt = report.substep_dt;
        failed += report.failed;
        iterations.push(report.max_iterations);
        solve_s += report.solve_seconds;
        world_s += report.world_seconds;
        bounded &= scene.links.values().zip(&start).all(|(h, p0)| {
            let p = vector_to_na(w.bodies[*h].translation());
            p.iter().all(|c| c.is_finite()) && (p - p0).norm() < 2.0
        });
        if let (Some(payload), true) = (row.payload, step + last_second >= row.steps) {
            let s = rods.iter().next().and_then(|(_, l)| l.solution());
            if let (Some(s), Some(&h)) = (s, scene.links.get(payload)) {
                // its own mass: rapier's includes the forearm's lumped half (the rod's weight)
                let weight =
                    vector_to_na(w.gravity) * rods.own_mass(&w, h).map_or(f64::NAN, |m| m.0);
                let axis = s.tip.rotation * Vector3::z();
                let e = s.tip_wrench.force - weight;
                transverse += (e - axis * e.dot(&axis)) / (last_second as f64 * weight.norm());
            }
        }
        if !bounded {
            break;
        }
    }
    iterations.sort_unstable();
    let max = iterations.last().copied().unwrap_or(0);
    let median = iterations.get(iterations.len() / 2).copied().unwrap_or(0);
    let settled = format!(
        "{:.1e}{}",
        if row.file == "urdf/two_arms.urdf" {
            two_arms_error(&w, &rods, &scene, substep_dt)
        } else {
            motor_error_after(&w, &rods, &scene, substep_dt)
        },
        if row.payload.is_some() {
            format!(" / {:.1e}", transverse.norm())
        } else {
            String::new()
        }
    );
    let n = iterations.len() as f64;
    let command = if row.shipped {
        format!(
            "`rodchain simulate {} --dt {} --steps {} {}`",
            row.file,
            row.dt,
            row.steps,
            row.drive.options()
        )
    } else {
        "(a variant of the shipped file, made in this example)".to_string()
    };
    format!(
        "| {} | 1/{:.0} | {} | {} | {} | {} | {} | {max} | {median} | {settled} | {:.0} | {:.0} | {command} |",
        row.scene,
        1.0 / row.dt,
        row.drive.name(),
        row.coupling,
        iterations.len(),
        if bounded { "yes" } else { "no" },
        failed,
        1e6 * solve_s / n,
        1e6 * world_s / n,
    )
}

/// The two arms close a loop through the rod, so statics of what a joint carries
/// (`UrdfScene::static_joint_effort`) does not apply: each motor against the moment of the
/// rod's end wrench and its arm's weight about its axis (virtual work), the largest
/// difference over the larger torque.
fn two_arms_error(w: &PhysicsWorld, rods: &Rods, scene: &UrdfScene, step_dt: f64) -> f64 {
    let Some(s) = rods.iter().next().and_then(|(_, l)| l.solution()) else {
        return f64::NAN;
    };
    let ends = [
        (
            "q1",
            "arm1",
            Vector3::zeros(),
            &s.base_wrench,
            s.shape[0].coords,
        ),
        (
            "q2",
            "arm2",
            Vector3::new(0.3, 0.0, 0.0),
            &s.tip_wrench,
            s.tip.translation.vector,
        ),
    ];
    let mut pairs = Vec::new();
    for (joint, arm, pivot, wrench, point) in ends {
        // the arm's own mass (rapier's includes the rod's lumped half, whose weight the rod carries)
        let (mass, com) = rods
            .own_mass(w, scene.links[arm])
            .unwrap_or((f64::NAN, nalgebra::Point3::origin()));
        let weight = vector_to_na(w.gravity) * mass;
        let com = com.coords;
        let rod = -wrench.moment + (point - pivot).cross(&-wrench.force);
        let load = Vector3::y().dot(&(rod + (com - pivot).cross(&weight)));
        let motor = scene
            .joint_motor_effort(w, joint, step_dt)
            .unwrap_or(f64::NAN);
        pairs.push((motor, -load));
    }
    let scale = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    pairs.iter().map(|(m, s)| (m - s).abs()).fold(0.0, f64::max) / scale
}

/// The arm's text with its payload scaled by `factor` in mass (and inertia, as a sphere of
/// the same density).
fn arm_with_payload(text: &str, factor: f64) -> String {
    let mass = 0.5 * factor;
    let inertia = 1.8e-4 * factor.powf(5.0 / 3.0);
    text.replace(
        r#"<inertial><mass value="0.5"/>
      <inertia ixx="1.8e-4" ixy="0" ixz="0" iyy="1.8e-4" iyz="0" izz="1.8e-4"/></inertial>"#,
        &format!(r#"<inertial><mass value="{mass}"/>
      <inertia ixx="{inertia}" ixy="0" ixz="0" iyy="{inertia}" iyz="0" izz="{inertia}"/></inertial>"#),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps = args
        .iter()
        .position(|a| a == "--steps")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000usize);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).expect("a shipped scene");
    let (arm, wrist, arms) = (
        read("flexible_arm.urdf"),
        read("wrist_twist.urdf"),
        read("two_arms.urdf"),
    );
    let mut rows = Vec::new();
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        for (factor, label) in [
            (1.0, "arm, 0.5 kg payload"),
            (0.01, "arm, 5 g payload"),
            (20.0, "arm, 10 kg payload"),
        ] {
            for drive in [ARM_STEP, ARM_RAMP] {
                rows.push(Row {
                    scene: label.into(),
                    file: "urdf/flexible_arm.urdf",
                    text: arm_with_payload(&arm, factor),
                    dt,
                    drive,
                    steps,
                    payload: Some("payload"),
                    coupling: "implicit",
                    shipped: factor == 1.0,
                });
            }
        }
        for (scene, file, text, drives) in [
            (
                "wrist twist",
                "urdf/wrist_twist.urdf",
                &wrist,
                [WRIST_STEP, WRIST_RAMP],
            ),
            (
                "two arms, taut rod",
                "urdf/two_arms.urdf",
                &arms,
                [ARMS_STEP, ARMS_RAMP],
            ),
        ] {
            for drive in drives {
                rows.push(Row {
                    scene: scene.into(),
                    file,
                    text: text.clone(),
                    dt,
                    drive,
                    steps: (steps / 10).max((5.0 / dt) as usize),
                    payload: None,
                    coupling: "implicit",
                    shipped: true,
                });
            }
        }
    }
    // explicit coupling where the user asks for it: refused, since the rods are stiff
    for (file, text, drive) in [
        ("urdf/flexible_arm.urdf", &arm, ARM_STEP),
        ("urdf/wrist_twist.urdf", &wrist, WRIST_STEP),
    ] {
        rows.push(Row {
            scene: file
                .trim_start_matches("urdf/")
                .trim_end_matches(".urdf")
                .replace('_', " "),
            file,
            text: text.replace("segments=\"40\">", "segments=\"40\" coupling=\"explicit\">"),
            dt: 1.0 / 60.0,
            drive,
            steps,
            payload: None,
            coupling: "explicit",
            shipped: false,
        });
    }
    println!("| scene | dt (s) | drive | coupling | steps | bounded | failed rod steps | max iterations | median | settled error: motors / tip force | rods (µs/step) | rapier (µs/step) | reproduce with |");
    println!("|---|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---|");
    for row in &rows {
        println!("{}", run(row));
    }
}
