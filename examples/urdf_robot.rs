//! Loads `urdf/cantilever_arm.urdf` (a shoulder driving an arm with a flexible, loaded forearm), raises the arm along a ramp and prints one JSON line every 10 steps.

#[path = "scenes/shipped.rs"]
mod shipped;

use shipped::load_shipped;

fn main() {
    let (mut world, mut rods, scene) = load_shipped("cantilever_arm.urdf", 8, 4);
    let dt = f64::from(world.integration_parameters.dt);
    // raise the arm by 0.5 rad over 1 s (a negative angle about +y lifts the tip), then hold
    for step in 1..=120_usize {
        let t = step as f64 * dt;
        let target = -0.5 * t.min(1.0);
        if let Err(error) = scene.set_joint_target(&mut world, "shoulder", target) {
            eprintln!("urdf_robot: {error}");
            std::process::exit(2);
        }
        rods.step(&mut world);
        if step % 10 != 0 {
            continue;
        }
        let angle = scene.joint_position(&world, "shoulder").unwrap_or(f64::NAN);
        let torque = scene
            .joint_motor_torque(&world, "shoulder")
            .unwrap_or(f64::NAN);
        let tip = rods
            .by_name("forearm")
            .and_then(|rod| rod.solution())
            .map(|s| s.tip.translation.vector);
        let tip = match tip {
            Some(p) => format!("[{:.6}, {:.6}, {:.6}]", p.x, p.y, p.z),
            None => "null".into(),
        };
        println!(
            "{{\"time\": {t:.4}, \"target\": {target:.4}, \"shoulder\": {angle:.6}, \"torque\": {torque:.5}, \"forearm_tip\": {tip}}}"
        );
    }
}
