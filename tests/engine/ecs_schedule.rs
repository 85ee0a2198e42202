//! The rod systems on a bare `World` + `Schedule` (no bevy_app): every system runs once per
//! tick, solve before step; a ball clamped to a glass-fibre cantilever settles where the
//! static solver puts a tip carrying the ball's weight; the rod's entity is found by name
//! and by handle, and its state read by a query.

use bevy_ecs::prelude::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle, Vector};
use rodchain::ecs::{
    add_rod_systems, init_rod_resources, spawn_rod_link, Physics, PhysicsTick, RodLinkComponent,
    RodLinks, RodSet, RodState, RodTicks,
};
use rodchain::math::Wrench;
use rodchain::rapier::convert::{na_to_pose, pose_to_na, vector_to_na};
use rodchain::rapier::{Attachment, Coupling, LinkTip, RodLinkDesc, RodResolution};
use rodchain::rod::{Material, Rod, Section};
use rodchain::solve::{solve, LoadFrame, Problem, SolveParams, TipCondition};

const NAME: &str = "fibre";
const G: f64 = 9.81;

/// The glass-fibre rod of CZ18 Table 1 (r = 1 mm, E = 56 GPa, G = 21.5 GPa), 0.3 m long:
/// EI = 0.0440 N·m², lateral tip stiffness 3EI/L³ = 4.89 N/m.
fn fibre() -> Rod {
    Rod {
        length: 0.3,
        section: Section::circle(1e-3),
        material: Material {
            youngs_modulus: 56e9,
            shear_modulus: 21.5e9,
            density: 2540.0,
        },
    }
}

/// The rod's base frame on the fixed body at the origin: its +z along world +x.
fn world_from_base() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0)),
    )
}

/// A fixed body at the origin, a 0.05 kg ball (r = 1 cm) clamped to the tip of [`fibre`]
/// (PL²/EI = 1.0: a large deflection), gravity −z; the rod systems in a fresh schedule.
struct Scene {
    world: World,
    schedule: Schedule,
    ball: RigidBodyHandle,
    rod: Entity,
}

fn scene() -> Scene {
    let mut physics = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -G as f32),
        ..PhysicsWorld::default()
    };
    let wall = physics.insert_body(RigidBodyBuilder::fixed());
    let rod = fibre();
    let world_from_tip0 = world_from_base() * Translation3::new(0.0, 0.0, rod.length);
    let radius = 0.01_f64;
    let density = 0.05 / (4.0 / 3.0 * std::f64::consts::PI * radius.powi(3));
    let (ball, _) = physics.insert(
        RigidBodyBuilder::dynamic()
            .pose(na_to_pose(&world_from_tip0))
            .can_sleep(false),
        ColliderBuilder::ball(radius as f32).density(density as f32),
    );
    let mut world = World::new();
    init_rod_resources(&mut world, physics);
    let desc = RodLinkDesc {
        name: NAME.into(),
        rod,
        model: None,
        resolution: RodResolution::Segments(20),
        weight: false,
        base_hold: rodchain::solve::BaseCondition::Clamp,
        base: Attachment {
            body: wall,
            body_from_frame: world_from_base(),
        },
        tip: LinkTip::Clamp(Attachment {
            body: ball,
            body_from_frame: Isometry3::identity(),
        }),
        coupling: Coupling::Implicit,
        // the ball, held by the rod alone, would ring for ever without it: a retardation
        // time of 0.05 s damps its 9.9 rad/s swing with ζ = ωτ/2 ≈ 0.25
        damping: 0.05,
        contact: None,
        stress: None,
    };
    let rod = spawn_rod_link(&mut world, desc).expect("the rod link inserts");
    let mut schedule = Schedule::new(PhysicsTick);
    add_rod_systems(&mut schedule);
    Scene {
        world,
        schedule,
        ball,
        rod,
    }
}

fn ball_position(world: &World, ball: RigidBodyHandle) -> Vector3<f64> {
    pose_to_na(world.resource::<Physics>().0.bodies[ball].position())
        .translation
        .vector
}

/// What the probes saw: (probe, RodTicks::solves, RodTicks::steps).
#[derive(Resource, Default)]
struct OrderLog(Vec<(&'static str, u64, u64)>);

fn probe(label: &'static str) -> impl FnMut(Res<RodTicks>, ResMut<OrderLog>) {
    move |ticks, mut log| log.0.push((label, ticks.solves, ticks.steps))
}

/// Each tick runs Solve → Sync → Step once, in that order, and the solve reads the poses of
/// the start of the tick: the solved tip is where the ball was before the step (to the
/// solver's tolerance, 1e-10·L, plus f32 rounding, ~3e-8 m at 0.3 m), not where the step
/// put it (the falling ball moves millimetres per tick).
#[test]
fn each_tick_solves_then_syncs_then_steps() {
    let Scene {
        mut world,
        mut schedule,
        ball,
        rod,
    } = scene();
    world.init_resource::<OrderLog>();
    schedule.add_systems((
        probe("start").before(RodSet::Solve),
        probe("solved").after(RodSet::Solve).before(RodSet::Sync),
        probe("synced").after(RodSet::Sync).before(RodSet::Step),
        probe("stepped").after(RodSet::Step),
    ));
    let ticks = 5;
    for k in 0..ticks {
        let before = ball_position(&world, ball);
        schedule.run(&mut world);
        let after = ball_position(&world, ball);
        let state = world
            .get::<RodState>(rod)
            .expect("the rod entity has a RodState");
        let summary = state.summary.as_ref().unwrap_or_else(|| {
            panic!(
                "tick {k}: RodState has no solution: solve_rods or sync_rod_states did not run \
                 (last error {:?})",
                state.last_error
            )
        });
        let tip = summary.world_from_tip.translation.vector;
        assert!(
            (tip - before).norm() < 1e-6,
            "tick {k}: the solved tip {tip:?} is not the ball's pose at the start of the tick \
             {before:?}: the solve did not run before the step"
        );
        assert!(
            (after - before).norm() > 1e-4,
            "tick {k}: the ball moved only {:.3e} m: step_physics did not run",
            (after - before).norm()
        );
    }
    let mut expected = Vec::new();
    for k in 0..ticks {
        expected.extend([
            ("start", k, k),
            ("solved", k + 1, k),
            ("synced", k + 1, k),
            ("stepped", k + 1, k + 1),
        ]);
    }
    assert_eq!(
        world.resource::<OrderLog>().0,
        expected,
        "per tick: one solve_rods, then sync, then one step_physics"
    );
}

/// After N ticks the ball is at rest where the static solver puts a cantilever tip carrying
/// the ball's weight m·g as a dead load: at rest the implicit spring (anchored at the
/// current pose) exerts nothing and the explicit wrench is the rod's reaction at the
/// current pose, so the coupled fixed point is the static equilibrium. The ball's weight
/// passes through the tip point, so the static tip moment is zero.
#[test]
fn clamped_ball_settles_at_the_static_cantilever_solution() {
    let Scene {
        mut world,
        mut schedule,
        ball,
        rod,
    } = scene();
    let ticks = 600; // 10 s; measured: at rest to the last f32 digit from tick ~150
    for _ in 0..ticks {
        schedule.run(&mut world);
    }
    let counters = world.resource::<RodTicks>().clone();
    assert_eq!(
        counters.solves, ticks,
        "solve_rods did not run once per tick"
    );
    assert_eq!(
        counters.steps, ticks,
        "step_physics did not run once per tick"
    );
    let state = world
        .get::<RodState>(rod)
        .expect("rod entity has a RodState");
    assert_eq!(
        (counters.last_report.solved, counters.last_report.failed),
        (1, 0),
        "the last solve_rods did not solve the one rod: {:?}",
        state.last_error
    );
    assert_eq!(
        state.synced_at, ticks,
        "sync_rod_states did not run in the last tick"
    );
    let summary = state
        .summary
        .clone()
        .expect("sync_rod_states copied no solution");

    let physics = &world.resource::<Physics>().0;
    let body = &physics.bodies[ball];
    let mass = f64::from(body.mass());
    let speed = vector_to_na(body.linvel()).norm();
    let spin = vector_to_na(body.angvel()).norm();
    let links = world.resource::<RodLinks>();
    let link = links.0.by_name(NAME).expect("the link is in RodLinks");
    let stat = solve(
        &Problem {
            world_from_base: world_from_base(),
            ..Problem::new(
                fibre(),
                link.model,
                link.segments,
                TipCondition::Load {
                    wrench: Wrench::new(Vector3::zeros(), Vector3::new(0.0, 0.0, -mass * G)),
                    frame: LoadFrame::World,
                },
            )
        },
        &SolveParams::default(),
        None,
    )
    .expect("the static cantilever solves");
    let p = ball_position(&world, ball);
    let p_stat = stat.tip.translation.vector;
    let f = summary.tip_reaction.force;
    let f_error = (f - Vector3::new(0.0, 0.0, mass * G)).norm();
    eprintln!(
        "mass {mass:.5} kg, static tip {:?} m, ball {:?} m, |Δp| {:.3e} m, \
         speed {speed:.3e} m/s, spin {spin:.3e} rad/s, tip force {:?} N (off by {f_error:.3e} N)",
        p_stat.as_slice(),
        p.as_slice(),
        (p - p_stat).norm(),
        f.as_slice()
    );
    // At rest the ball stops where a step's displacement rounds away in f32 (an ulp of
    // x ≈ 0.28 m is 3e-8 m); measured |Δp| = 4.5e-7 m, speed 2e-6 m/s. The tolerance, 1e-5 m
    // (1e-4 of the 0.0907 m deflection), is 20× that and 100× below the nearest wrong
    // answers: the linear δ = PL³/3EI (0.1004 m) or the rod's own weight counted (≈ 4e-3 m).
    // A speed v at ω = √(3EI/L³/m) ≈ 9.9 rad/s is an amplitude v/ω: under 1e-4 m/s it is
    // under the position tolerance.
    assert!(
        speed < 1e-4,
        "the ball has not settled: speed {speed:.3e} m/s"
    );
    assert!(spin < 1e-3, "the ball still turns: {spin:.3e} rad/s");
    assert!(
        (p - p_stat).norm() < 1e-5,
        "ball {p:?} vs static tip {p_stat:?}: |Δp| = {:.3e} m",
        (p - p_stat).norm()
    );
    // The rod holds the ball up: its tip reaction balances the weight to the axial force of
    // half an f32 ulp of stretch, EA/L · 2⁻²⁶ m ≈ 9e-3 N (EA/L = 5.9e5 N/m); measured 5e-5 N.
    let axial_stiffness = fibre().axial_stiffness() / fibre().length;
    assert!(
        f_error < axial_stiffness * 2f64.powi(-26),
        "tip reaction {f:?} does not carry the weight {:.4} N (off by {f_error:.3e} N)",
        mass * G
    );
}

/// The rod's entity is found by its `Name` and by the handle `RodLinks` gives for that name,
/// and the `RodState` a query reads mirrors the link in `RodLinks`.
#[test]
fn rod_entity_is_found_by_name_and_handle_and_its_state_queried() {
    let Scene {
        mut world,
        mut schedule,
        rod,
        ..
    } = scene();
    for _ in 0..3 {
        schedule.run(&mut world);
    }
    let handle = world
        .resource::<RodLinks>()
        .0
        .handle(NAME)
        .expect("RodLinks knows the link by name");

    let mut by_name = world.query::<(Entity, &Name, &RodLinkComponent)>();
    let named: Vec<_> = by_name
        .iter(&world)
        .filter(|(_, name, _)| name.as_str() == NAME)
        .map(|(e, _, c)| (e, c.handle))
        .collect();
    assert_eq!(
        named,
        vec![(rod, handle)],
        "one entity named {NAME}, with its handle"
    );

    let mut by_handle = world.query::<(Entity, &RodLinkComponent, &RodState)>();
    let (entity, _, state) = by_handle
        .iter(&world)
        .find(|(_, c, _)| c.handle == handle)
        .expect("an entity carries the handle");
    assert_eq!(entity, rod);
    assert_eq!(
        state.synced_at, 3,
        "sync_rod_states did not run in each of 3 ticks"
    );
    let summary = state
        .summary
        .as_ref()
        .expect("sync_rod_states copied no solution");
    let link = world
        .resource::<RodLinks>()
        .0
        .get(handle)
        .expect("link of handle");
    let solution = link.solution().expect("the link has a solution");
    assert_eq!(Some(summary.tip_reaction), link.tip_reaction());
    assert_eq!(Some(summary.base_reaction), link.base_reaction());
    assert_eq!(summary.shape, solution.shape);
    assert_eq!(summary.shape.len(), 21, "n + 1 = 21 centreline points");
    assert_eq!(summary.effective_length, solution.state.length);
}

/// Despawning a rod's entity removes its link: from `RodLinks` (its name and handle reach
/// nothing) and from the world (its spring joints are gone), so the ball falls.
#[test]
fn despawning_a_rod_entity_removes_its_link_and_springs() {
    let Scene {
        mut world,
        mut schedule,
        rod,
        ..
    } = scene();
    for _ in 0..3 {
        schedule.run(&mut world);
    }
    let handle = world
        .resource::<RodLinks>()
        .0
        .handle(NAME)
        .expect("the link");
    // the ball, held by the rod alone, is stepped by the rods themselves: no spring joints
    // (`docs/coupling.md`); whatever the link put into the world must go with it
    world.despawn(rod);
    world.flush();
    let links = &world.resource::<RodLinks>().0;
    assert!(
        links.handle(NAME).is_none() && links.get(handle).is_none(),
        "the link survived its entity"
    );
    assert_eq!(
        world.resource::<Physics>().0.impulse_joints.iter().count(),
        0,
        "springs left behind"
    );
    schedule.run(&mut world);
    assert!(world.resource::<RodLinks>().0.is_empty());
}
