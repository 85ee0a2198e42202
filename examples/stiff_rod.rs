//! A short steel rod clamps a light ball to a fixed wall under gravity: steps a rapier world
//! at dt = 1/60 and prints the ball's settling against the static solution.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rodchain::math::Wrench;
use rodchain::rapier::convert::{na_to_pose, pose_to_na};
use rodchain::rapier::{Attachment, Coupling, LinkTip, RodLinkDesc, RodResolution, Rods};
use rodchain::rod::{Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mass: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.01);
    let coupling = if args.get(2).map(|s| s.as_str()) == Some("explicit") {
        Coupling::Explicit
    } else {
        Coupling::Implicit
    };
    let steps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(600);
    let rod = Rod {
        length: 0.1,
        section: Section::circle(2e-3),
        material: Material {
            youngs_modulus: 200e9,
            shear_modulus: 80e9,
            density: 7850.0,
        },
    };
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_internal_pgs_iterations =
        args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1);
    world.integration_parameters.num_solver_iterations =
        args.get(5).and_then(|s| s.parse().ok()).unwrap_or(4);
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    // the rod's base frame: its +z along world +x
    let shift: f64 = args.get(7).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let base = Isometry3::from_parts(
        Translation3::new(-shift, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0)),
    );
    let tip0 = base * Translation3::new(0.0, 0.0, rod.length);
    let radius = 0.01_f32;
    let density = (mass / (4.0 / 3.0 * std::f64::consts::PI * f64::from(radius).powi(3))) as f32;
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(&tip0))
            .can_sleep(false),
        ColliderBuilder::ball(radius).density(density),
    );
    let mut rods = Rods::new();
    let desc = RodLinkDesc {
        name: "rod".into(),
        rod,
        model: None,
        resolution: RodResolution::Segments(20),
        weight: false,
        base: Attachment {
            body: wall,
            body_from_frame: base,
        },
        tip: LinkTip::Clamp(Attachment {
            body: ball,
            body_from_frame: Isometry3::identity(),
        }),
        coupling,
    };
    let h = rods.insert(&mut world, desc).expect("insert");
    let m_body = f64::from(world.bodies[ball].mass());
    // the static answer: the ball's weight as a dead load at the tip
    let stat = solve(
        &Problem {
            world_from_base: base,
            ..Problem::new(
                rod,
                rods.get(h).unwrap().model,
                20,
                TipCondition::Load {
                    wrench: Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81 * m_body)),
                    frame: LoadFrame::World,
                },
            )
        },
        &SolveParams::default(),
        None,
    )
    .expect("static");
    let k_lat = 3.0 * rod.bending_stiffness_y() / rod.length.powi(3);
    let dt = f64::from(world.integration_parameters.dt);
    println!(
        "mass {m_body:.4} kg, lateral k {k_lat:.1} N/m, k dt²/m = {:.2}, axial k dt²/m = {:.3e}",
        k_lat * dt * dt / m_body,
        rod.axial_stiffness() / rod.length * dt * dt / m_body
    );
    let mut max_dev: f64 = 0.0;
    let mut late: Vec<Vector3<f64>> = Vec::new();
    if let Some(z) = args.get(6).and_then(|s| s.parse::<f64>().ok()) {
        rods.damping_ratio = z;
    }
    for i in 0..steps {
        let r = rods.step(&mut world);
        let p = pose_to_na(world.bodies[ball].position()).translation.vector;
        let dev = (p - stat.tip.translation.vector).norm();
        if i > steps / 2 {
            max_dev = max_dev.max(dev);
            late.push(p);
        }
        if i < 5 || i % (steps / 10).max(1) == 0 || !dev.is_finite() {
            let link = rods.get(h).unwrap();
            let f = link.tip_reaction().map(|w| w.force).unwrap_or_default();
            println!("step {i}: p = {:.3?}, deviation {:.3e} m, iterations {}, failed {}, force on ball {:.3?} err {:?}", p.as_slice(), dev, r.max_iterations, r.failed, f.as_slice(), link.last_error.as_ref().map(|e| e.to_string()));
        }
        if !dev.is_finite() || dev > 1.0 {
            println!("UNBOUNDED at step {i}");
            return;
        }
    }
    let mean = late.iter().sum::<Vector3<f64>>() / late.len().max(1) as f64;
    let rms = (late.iter().map(|p| (p - mean).norm_squared()).sum::<f64>()
        / late.len().max(1) as f64)
        .sqrt();
    println!(
        "late mean - static = {:?}, rms fluctuation {rms:.3e} m",
        (mean - stat.tip.translation.vector).as_slice()
    );
    println!(
        "static tip z = {:.9}; late max deviation {:.3e} m (static deflection {:.3e} m)",
        stat.tip.translation.z,
        max_dev,
        stat.tip.translation.z.abs()
    );
}
