//! A short steel rod (L = 0.1 m, r = 2 mm) clamps a ball to a fixed wall under gravity: the
//! hard case for coupling a stiff massless rod to a light body. The rod runs along world +x
//! and ends at the origin, where f32 positions are finest.
#![allow(dead_code, reason = "each binary uses part of the scene")]

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rodchain::math::Wrench;
use rodchain::rapier::convert::{na_to_pose, pose_to_na};
use rodchain::rapier::{
    Attachment, Coupling, LinkError, LinkTip, RodLinkDesc, RodResolution, Rods,
};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};

/// The steel rod.
pub fn rod() -> Rod {
    Rod {
        length: 0.1,
        section: Section::circle(2e-3),
        material: Material {
            youngs_modulus: 200e9,
            shear_modulus: 80e9,
            density: 7850.0,
        },
    }
}

/// The rod's base frame in W: its +z along world +x, ending at the origin.
pub fn base() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(-rod().length, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0)),
    )
}

/// The steel rod from `wall` (fixed, at [`base`]) clamped to the origin of `tip`, n elements.
pub fn clamp_desc(
    wall: RigidBodyHandle,
    tip: RigidBodyHandle,
    segments: usize,
    coupling: Coupling,
) -> RodLinkDesc {
    RodLinkDesc {
        name: "rod".into(),
        rod: rod(),
        model: None,
        resolution: RodResolution::Segments(segments),
        weight: false,
        base_hold: rodchain::solve::BaseCondition::Clamp,
        base: Attachment {
            body: wall,
            body_from_frame: base(),
        },
        tip: LinkTip::Clamp(Attachment {
            body: tip,
            body_from_frame: Isometry3::identity(),
        }),
        coupling,
        damping: 0.0,
        contact: None,
        stress: None,
    }
}

/// How a run went.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The ball's mass [kg].
    pub mass: f64,
    /// k dt²/m for the rod's lateral tip stiffness 3EI/L³.
    pub lateral_a: f64,
    /// Whether the ball stayed within 1 m of the wall for all steps.
    pub bounded: bool,
    /// |mean position over the last half − static tip| [m].
    pub mean_error: f64,
    /// RMS fluctuation about the mean over the last half [m].
    pub rms: f64,
    /// The static tip deflection |z| [m].
    pub deflection: f64,
}

/// Runs the scene for `steps` steps of 1/60 s with `substeps` rapier substeps.
pub fn run(mass: f64, coupling: Coupling, substeps: usize, steps: usize) -> Outcome {
    run_rod(rod(), mass, 0.01, 0.0, coupling, substeps, steps).expect("rod link")
}

/// [`run`] with another rod, a ball of another radius \[m\] and linear and angular body
/// damping \[1/s\]; the insertion error if the link is refused.
pub fn run_rod(
    rod: Rod,
    mass: f64,
    radius: f64,
    damping: f64,
    coupling: Coupling,
    substeps: usize,
    steps: usize,
) -> Result<Outcome, LinkError> {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.num_solver_iterations = substeps;
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let tip0 = base() * Translation3::new(0.0, 0.0, rod.length);
    let density = mass / (4.0 / 3.0 * std::f64::consts::PI * radius.powi(3));
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(&tip0))
            .linear_damping(damping as f32)
            .angular_damping(damping as f32)
            .can_sleep(false),
        ColliderBuilder::ball(radius as f32).density(density as f32),
    );
    let mut rods = Rods::new();
    let desc = RodLinkDesc {
        rod,
        ..clamp_desc(wall, ball, 20, coupling)
    };
    let handle = rods.insert(&mut world, desc)?;
    let model = rods
        .get(handle)
        .map_or(ElementModel::ThinExtensible, |l| l.model);
    let m = f64::from(world.bodies[ball].mass());
    let load = TipCondition::Load {
        wrench: Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81 * m)),
        frame: LoadFrame::World,
    };
    let reference = solve(
        &Problem {
            world_from_base: base(),
            ..Problem::new(rod, model, 20, load)
        },
        &SolveParams::default(),
        None,
    )
    .expect("static solution");
    let target = reference.tip.translation.vector;
    let dt = f64::from(world.integration_parameters.dt);
    let lateral_a = 3.0 * rod.bending_stiffness_y() / rod.length.powi(3) * dt * dt / m;
    let mut late = Vec::new();
    let mut bounded = true;
    for i in 0..steps {
        rods.step(&mut world);
        let p = pose_to_na(world.bodies[ball].position()).translation.vector;
        if !p.iter().all(|c| c.is_finite()) || (p - target).norm() > 1.0 {
            bounded = false;
            break;
        }
        if i >= steps / 2 {
            late.push(p);
        }
    }
    let n = late.len().max(1) as f64;
    let mean = late.iter().sum::<Vector3<f64>>() / n;
    let rms = (late.iter().map(|p| (p - mean).norm_squared()).sum::<f64>() / n).sqrt();
    Ok(Outcome {
        mass: m,
        lateral_a,
        bounded,
        mean_error: if bounded {
            (mean - target).norm()
        } else {
            f64::INFINITY
        },
        rms: if bounded { rms } else { f64::INFINITY },
        deflection: target.z.abs(),
    })
}
