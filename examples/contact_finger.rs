//! Loads `urdf/contact_finger.urdf` (a flexible finger on a revolute knuckle above a table)
//! and presses the finger onto the table and lifts it again, over and over, headless.
//!
//! `cargo run --release --example contact_finger [-- --steps N] [--friction MU] [--plot FILE.svg]` (default
//! 2400 steps of 1/60 s, ten presses): the knuckle's target follows θ(t) = 0.75·(1 − cos(2πt/4 s))/2 rad;
//! the straight finger would reach the table at 0.524 rad, so for about half of each press
//! it lies bent on the table, its tip sliding outwards and back (frictionless contact by
//! default; `--friction MU` gives the finger μ_rod = MU, combined with the table's 0.5 by
//! the rod's rule `Min`, `docs/contact.md`). A table row every 0.5 s (the knuckle's angle and motor torque, the
//! finger's contacts and the table's upward force on it, the tip, the solve's iterations),
//! then a summary with the failed rod steps (exit code 1 if any). `--plot` draws the finger,
//! its hub and the table's top at four times of the first press, each contact force (the
//! table's on the finger) as an arrow from its point (1 cm per N, `draw::contact_arrows`).

#[path = "scenes/draw.rs"]
mod draw;

#[path = "scenes/shipped.rs"]
mod shipped;

use nalgebra::Point3;
use rodchain::rapier::convert::pose_to_na;
use shipped::load_shipped;

fn main() {
    let mut steps = 2400_usize;
    let mut plot = None;
    let mut friction = 0.0_f64;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--steps", Some(n)) if n.parse::<usize>().is_ok() => steps = n.parse().unwrap_or(0),
            ("--plot", Some(file)) => plot = Some(file),
            ("--friction", Some(mu)) if mu.parse::<f64>().is_ok_and(|m| m >= 0.0) => {
                friction = mu.parse().unwrap_or(0.0);
            }
            _ => {
                eprintln!("usage: contact_finger [--steps N] [--friction MU] [--plot FILE.svg]");
                std::process::exit(2);
            }
        }
    }
    // the first press: lowered, just touching (1.25 s), pressed hardest (2 s), lifted off (3 s)
    let snapshots = [0.75, 1.25, 2.0, 3.0];
    let mut drawn: Vec<draw::Line> = Vec::new();
    let (mut world, mut rods, scene) = load_shipped("contact_finger.urdf", 32, 8);
    if let Some(c) = rods
        .handle("finger")
        .and_then(|h| rods.get_mut(h))
        .and_then(|l| l.desc.contact.as_mut())
    {
        c.friction = friction;
    }
    let dt = f64::from(world.integration_parameters.dt);
    println!("| t (s) | knuckle (rad) | motor torque (N·m) | contacts | table force (N) | tip x (m) | tip z (m) | iterations |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|");
    let (mut failed, mut worst, mut pressed, mut most_force) = (0, 0, 0, 0.0_f64);
    for step in 1..=steps {
        let t = step as f64 * dt;
        let target = 0.75 * 0.5 * (1.0 - (std::f64::consts::TAU * t / 4.0).cos());
        if let Err(error) = scene.set_joint_target(&mut world, "knuckle", target) {
            eprintln!("contact_finger: {error}");
            std::process::exit(2);
        }
        let report = rods.step(&mut world);
        failed += report.failed;
        worst = worst.max(report.max_iterations);
        let Some(finger) = rods.by_name("finger") else {
            eprintln!("contact_finger: no rod `finger`");
            std::process::exit(2);
        };
        let force = finger
            .contacts
            .iter()
            .map(|c| c.contact.force.z)
            .sum::<f64>()
            + 0.0;
        if !finger.contacts.is_empty() {
            pressed += 1;
        }
        most_force = most_force.max(force);
        if let Some(i) = snapshots
            .iter()
            .position(|s| (s / dt).round() as usize == step)
        {
            let color = draw::snapshot_color(i);
            if let Some(sol) = finger.solution() {
                let hub = pose_to_na(world.bodies[finger.desc.base.body].position());
                let knuckle = Point3::from(hub.translation.vector);
                drawn.push(draw::Line::new(vec![knuckle, sol.shape[0]], color, 4));
                drawn.push(
                    draw::Line::new(sol.shape.clone(), color, 2)
                        .labelled(format!("t = {:.2} s", snapshots[i])),
                );
            }
            // the table's force on the finger, 1 cm per newton
            if let Some(shape) = finger.shape() {
                drawn.extend(draw::contact_arrows(&shape, 0.01, color));
            }
        }
        if step % 30 != 0 || step > 600 && step + 30 <= steps {
            continue;
        }
        let q = scene.joint_position(&world, "knuckle").unwrap_or(f64::NAN);
        let tau = scene
            .joint_motor_effort(&world, "knuckle", report.substep_dt)
            .unwrap_or(f64::NAN);
        let tip = finger
            .solution()
            .map_or([f64::NAN; 3], |s| s.tip.translation.vector.into());
        println!(
            "| {t:.2} | {q:.4} | {tau:.4} | {} | {force:.4} | {:.5} | {:.5} | {} |",
            finger.contacts.len(),
            tip[0],
            tip[2],
            report.max_iterations
        );
    }
    println!();
    println!(
        "{steps} steps: {failed} failed rod steps, {pressed} in contact; largest table force {most_force:.4} N; at most {worst} iterations a step."
    );
    if let Some(file) = plot {
        // the table's top, z = 0 from x = 0.1 (drawn to 0.5)
        let corner = |x: f64, y: f64| Point3::new(x, y, 0.0);
        let top = vec![
            corner(0.1, -0.1),
            corner(0.5, -0.1),
            corner(0.5, 0.1),
            corner(0.1, 0.1),
            corner(0.1, -0.1),
        ];
        drawn.push(draw::Line::new(top, plotters::style::colors::BLACK, 1));
        let view = draw::View {
            x: -0.05..0.5,
            y: -0.1..0.1,
            z: -0.05..0.2,
            yaw: 0.25,
            pitch: 0.15,
        };
        let title = "contact_finger: a flexible finger pressed onto a table";
        if let Err(e) = draw::figure(&file, title, &view, &drawn) {
            eprintln!("contact_finger: {file}: {e}");
            std::process::exit(2);
        }
    }
    if failed > 0 {
        std::process::exit(1);
    }
}
