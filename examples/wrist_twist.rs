//! Loads `urdf/wrist_twist.urdf` (a steel rod clamped on a stand, its tip in a hand that a two-axis wrist turns), twists and bends it along ramps, and checks the settled motor torques by statics.
//!
//! `cargo run --release --example wrist_twist`: one JSON line every 0.25 s (the wrist's
//! angles and motor torques, the rod's tip position and the moment it takes), then each
//! motor's torque against the static torque of the hand under its weight and the rod's
//! reaction (`UrdfScene::static_joint_effort`).

#[path = "scenes/shipped.rs"]
mod shipped;

use shipped::load_shipped;

fn main() {
    let (mut world, mut rods, scene) = load_shipped("wrist_twist.urdf", 32, 8);
    let dt = f64::from(world.integration_parameters.dt);
    // roll by 1.5 rad (twist) and pitch by 0.6 rad (bend) over 2 s, then hold for 2 s
    let targets = [("wrist_roll", 1.5), ("wrist_pitch", 0.6)];
    let steps = (4.0 / dt).round() as usize;
    for step in 1..=steps {
        let t = step as f64 * dt;
        for (joint, target) in targets {
            if let Err(error) =
                scene.set_joint_target(&mut world, joint, target * (t / 2.0).min(1.0))
            {
                eprintln!("wrist_twist: {error}");
                std::process::exit(2);
            }
        }
        let report = rods.step(&mut world);
        if step % 15 != 0 {
            continue;
        }
        let joints: Vec<String> = targets
            .iter()
            .map(|(j, _)| {
                let q = scene.joint_position(&world, j).unwrap_or(f64::NAN);
                let tau = scene
                    .joint_motor_effort(&world, j, report.substep_dt)
                    .unwrap_or(f64::NAN);
                format!("\"{j}\": [{q:.5}, {tau:.4}]")
            })
            .collect();
        if let Some(s) = rods.by_name("rod").and_then(|l| l.solution()) {
            let (p, m) = (s.tip.translation.vector, s.tip_wrench.moment);
            println!(
                "{{\"time\": {t:.3}, {}, \"tip\": [{:.5}, {:.5}, {:.5}], \"tip_moment\": [{:.4}, {:.4}, {:.4}], \"iterations\": {}}}",
                joints.join(", "),
                p.x,
                p.y,
                p.z,
                m.x,
                m.y,
                m.z,
                report.max_iterations
            );
        }
    }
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
}
