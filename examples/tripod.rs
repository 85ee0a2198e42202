//! Loads `urdf/tripod.urdf` (three glass-fibre rods on lifted carriages holding a platform), moves the carriages along ramps, prints the platform's pose, checks the settled pose against an independent equilibrium by shooting, and measures the stepping envelope (`--envelope`).
//!
//! `cargo run --release --example tripod`: one JSON line every 0.25 s (the carriages'
//! positions, the platform's position and rotation vector, the rods' Newton iterations), then
//! the settled platform pose against the three rods' equilibrium with the platform's balance
//! solved together by shooting, as a Markdown table (`--summary`: the table alone).
//! `--envelope [--steps N]` prints the stepping-envelope table
//! (dt 1/60 and 1/240 s, step targets and 2 s ramps, 10⁴ steps a row by default; and the
//! step without the carriages' force limit). The picture: `examples/scene_picture.rs`.

#[path = "scenes/shooting.rs"]
mod shooting;
#[path = "scenes/tripod.rs"]
mod tripod;

use nalgebra::Isometry3;
use rapier3d::prelude::{PhysicsWorld, Vector};
use tripod::{Tripod, LIFTS};

/// The carriages' move \[m\]: lift1 up, lift2 down, lift3 held.
const MOVE: [f64; 3] = [0.03, -0.015, 0.0];
/// The rods' length \[m\], the scale of the pose errors.
const LENGTH: f64 = 0.4;
/// A run is bounded while the platform stays this close to where it started \[m\] (a step
/// target without the carriages' force limit whips it 0.28 m out before it settles).
const BOUND: f64 = 0.5;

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

/// The targets at time `t`: `ramp` seconds from 0 to [`MOVE`] (a step for 0).
fn targets(ramp: f64, t: f64) -> [f64; 3] {
    let s = if ramp > 0.0 { (t / ramp).min(1.0) } else { 1.0 };
    MOVE.map(|m| m * s)
}

/// The platform pose's distance from the reference: |Δp|/L and the angle between them
/// (rad; at the platform's radius 0.06 m an angle moves the tips by 0.15 L per rad).
fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm() / LENGTH,
        (a.rotation.inverse() * b.rotation).angle(),
    )
}

fn rotation_vector(p: &Isometry3<f64>) -> [f64; 3] {
    let v = p.rotation.scaled_axis();
    [v.x, v.y, v.z]
}

/// A variant of the shipped file.
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Shipped,
    /// The carriages' motors without `max_force`.
    Unlimited,
    /// The rods with `coupling="explicit"`.
    Explicit,
}

/// One envelope row: `steps` steps at `dt` with a step (`ramp` 0) or a ramp.
fn envelope_row(dt: f64, ramp: f64, steps: usize, variant: Variant) -> Result<String, String> {
    let shipped = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(tripod::FILE),
    )
    .map_err(|e| e.to_string())?;
    let (label, text) = match variant {
        Variant::Shipped => ("tripod", shipped),
        Variant::Unlimited => (
            "tripod, no force limit",
            shipped.replace(" max_force=\"20\"", ""),
        ),
        Variant::Explicit => (
            "tripod, explicit coupling",
            shipped.replace("segments=\"50\"", "segments=\"50\" coupling=\"explicit\""),
        ),
    };
    let drive = if ramp > 0.0 {
        format!("ramp {ramp} s")
    } else {
        "step".into()
    };
    let mut w = world(dt);
    let (rods, scene) = match Tripod::load_text(&mut w, Some(&text)) {
        Ok(loaded) => loaded,
        Err(e) => {
            return Ok(format!(
                "| {label} | 1/{:.0} | {drive} | — | refused at load: {e} | | | | | | | | |",
                1.0 / dt
            ))
        }
    };
    let mut t = Tripod {
        world: w,
        rods,
        scene,
    };
    let (mut failed, mut iterations, mut bounded) = (0, Vec::with_capacity(steps), true);
    let (mut rods_s, mut world_s) = (0.0, 0.0);
    let start = t.platform().translation.vector;
    for step in 0..steps {
        let report = t.step(&targets(ramp, step as f64 * dt))?;
        failed += report.failed;
        iterations.push(report.max_iterations);
        rods_s += report.solve_seconds;
        world_s += report.world_seconds;
        let p = t.platform().translation.vector;
        bounded &= p.iter().all(|c| c.is_finite()) && (p - start).norm() < BOUND;
        if !bounded {
            break;
        }
    }
    iterations.sort_unstable();
    let settled = match t.reference() {
        Ok((pose, _)) => {
            let (dp, angle) = pose_error(&t.platform(), &pose);
            format!("{dp:.1e} / {angle:.1e}")
        }
        Err(e) => format!(
            "no reference: {e} (platform at {:.4?}, rotation vector {:.3?})",
            t.platform().translation.vector.as_slice(),
            rotation_vector(&t.platform())
        ),
    };
    let n = iterations.len() as f64;
    let drive = if ramp > 0.0 {
        format!("ramp {ramp} s")
    } else {
        "step".into()
    };
    let options: Vec<String> = LIFTS
        .iter()
        .zip(MOVE)
        .filter(|(_, m)| *m != 0.0)
        .map(|(j, m)| {
            if ramp > 0.0 {
                format!("--ramp {j}={m}@{ramp}")
            } else {
                format!("--target {j}={m}")
            }
        })
        .collect();
    let command = if variant == Variant::Shipped {
        format!(
            "`rodchain simulate {} --dt {dt} --steps {steps} {}`",
            tripod::FILE,
            options.join(" ")
        )
    } else {
        "(a variant of the shipped file, made in this example)".into()
    };
    Ok(format!(
        "| {label} | 1/{:.0} | {drive} | {} | {} | {failed} | {} | {} | {settled} | {:.1e} | {:.0} | {:.0} | {command} |",
        1.0 / dt,
        iterations.len(),
        if bounded { "yes" } else { "no" },
        iterations.last().copied().unwrap_or(0),
        iterations.get(iterations.len() / 2).copied().unwrap_or(0),
        t.balance(),
        1e6 * rods_s / n,
        1e6 * world_s / n,
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
    };
    if args.iter().any(|a| a == "--envelope") {
        let steps = value("--steps")
            .and_then(|s| s.parse().ok())
            .unwrap_or(10_000);
        println!("| scene | dt (s) | drive | steps | bounded | failed rod steps | max iterations | median | settled pose − reference: \\|Δp\\|/L / angle (rad) | balance residual / weight | rods (µs/step) | rapier (µs/step) | reproduce with |");
        println!("|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---|");
        for dt in [1.0 / 60.0, 1.0 / 240.0] {
            for ramp in [0.0, 2.0] {
                println!("{}", envelope_row(dt, ramp, steps, Variant::Shipped)?);
            }
        }
        for dt in [1.0 / 60.0, 1.0 / 240.0] {
            println!("{}", envelope_row(dt, 0.0, steps, Variant::Unlimited)?);
        }
        println!(
            "{}",
            envelope_row(1.0 / 60.0, 0.0, steps, Variant::Explicit)?
        );
        return Ok(());
    }
    let summary = args.iter().any(|a| a == "--summary");
    let dt = 1.0 / 60.0;
    let mut t = Tripod::load(world(dt))?;
    let start = t.platform();
    let (mut failed, mut max_iterations) = (0, 0);
    // 1 s at rest, the 2 s ramp, 7 s to settle (the platform's slowest mode decays in ~0.7 s)
    let steps = (10.0 / dt) as usize;
    for step in 1..=steps {
        let time = step as f64 * dt;
        let report = t.step(&targets(2.0, time - 1.0).map(|v| if time < 1.0 { 0.0 } else { v }))?;
        failed += report.failed;
        max_iterations = max_iterations.max(report.max_iterations);
        if report.failed > 0 {
            eprintln!("tripod: a rod failed at step {step}");
        }
        if !summary && step % 15 == 0 {
            let p = t.platform();
            println!(
                "{{\"time\": {time:.3}, \"lifts\": {:?}, \"platform\": {:?}, \"rotation_vector\": {:?}, \"iterations\": {}}}",
                t.lifts(),
                p.translation.vector.as_slice(),
                rotation_vector(&p),
                report.max_iterations
            );
        }
    }
    let (pose, residual) = t.reference()?;
    let (dp, angle) = pose_error(&t.platform(), &pose);
    let (moved, tilted) = pose_error(&start, &t.platform());
    let show = |p: &Isometry3<f64>| {
        let v = p.translation.vector;
        let r = rotation_vector(p);
        format!(
            "({:.5}, {:.5}, {:.5}) m, rotation vector ({:.5}, {:.5}, {:.5})",
            v.x, v.y, v.z, r[0], r[1], r[2]
        )
    };
    println!("| the platform, lift1 +30 mm and lift2 −15 mm over 2 s, settled 7 s (1/60 s steps) | value |");
    println!("|---|---|");
    println!("| settled pose | {} |", show(&t.platform()));
    println!(
        "| the shooting reference (residual {residual:.1e}) | {} |",
        show(&pose)
    );
    println!(
        "| moved from its start \\|Δp\\| / tilted | {:.4} m / {tilted:.4} rad |",
        moved * LENGTH
    );
    println!("| settled − reference: \\|Δp\\|/L / angle | {dp:.1e} / {angle:.1e} rad |");
    println!("| balance residual / weight | {:.1e} |", t.balance());
    println!("| rod steps failed / max Newton iterations | {failed} / {max_iterations} |");
    Ok(())
}
