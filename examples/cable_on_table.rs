//! Loads `urdf/cable_on_table.urdf` (a 1 m cable, n = 100, lying on a table) and drags and
//! lifts it by its gripper, over and over, headless, with friction on the table.
//!
//! `cargo run --release --example cable_on_table [-- --steps N] [--friction MU] [--budget K] [--plot FILE.svg]`
//! (default 1440 steps of 1/60 s, three cycles; issue 19 asks 10⁴ steps without a failed
//! one: `-- --steps 10000`). One cycle of 8 s: the gripper lifts the cable's end by 0.2 m
//! while it drags it 0.3 m along the cable (+x), lowers it, and drags it back, each motion
//! a half cosine; the cable's lifted part hangs as a heavy elastica down to its touch-down
//! and the rest lies on the table, held by friction (μ = 0.3 by default, the cable's
//! coefficient combined with the table's 0.5 by the rod's rule `Min`). A table row every
//! second (the gripper, the cable's contacts, the table's upward and sideways force on it,
//! the gripper's vertical force, the tip, the iterations); then a summary with the failed
//! rod steps, the largest imbalance of the cable's weight against the gripper's and the
//! table's vertical forces, and the time a step (exit code 1 on a failed step).

#[path = "scenes/draw.rs"]
mod draw;

#[path = "scenes/cable_cycle.rs"]
mod cable_cycle;
#[path = "scenes/shipped.rs"]
mod shipped;

use std::time::Instant;

use cable_cycle::targets;
use nalgebra::Point3;
use rodchain::rapier::convert::pose_to_na;
use shipped::load_shipped;

fn main() {
    let mut steps = 1440_usize;
    let mut plot = None;
    let mut friction = 0.3_f64;
    let mut budget = 160_usize;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match (a.as_str(), args.next()) {
            ("--steps", Some(n)) if n.parse::<usize>().is_ok() => steps = n.parse().unwrap_or(0),
            ("--plot", Some(file)) => plot = Some(file),
            ("--budget", Some(n)) if n.parse::<usize>().is_ok() => budget = n.parse().unwrap_or(30),
            ("--friction", Some(mu)) if mu.parse::<f64>().is_ok_and(|m| m >= 0.0) => {
                friction = mu.parse().unwrap_or(0.0);
            }
            _ => {
                eprintln!("usage: cable_on_table [--steps N] [--friction MU] [--budget ITERATIONS] [--plot FILE.svg]");
                std::process::exit(2);
            }
        }
    }
    let (mut world, mut rods, scene) = load_shipped("cable_on_table.urdf", 4, 4);
    // a reversal of the drag turns every lying contact from slipping one way to sticking or
    // slipping the other: the warm solve may need more than the default 30 iterations
    rods.iteration_budget = budget;
    let Some(link) = rods.handle("cable").and_then(|h| rods.get_mut(h)) else {
        eprintln!("cable_on_table: no rod `cable`");
        std::process::exit(2);
    };
    if let Some(c) = link.desc.contact.as_mut() {
        c.friction = friction;
    }
    let rod = &link.desc.rod;
    let weight = rod.material.density * rod.section.area * rod.length * 9.81;
    let dt = f64::from(world.integration_parameters.dt);
    let snapshots = [0.5, 2.0, 4.0, 6.0];
    let mut drawn: Vec<draw::Line> = Vec::new();
    println!("| t (s) | drag (m) | lift (m) | contacts | table: up (N) | table: along x (N) | gripper: up (N) | tip x (m) | tip z (m) | iterations |");
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let (mut failed, mut worst, mut imbalance) = (0, 0, 0.0_f64);
    let started = Instant::now();
    for step in 1..=steps {
        let t = step as f64 * dt;
        let (drag, lift) = targets(t);
        for (joint, target) in [("drag", drag), ("lift", lift)] {
            if let Err(error) = scene.set_joint_target(&mut world, joint, target) {
                eprintln!("cable_on_table: {error}");
                std::process::exit(2);
            }
        }
        let report = rods.step(&mut world);
        failed += report.failed;
        if report.failed > 0 {
            let why = rods
                .by_name("cable")
                .and_then(|c| c.last_error.as_ref().map(|e| e.to_string()))
                .unwrap_or_default();
            eprintln!("t = {t:.3} s (drag {drag:.4}, lift {lift:.4}): failed: {why}");
        }
        worst = worst.max(report.max_iterations);
        let Some(cable) = rods.by_name("cable") else {
            eprintln!("cable_on_table: no rod `cable`");
            std::process::exit(2);
        };
        let Some(s) = cable.solution() else {
            continue;
        };
        let table = cable
            .contacts
            .iter()
            .map(|c| c.contact.force)
            .fold(nalgebra::Vector3::zeros(), |a, f| a + f);
        // the gripper holds the cable up by −(the base wrench's force on the gripper)
        let up = s.base_wrench.force.z;
        imbalance = imbalance.max((up + table.z - weight).abs() / weight);
        if let Some(i) = snapshots
            .iter()
            .position(|x| (x / dt).round() as usize == step)
        {
            let color = draw::snapshot_color(i);
            let grip = pose_to_na(world.bodies[cable.desc.base.body].position());
            let at = Point3::from(grip.translation.vector);
            drawn.push(draw::Line::new(vec![at, s.shape[0]], color, 4));
            drawn.push(
                draw::Line::new(s.shape.clone(), color, 2)
                    .labelled(format!("t = {:.1} s", snapshots[i])),
            );
            if let Some(shape) = cable.shape() {
                drawn.extend(draw::contact_arrows(&shape, 0.05, color));
            }
        }
        if step % 60 != 0 {
            continue;
        }
        let tip = s.tip.translation.vector;
        println!(
            "| {t:.1} | {drag:.3} | {lift:.3} | {} | {:.4} | {:.4} | {up:.4} | {:.4} | {:.4} | {} |",
            cable.contacts.len(),
            table.z,
            table.x,
            tip.x,
            tip.z,
            report.max_iterations
        );
    }
    let micros = started.elapsed().as_secs_f64() * 1e6 / steps.max(1) as f64;
    println!();
    println!(
        "{steps} steps: {failed} failed rod steps; weight against gripper + table at most {imbalance:.1e} off; at most {worst} iterations a step; {micros:.0} µs a step (rods and rapier)."
    );
    if let Some(file) = plot {
        let corner = |x: f64, y: f64| Point3::new(x, y, 0.0);
        let top = vec![
            corner(-0.1, -0.1),
            corner(1.5, -0.1),
            corner(1.5, 0.1),
            corner(-0.1, 0.1),
            corner(-0.1, -0.1),
        ];
        drawn.push(draw::Line::new(top, plotters::style::colors::BLACK, 1));
        let view = draw::View {
            x: -0.1..1.5,
            y: -0.3..0.3,
            z: -0.05..0.3,
            yaw: 0.2,
            pitch: 0.15,
        };
        let title = "cable_on_table: a cable dragged and lifted on a table";
        if let Err(e) = draw::figure(&file, title, &view, &drawn) {
            eprintln!("cable_on_table: {file}: {e}");
            std::process::exit(2);
        }
    }
    if failed > 0 {
        std::process::exit(1);
    }
}
