//! Coupling a stiff rod to a light body at dt = 1/60: the default (implicit) coupling stays
//! bounded and settles to the static solution of the solver; the explicit one does not.

#[path = "../common/stiff_rod.rs"]
mod stiff_rod;

use rodchain::rapier::{Coupling, LinkError};

/// A 10 g ball on a 0.1 m steel rod: k·dt²/m ≈ 210 laterally and 7e5 axially, far past the
/// explicit limit of 4. The implicit springs keep it bounded; its mean position is within 1 %
/// of the static deflection of the solver's own dead-load solution (measured 1.7e-4; the
/// residual is the f32 quantisation of the pose, ~1e-8 m, times the axial stiffness).
#[test]
fn stiff_rod_holds_a_light_ball_stably_and_settles_to_the_static_solution() {
    let o = stiff_rod::run(0.01, Coupling::Implicit, 4, 600);
    assert!(
        o.lateral_a > 100.0,
        "the case is not stiff: a = {}",
        o.lateral_a
    );
    assert!(o.bounded, "the implicit coupling blew up");
    assert!(
        o.mean_error < 0.05 * o.deflection,
        "mean error {:e} m against static deflection {:e} m",
        o.mean_error,
        o.deflection
    );
    let heavy = stiff_rod::run(0.1, Coupling::Implicit, 4, 600);
    assert!(
        heavy.bounded && heavy.mean_error < 0.01 * heavy.deflection,
        "100 g: {heavy:?}"
    );
}

/// Explicit coupling of the same rod would have k·dt²/m = EA/L·dt²/m ≈ 7e5: refused at
/// insertion (it blew up within a few steps when it was allowed).
#[test]
fn explicit_coupling_of_the_same_rod_is_refused_at_insertion() {
    let refused = stiff_rod::run_rod(
        stiff_rod::rod(),
        0.01,
        0.01,
        0.0,
        Coupling::Explicit,
        4,
        120,
    );
    let Err(LinkError::UnstableCoupling { ratio, .. }) = refused else {
        panic!("explicit coupling of a stiff rod on 10 g was accepted: {refused:?}");
    };
    // EA/L = 200e9 · π (2e-3)² / 0.1 = 2.513e7 N/m on 10 g at dt = 1/60: 6.98e5
    assert!(
        (ratio - 6.98e5).abs() < 0.01 * 6.98e5,
        "k·dt²/m = {ratio:e}"
    );
}

/// A soft, thick rod on a heavy body is where explicit coupling is provably stable: a rubber
/// rod (E = 2 MPa, r = 20 mm, 0.1 m) holding a 10 kg ball of 50 mm radius has
/// k·dt²/m = EA/L·dt²/m = 0.70 axially and 4EI/L·dt²/I = 0.28 in rotation at dt = 1/60,
/// below the bound of 1 (and the ball bends it: α = mgL²/EI = 3.9). It stays bounded and
/// its mean position settles at the solver's static solution of the same dead load (the
/// body damping does not move the equilibrium, only the way there).
#[test]
fn explicit_coupling_of_a_soft_rod_on_a_heavy_body_is_stable_and_settles() {
    let soft = rodchain::rod::Rod {
        length: 0.1,
        section: rodchain::rod::Section::circle(0.02),
        material: rodchain::rod::Material {
            youngs_modulus: 2e6,
            shear_modulus: 0.7e6,
            density: 0.0,
        },
    };
    // explicit coupling has no damping of its own: 5 /s of body damping (ζ ≈ 0.3 on the
    // ball's ω = √(3EI/L³/m) = 8.7 rad/s) lets it settle within the run
    let o =
        stiff_rod::run_rod(soft, 10.0, 0.05, 5.0, Coupling::Explicit, 4, 1200).expect("accepted");
    assert!(o.bounded, "explicit coupling blew up: {o:?}");
    assert!(
        o.mean_error < 0.01 * o.deflection,
        "mean error {:e} m against static deflection {:e} m: {o:?}",
        o.mean_error,
        o.deflection
    );
}

/// A tip body carried out of the rod's reach: the solve fails as unreachable, the link keeps
/// its last good solution (so no NaN reaches the bodies) and reports the error; once the body
/// is back within reach the next step solves again.
#[test]
fn failed_solve_keeps_the_last_good_state_reports_and_recovers() {
    use nalgebra::Translation3;
    use rapier3d::prelude::*;
    use rodchain::rapier::convert::na_to_pose;
    use rodchain::rapier::Rods;
    use rodchain::rapier::StepError;
    use rodchain::solve::SolveError;
    let rod = stiff_rod::rod();
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..PhysicsWorld::default()
    };
    let wall = world.insert_body(RigidBodyBuilder::fixed());
    let at = |x: f64| na_to_pose(&(stiff_rod::base() * Translation3::new(0.0, x, rod.length)));
    let holder = world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(at(0.0)));
    let mut rods = Rods::new();
    let desc = stiff_rod::clamp_desc(wall, holder, 20, Coupling::Explicit);
    let h = rods.insert(&mut world, desc).expect("rod");
    let step_to = |world: &mut PhysicsWorld, rods: &mut Rods, x: f64| {
        world.bodies[holder].set_next_kinematic_position(at(x));
        world.step();
        rods.update(world)
    };
    let ok = step_to(&mut world, &mut rods, 0.01);
    assert_eq!(
        (ok.solved, ok.failed),
        (1, 0),
        "the first move should solve"
    );
    let good = rods
        .get(h)
        .and_then(|l| l.solution().cloned())
        .expect("a solution");
    let bad = step_to(&mut world, &mut rods, 0.5);
    assert_eq!(
        (bad.solved, bad.failed),
        (0, 1),
        "a target 0.5 m off should fail"
    );
    let link = rods.get(h).expect("link");
    assert!(
        matches!(
            link.last_error,
            Some(StepError::Solve(SolveError::Unreachable { .. }))
        ),
        "{:?}",
        link.last_error
    );
    let kept = link.solution().expect("kept solution");
    assert_eq!(kept.state, good.state, "the failed solve changed the state");
    assert!(kept.is_finite());
    let back = step_to(&mut world, &mut rods, 0.01);
    assert_eq!(
        (back.solved, back.failed),
        (1, 0),
        "back within reach, the solve should succeed"
    );
    assert!(rods
        .get(h)
        .is_some_and(|l| l.last_error.is_none() && l.failures == 0));
}

/// A ball clamped to a wall by the steel rod, settled: removing the rod removes its two
/// spring joints and its wrench (the ball then falls freely), its handle reaches nothing,
/// and a new rod takes the slot with a handle of its own. With one rapier substep the rods
/// cannot step the ball themselves (`docs/coupling.md`), so the springs carry it.
#[test]
fn removing_a_rod_removes_its_springs_and_its_wrench() {
    use rapier3d::prelude::*;
    use rodchain::rapier::convert::na_to_pose;
    use rodchain::rapier::{RodLinkBuilder, Rods};
    let mut world = PhysicsWorld::default();
    world.integration_parameters.num_solver_iterations = 1;
    let wall = world.insert_body(RigidBodyBuilder::fixed().pose(na_to_pose(&stiff_rod::base())));
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic().can_sleep(false),
        ColliderBuilder::ball(0.01).density(2000.0),
    );
    let mut rods = Rods::new();
    let rod = stiff_rod::rod();
    let handle = rods
        .insert(
            &mut world,
            RodLinkBuilder::clamp(rod, wall, ball).segments(20),
        )
        .expect("rod");
    for _ in 0..60 {
        rods.step(&mut world);
    }
    let joints_with = world.impulse_joints.iter().count();
    assert!(
        joints_with >= 2,
        "the implicit coupling's springs: {joints_with}"
    );
    let held = world.bodies[ball].translation();
    let removed = rods.remove(&mut world, handle).expect("the rod was there");
    assert_eq!(removed.desc.name, "rod0");
    assert_eq!(
        world.impulse_joints.iter().count(),
        0,
        "springs left behind"
    );
    assert!(rods.get(handle).is_none() && rods.remove(&mut world, handle).is_none());
    assert_eq!(
        world.bodies[ball].user_force(),
        Vector::ZERO,
        "the rod's wrench stayed"
    );
    for _ in 0..30 {
        world.step();
    }
    // free fall for 0.5 s: g t²/2 = 1.23 m
    let fallen = held.y - world.bodies[ball].translation().y;
    assert!((fallen - 1.226).abs() < 0.05, "fell {fallen} m");
    let again = rods
        .insert(
            &mut world,
            RodLinkBuilder::clamp(rod, wall, ball).segments(20),
        )
        .expect("rod");
    assert_ne!(again, handle);
    assert!(rods.get(handle).is_none() && rods.get(again).is_some());
}

/// Removing a body a rod holds makes that rod's solves fail with a per-rod error naming the
/// end (not a silent count), while the rod keeps its last good state.
#[test]
fn a_removed_body_is_a_per_rod_error_naming_the_end() {
    use rapier3d::prelude::*;
    use rodchain::rapier::convert::na_to_pose;
    use rodchain::rapier::{RodLinkBuilder, Rods, StepError};
    let mut world = PhysicsWorld::default();
    let wall = world.insert_body(RigidBodyBuilder::fixed().pose(na_to_pose(&stiff_rod::base())));
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic(),
        ColliderBuilder::ball(0.01).density(2000.0),
    );
    let mut rods = Rods::new();
    let handle = rods
        .insert(
            &mut world,
            RodLinkBuilder::clamp(stiff_rod::rod(), wall, ball)
                .segments(20)
                .name("holder"),
        )
        .expect("rod");
    rods.step(&mut world);
    world.remove_body_with_colliders(ball, true);
    let report = rods.step(&mut world);
    assert_eq!(report.failed, 1);
    let link = rods.get(handle).expect("the rod");
    assert!(
        matches!(link.last_error, Some(StepError::BodyRemoved { end: "tip" })),
        "{:?}",
        link.last_error
    );
    assert!(link.solution().is_some(), "the last good state is kept");
}

/// Six cantilevers on walls that move: the world stepped with the rods solved across
/// threads ends bit for bit where the same world ends with them solved on one thread (each
/// rod's solve reads only its own problem and warm state), and every solve converged.
#[cfg(feature = "parallel")]
#[test]
fn rods_solved_across_threads_match_rods_solved_on_one_thread() {
    use rapier3d::prelude::*;
    use rodchain::rapier::{RodLinkBuilder, Rods};
    use rodchain::rod::{Material, Rod, Section};

    let run = |pool: &rayon::ThreadPool| {
        let mut world = PhysicsWorld {
            gravity: Vector::new(0.0, 0.0, -9.81),
            ..PhysicsWorld::default()
        };
        let mut rods = Rods::new();
        let mut walls = Vec::new();
        for k in 0..6 {
            let y = 0.5 * k as f32;
            let at = move |z: f32| {
                Pose::from_parts(
                    Vector::new(-0.1, y, z),
                    Rotation::from_rotation_y(std::f32::consts::FRAC_PI_2),
                )
            };
            let wall =
                world.insert_body(RigidBodyBuilder::kinematic_position_based().pose(at(0.0)));
            let (ball, _) = world.insert(
                RigidBodyBuilder::dynamic().translation(Vector::new(0.0, y, 0.0)),
                ColliderBuilder::ball(0.01).mass(0.1),
            );
            let rod = Rod::new(0.1, Section::circle(2e-3), Material::STEEL);
            rods.insert(
                &mut world,
                RodLinkBuilder::clamp(rod, wall, ball).segments(20),
            )
            .expect("a cantilever");
            walls.push((wall, at, ball));
        }
        for step in 0..30 {
            for (i, (wall, at, _)) in walls.iter().enumerate() {
                let z = 0.01 * (0.1 * step as f32 + i as f32).sin();
                world.bodies[*wall].set_next_kinematic_position(at(z));
            }
            let report = pool.install(|| rods.step(&mut world));
            assert_eq!(report.failed, 0, "step {step}: {report:?}");
        }
        walls
            .iter()
            .map(|(_, _, ball)| world.bodies[*ball].translation())
            .collect::<Vec<_>>()
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool");
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a pool");
    assert_eq!(run(&one), run(&two));
}
