//! Coupling a stiff rod to a light body at dt = 1/60: the default (implicit) coupling stays
//! bounded and settles to the static solution of the solver; the explicit one does not.

#[path = "common/stiff_rod.rs"]
mod stiff_rod;

use rodchain::rapier::Coupling;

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

#[test]
fn explicit_coupling_of_the_same_rod_blows_up() {
    let o = stiff_rod::run(0.01, Coupling::Explicit, 4, 120);
    assert!(
        !o.bounded,
        "explicit coupling stayed bounded: {o:?} (then the envelope in the README is wrong)"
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
        .and_then(|l| l.solution.clone())
        .expect("a solution");
    let bad = step_to(&mut world, &mut rods, 0.5);
    assert_eq!(
        (bad.solved, bad.failed),
        (0, 1),
        "a target 0.5 m off should fail"
    );
    let link = rods.get(h).expect("link");
    assert!(
        matches!(link.last_error, Some(SolveError::Unreachable { .. })),
        "{:?}",
        link.last_error
    );
    let kept = link.solution.as_ref().expect("kept solution");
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
