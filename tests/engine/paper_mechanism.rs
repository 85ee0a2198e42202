//! The paper's compliant parallel manipulator (CZ18 §5) in a rapier world: over
//! q1 ∈ [0, 0.8] the rods' effective length, their guide forces and the end-effector agree
//! with the fixed–guided closed form, and the actuator torque read from rapier is the
//! virtual-work torque of the closed form's guide forces (signed).

use rodchain_reference as reference;

#[path = "../common/manipulator.rs"]
mod manipulator;

use manipulator::{build, rod, H0, L0, R0};
use nalgebra::Vector3;

const Q1: [f64; 9] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

#[test]
fn manipulator_matches_fixed_guided_closed_form_and_virtual_work_over_q1() {
    let mut m = build(50);
    let ei = rod().bending_stiffness_y();
    for target in Q1 {
        m.set_q1(target);
        let steps = m.settle(900);
        let q1 = m.q1();
        // the ideal guide point for the q1 rapier reached, relative to the clamp
        let (x, z) = (R0 * q1.sin(), H0 - R0 * (1.0 - q1.cos()));
        let mut virtual_work = 0.0;
        for (i, h) in m.rod_handles.clone().into_iter().enumerate() {
            let link = m.rods.get(h).expect("rod");
            let s = link.solution().unwrap_or_else(|| {
                panic!(
                    "q1 = {target}: rod {i} never converged: {:?}",
                    link.last_error
                )
            });
            assert!(
                link.last_error.is_none(),
                "q1 = {target}: rod {i}: {:?}",
                link.last_error
            );
            let l = s.state.length;
            // the motor must hold the guides' generalised force F·∂p/∂q1, F the closed
            // form's lateral force (the guide force has no component along the guide axis,
            // ≈ z: the platform tilts by ~1e-4 rad)
            let dp = Vector3::new(R0 * q1.cos(), 0.0, -R0 * q1.sin());
            if x.abs() < 1e-12 {
                assert!((l - H0).abs() < 1e-6, "q1 = 0: straight rod length {l}");
                continue;
            }
            let exact = reference::guided::fixed_guided_through(ei, x, z).expect("closed form");
            // 1e-4 m asked; the chain's n = 50 error is ~7e-5·l ≈ 6e-6 m, the platform's
            // tilt under the rods' load ~1e-4 rad·0.035 m
            assert!(
                (l - exact.effective_length).abs() < 1e-4,
                "q1 = {target}: l = {l}, closed form {} ({steps} steps)",
                exact.effective_length
            );
            // the lateral force against the closed form, signed: P ∝ EI/l², so the 6e-6 m
            // error of l is 1.5e-4 of P, and the platform's 1e-4 rad tilt turns 1e-4 of it
            let f = s.tip_wrench.force;
            assert!(
                (f.x - exact.lateral_force).abs() < 2e-3 * exact.lateral_force.abs(),
                "q1 = {target}: rod {i}: lateral guide force {} N, closed form {} N",
                f.x,
                exact.lateral_force
            );
            if i == 0 {
                let want = Vector3::new(x, 0.0, z + (L0 - exact.effective_length));
                let got = m.end_effector();
                assert!(
                    (got - want).norm() < 1e-4,
                    "q1 = {target}: end-effector {got:?}, closed form {want:?}"
                );
            }
            virtual_work += exact.lateral_force * dp.x;
        }
        let torque = m.actuator_torque();
        if virtual_work.abs() > 1e-6 {
            let rel = (torque - virtual_work).abs() / virtual_work.abs();
            assert!(rel < 0.01, "q1 = {target}: actuator torque {torque} N·m, virtual work {virtual_work} N·m ({rel:e})");
        } else {
            assert!(torque.abs() < 1e-3, "q1 = 0: actuator torque {torque}");
        }
    }
}

/// The same mechanism loaded from the shipped `urdf/planar_manipulator.urdf` (impulse joints,
/// the parallelogram closed by a `rodchain:loop_joint`, 32 substeps × 8 sweeps): the rods'
/// effective length and free end agree with the fixed–guided closed form at the guide
/// position rapier reached (the loop's joints are compliant, so the reference follows the
/// actual guide), the guide carries no axial force, and the q1 motor torque read from rapier
/// equals the virtual-work torque of the rod reactions within 1 %.
#[test]
fn shipped_urdf_manipulator_matches_closed_form_and_virtual_work() {
    use rapier3d::prelude::{PhysicsWorld, Vector};
    use rodchain::rapier::Rods;
    use rodchain::urdf::{load, UrdfLoadOptions};
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = 32;
    world.integration_parameters.num_internal_pgs_iterations = 8;
    let mut rods = Rods::new();
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/planar_manipulator.urdf");
    let scene = load(&path, &mut world, &mut rods, &UrdfLoadOptions::default())
        .expect("the shipped URDF loads");
    let ei = rod().bending_stiffness_y();
    for target in [0.2, 0.5, 0.8] {
        scene
            .set_joint_target(&mut world, "q1", target)
            .expect("q1 motor");
        for _ in 0..180 {
            rods.step(&mut world);
        }
        let q1 = scene.joint_position(&world, "q1").expect("q1");
        let torque = scene.joint_motor_torque(&world, "q1").expect("q1 torque");
        let mut virtual_work = 0.0;
        for (name, y) in manipulator::RODS {
            let link = rods.by_name(name).expect("rod");
            assert!(
                link.last_error.is_none(),
                "q1 = {target}: {name}: {:?}",
                link.last_error
            );
            let s = link.solution().expect("solution");
            let guide = s.tip;
            let (x, z) = (guide.translation.x, guide.translation.z);
            assert!(
                (guide.translation.y - y).abs() < 1e-6,
                "{name}: guide off its plane"
            );
            let exact = reference::guided::fixed_guided_through(ei, x, z).expect("closed form");
            let l = s.state.length;
            // the guide's tilt (~1e-4 rad at these settings) is outside the closed form
            assert!(
                (l - exact.effective_length).abs() < 1e-4,
                "q1 = {target}: {name}: l = {l}, closed form {}",
                exact.effective_length
            );
            // the free end lies along the guide's actual axis (the loop tilts the platform by
            // up to 5e-3 rad under the rods' 95 N at q1 = 0.8, which moves the end 1.6e-4 m)
            let axis = guide.rotation * nalgebra::Vector3::z();
            let end = s.end.expect("guide end").translation.vector;
            let want = guide.translation.vector + axis * (L0 - exact.effective_length);
            assert!(
                (end - want).norm() < 1e-4,
                "q1 = {target}: {name}: end {end:?}, closed form {want:?}"
            );
            let f = s.tip_wrench.force;
            // the guide's lateral force against the closed form, signed; the platform's tilt
            // (up to 5e-3 rad at q1 = 0.8, outside the closed form) changes it by up to 0.9 %
            assert!(
                (f.x - exact.lateral_force).abs() < 2e-2 * exact.lateral_force.abs(),
                "q1 = {target}: {name}: lateral guide force {} N, closed form {} N",
                f.x,
                exact.lateral_force
            );
            virtual_work += f.dot(&nalgebra::Vector3::new(R0 * q1.cos(), 0.0, -R0 * q1.sin()));
        }
        // signed: the motor holds the generalised force of the rods on the platform,
        // τ₁ = Σ f·∂p/∂q₁ (f the guides' force on the rods), about +y as rapier3d-urdf
        // builds the joint from the file's axis
        let rel = (torque - virtual_work).abs() / virtual_work.abs();
        assert!(rel < 0.01, "q1 = {target}: motor torque {torque} N·m against virtual work {virtual_work} N·m ({rel:e})");
    }
}
