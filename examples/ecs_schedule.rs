//! A ball clamped to a glass-fibre cantilever, run for 300 ticks by a bare bevy_ecs `Schedule` (no bevy_app), printing JSON lines.

use bevy_ecs::prelude::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};
use rodchain::ecs::{
    add_rod_systems, init_rod_resources, spawn_rod_link, Physics, PhysicsTick, RodLinks, RodSet,
    RodState, RodTicks,
};
use rodchain::math::Wrench;
use rodchain::rapier::convert::{na_to_pose, pose_to_na, vector_to_na};
use rodchain::rapier::{Attachment, Coupling, LinkTip, RodLinkDesc, RodResolution};
use rodchain::rod::{Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};

/// The ball's body, for the report system.
#[derive(Resource)]
struct Ball(rapier3d::prelude::RigidBodyHandle);

/// A user system after [`RodSet::Sync`]: reads every rod's [`RodState`] by query and prints
/// one line every 50 ticks.
fn report(
    ticks: Res<RodTicks>,
    physics: Res<Physics>,
    ball: Res<Ball>,
    rods: Query<(&Name, &RodState)>,
) {
    if ticks.solves % 50 != 0 {
        return;
    }
    let body = &physics.0.bodies[ball.0];
    let p = pose_to_na(body.position()).translation.vector;
    let v = vector_to_na(body.linvel()).norm();
    for (name, state) in &rods {
        let Some(s) = &state.summary else { continue };
        let f = s.tip_reaction.force;
        println!(
            "{{\"tick\": {}, \"rod\": \"{}\", \"ball_m\": [{:.6}, {:.6}, {:.6}], \"speed_m_s\": {:.3e}, \
             \"tip_force_N\": [{:.5}, {:.5}, {:.5}], \"iterations\": {}, \"solve_us\": {:.1}}}",
            ticks.solves,
            name.as_str(),
            p.x,
            p.y,
            p.z,
            v,
            f.x,
            f.y,
            f.z,
            s.iterations,
            state.solve_seconds * 1e6
        );
    }
}

fn main() {
    let rod = Rod {
        length: 0.3,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 2540.0,
        },
    };
    let mass = 0.05;
    let mut physics = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    let wall = physics.insert_body(RigidBodyBuilder::fixed());
    // the rod's base frame: its +z along world +x
    let world_from_base = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0)),
    );
    let radius = 0.01_f64;
    let density = mass / (4.0 / 3.0 * std::f64::consts::PI * radius.powi(3));
    let (ball, _) = physics.insert(
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(
                &(world_from_base * Translation3::new(0.0, 0.0, rod.length)),
            ))
            .can_sleep(false),
        ColliderBuilder::ball(radius as f32).density(density as f32),
    );

    let mut world = World::new();
    init_rod_resources(&mut world, physics);
    world.insert_resource(Ball(ball));
    let desc = RodLinkDesc {
        name: "fibre".into(),
        rod,
        model: None,
        resolution: RodResolution::Segments(20),
        weight: false,
        base_hold: rodchain::solve::BaseCondition::Clamp,
        base: Attachment {
            body: wall,
            body_from_frame: world_from_base,
        },
        tip: LinkTip::Clamp(Attachment {
            body: ball,
            body_from_frame: Isometry3::identity(),
        }),
        coupling: Coupling::Implicit,
        damping: 0.0,
        contact: None,
        stress: None,
    };
    if let Err(e) = spawn_rod_link(&mut world, desc) {
        println!("{{\"error\": \"{e}\"}}");
        return;
    }
    let mut schedule = Schedule::new(PhysicsTick);
    add_rod_systems(&mut schedule);
    schedule.add_systems(report.after(RodSet::Sync).before(RodSet::Step));
    for _ in 0..300 {
        schedule.run(&mut world);
    }

    // the static answer: the ball's weight as a dead load at the tip
    let body = &world.resource::<Physics>().0.bodies[ball];
    let m = f64::from(body.mass());
    let p = pose_to_na(body.position()).translation.vector;
    let link = world
        .resource::<RodLinks>()
        .0
        .by_name("fibre")
        .expect("the link was inserted");
    let problem = Problem {
        world_from_base,
        ..Problem::new(
            rod,
            link.model,
            link.segments,
            TipCondition::Load {
                wrench: Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81 * m)),
                frame: LoadFrame::World,
            },
        )
    };
    match solve(&problem, &SolveParams::default(), None) {
        Ok(s) => {
            let q = s.tip.translation.vector;
            println!(
                "{{\"static_tip_m\": [{:.6}, {:.6}, {:.6}], \"ball_minus_static_m\": {:.3e}, \"steps\": {}}}",
                q.x,
                q.y,
                q.z,
                (p - q).norm(),
                world.resource::<RodTicks>().steps
            );
        }
        Err(e) => println!("{{\"static_error\": \"{e}\"}}"),
    }
}
