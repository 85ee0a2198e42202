//! Measures how far rapier's Gauss–Seidel iteration leaves a taut rod's load on its springs when both of the rod's ends are on bodies that joints hold, and prints the table of docs/coupling.md ("Rods between jointed bodies").
//!
//! `cargo run --release --example coupling_held`: `urdf/two_arms.urdf` (two 0.3 kg arms on
//! revolute position motors, a glass-fibre rod clamped to both tips) driven by step targets
//! of ∓0.6 rad for 5 s at 32 substeps and the given sweeps, first with `Rods::held_sweeps`
//! = 0 (the world's sweeps, no substeps for stiffness), then with the default rule. Each row:
//! the settled tension, and the largest |motor − motor law k·(target − q)| over the law: what
//! the springs still carry at rest; and against statics, the moment of the rod's end wrench
//! and the arm's weight about the joint axis.

use nalgebra::Vector3;
use rodchain::rapier::convert::vector_to_na;
use rodchain::rapier::StepReport;

#[path = "scenes/shipped.rs"]
mod shipped;
use shipped::load_shipped;

const TARGETS: [(&str, f64); 2] = [("q1", -0.6), ("q2", 0.6)];

fn row(dt: f64, sweeps: usize, held_sweeps: usize) -> String {
    let (mut w, mut rods, scene) = load_shipped("two_arms.urdf", 32, sweeps);
    w.integration_parameters.dt = dt as f32;
    rods.held_sweeps = held_sweeps;
    let (mut failed, mut report) = (0, StepReport::default());
    for _ in 0..(5.0 / dt).round() as usize {
        for (joint, target) in TARGETS {
            let _ = scene.set_joint_target(&mut w, joint, target);
        }
        report = rods.step(&mut w);
        failed += report.failed;
    }
    let Some(solution) = rods.iter().next().and_then(|(_, l)| l.solution()) else {
        return format!("| 1/{:.0} | {sweeps} | no solution |", 1.0 / dt);
    };
    let ends = [
        (
            Vector3::zeros(),
            &solution.base_wrench,
            solution.shape[0].coords,
            "arm1",
        ),
        (
            Vector3::new(0.3, 0.0, 0.0),
            &solution.tip_wrench,
            solution.tip.translation.vector,
            "arm2",
        ),
    ];
    let (mut law_error, mut statics_error) = (0.0f64, 0.0f64);
    let tension = solution.tip_wrench.force.norm();
    for ((joint, target), (pivot, wrench, point, arm)) in TARGETS.iter().zip(ends) {
        let q = scene.joint_position(&w, joint).unwrap_or(f64::NAN);
        let law = 50.0 * (target - q);
        let motor = scene
            .joint_motor_effort(&w, joint, report.substep_dt)
            .unwrap_or(f64::NAN);
        // statics: the motor balances the moment of the rod's end wrench and the arm's weight
        // the arm's own mass (rapier's includes the rod's lumped half, whose weight the rod carries)
        let (mass, com) = rods
            .own_mass(&w, scene.links[arm])
            .unwrap_or((f64::NAN, nalgebra::Point3::origin()));
        let weight = vector_to_na(w.gravity) * mass;
        let com = com.coords;
        let rod = -wrench.moment + (point - pivot).cross(&-wrench.force);
        let statics = -Vector3::y().dot(&(rod + (com - pivot).cross(&weight)));
        law_error = law_error.max(((motor - law) / law).abs());
        statics_error = statics_error.max(((motor - statics) / statics).abs());
    }
    format!(
        "| 1/{:.0} | {sweeps} | {} | {} × {} | {failed} | {tension:.2} | {law_error:.1e} | {statics_error:.1e} |",
        1.0 / dt,
        if held_sweeps == 0 { "off" } else { "on" },
        report.substeps,
        report.sweeps,
    )
}

fn main() {
    println!("| dt (s) | world's sweeps | held-ends rule | last step: substeps × sweeps | failed rod steps | settled tension (N) | motor vs its law | motor vs statics |");
    println!("|---|---:|---|---|---:|---:|---:|---:|");
    for (dt, sweeps, rule) in [
        (1.0 / 60.0, 8, 0),
        (1.0 / 60.0, 12, 0),
        (1.0 / 60.0, 16, 0),
        (1.0 / 60.0, 24, 0),
        (1.0 / 60.0, 32, 0),
        (1.0 / 120.0, 8, 0),
        (1.0 / 120.0, 12, 0),
        (1.0 / 240.0, 8, 0),
        (1.0 / 60.0, 8, 32),
        (1.0 / 240.0, 8, 32),
    ] {
        println!("{}", row(dt, sweeps, rule));
    }
}
