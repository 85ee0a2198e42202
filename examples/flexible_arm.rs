//! Loads `urdf/flexible_arm.urdf` (a three-joint arm whose flexible forearm carries a payload), moves it along ramps, lets it settle, and checks the settled state by statics.
//!
//! `cargo run --release --example flexible_arm`: one JSON line every 0.5 s (joint angles and
//! motor torques, the payload's position, the forearm's tip force and iterations), then the
//! settled checks: each motor's torque against the static torque of what it carries
//! (`UrdfScene::static_joint_effort`), and the forearm's tip force against the payload's
//! weight.

#[path = "scenes/shipped.rs"]
mod shipped;

use rodchain::rapier::convert::vector_to_na;
use shipped::load_shipped;

fn main() {
    let (mut world, mut rods, scene) = load_shipped("flexible_arm.urdf", 32, 8);
    let dt = f64::from(world.integration_parameters.dt);
    // turn by 1 rad, lift the upper arm by 0.6 rad and bend the elbow by 1.2 rad over 2 s,
    // then hold for 3 s
    let targets = [("yaw", 1.0), ("shoulder", -0.6), ("elbow", 1.2)];
    let steps = (5.0 / dt).round() as usize;
    let mut worst = 0;
    for step in 1..=steps {
        let t = step as f64 * dt;
        for (joint, target) in targets {
            if let Err(error) =
                scene.set_joint_target(&mut world, joint, target * (t / 2.0).min(1.0))
            {
                eprintln!("flexible_arm: {error}");
                std::process::exit(2);
            }
        }
        let report = rods.step(&mut world);
        worst = worst.max(report.max_iterations);
        if report.failed > 0 {
            eprintln!("flexible_arm: a rod failed at step {step}");
        }
        if step % 30 != 0 {
            continue;
        }
        let angles: Vec<String> = targets
            .iter()
            .map(|(j, _)| {
                let q = scene.joint_position(&world, j).unwrap_or(f64::NAN);
                let tau = scene
                    .joint_motor_effort(&world, j, report.substep_dt)
                    .unwrap_or(f64::NAN);
                format!("\"{j}\": [{q:.5}, {tau:.4}]")
            })
            .collect();
        let payload = vector_to_na(world.bodies[scene.links["payload"]].translation());
        let rod = rods.by_name("forearm").and_then(|l| l.solution());
        let force = rod.map_or([f64::NAN; 3], |s| {
            let f = s.tip_wrench.force;
            [f.x, f.y, f.z]
        });
        println!(
            "{{\"time\": {t:.3}, {}, \"payload\": [{:.5}, {:.5}, {:.5}], \"tip_force\": [{:.4}, {:.4}, {:.4}], \"iterations\": {}}}",
            angles.join(", "),
            payload.x,
            payload.y,
            payload.z,
            force[0],
            force[1],
            force[2],
            report.max_iterations
        );
    }
    println!("settled after {steps} steps; the most Newton iterations in a step: {worst}");
    for (joint, _) in targets {
        let motor = scene.joint_motor_torque(&world, joint).unwrap_or(f64::NAN);
        let statics = scene
            .static_joint_effort(&world, &rods, joint)
            .unwrap_or(f64::NAN);
        println!(
            "{joint}: motor {motor:.5} N·m, statics {statics:.5} N·m, relative difference {:.1e}",
            ((motor - statics) / statics).abs()
        );
    }
    // the payload's own mass: rapier's includes half the forearm, lumped (its weight is the rod's)
    let mass = rods
        .own_mass(&world, scene.links["payload"])
        .map_or(f64::NAN, |m| m.0);
    let weight = vector_to_na(world.gravity) * mass;
    if let Some(s) = rods.by_name("forearm").and_then(|l| l.solution()) {
        // the payload hangs on the rod alone: the rod's tip force is its weight
        println!(
            "forearm tip force {:?} N against the payload's weight {:?} N: |difference| / |weight| = {:.1e}",
            s.tip_wrench.force.as_slice(),
            weight.as_slice(),
            (s.tip_wrench.force - weight).norm() / weight.norm()
        );
    }
}
