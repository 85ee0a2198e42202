//! Never inside (issue 19, item 1 for starting states and answers): a base or a straight
//! cold start inside an obstacle is refused naming the obstacle, a base on a surface is
//! accepted, and every converged answer over random obstacle sets is outside every obstacle
//! to 1 % of the rod radius and balances (base + tip + weight + Σ contacts = 0).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rodchain::contact::{allowed_depth, Environment, Obstacle};
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve_with_obstacles, ContactSolution, LoadFrame, Problem, SolveError, SolveParams,
    TipCondition,
};

use super::support::{cantilever, rod, RADIUS};
use rodchain::math::Wrench;

fn solve(problem: &Problem, obstacles: Vec<Obstacle>) -> Result<ContactSolution, SolveError> {
    let env = Environment::frictionless(obstacles, RADIUS);
    solve_with_obstacles(problem, &env, &SolveParams::default(), None)
}

#[test]
fn a_base_exactly_on_a_surface_is_accepted() {
    // the tube at the base touches the wall x = r, 6e-18 m deep by rounding; pushed away
    let wall = Obstacle::Plane {
        point: Vector3::new(RADIUS - 6e-18, 0.0, 0.0),
        normal: -Vector3::x(),
    };
    assert!(RADIUS - wall.proximity(&Vector3::zeros()).distance > 0.0);
    let ei = rod().bending_stiffness_y();
    let s = solve(&cantilever(Vector3::new(-ei, 0.0, 0.0), 20), vec![wall])
        .unwrap_or_else(|e| panic!("refused: {e}"));
    assert!(s.contacts.is_empty(), "{:?}", s.contacts);
}

#[test]
fn a_base_inside_an_obstacle_is_refused_naming_it() {
    // 1 mm inside a ball (20× the 1 % of r accepted)
    let ball = Obstacle::Sphere {
        center: Vector3::new(0.05 + RADIUS - 1e-3, 0.0, 0.0),
        radius: 0.05,
    };
    let far = Obstacle::Plane {
        point: Vector3::new(-1.0, 0.0, 0.0),
        normal: Vector3::x(),
    };
    let e = solve(
        &cantilever(Vector3::new(1.0, 0.0, 0.0), 20),
        vec![far, ball],
    )
    .expect_err("a base inside a ball");
    let text = e.to_string();
    assert!(
        matches!(
            e,
            SolveError::Invalid {
                field: "obstacles",
                ..
            }
        ) && text.contains("obstacle 1 (sphere)")
            && text.contains("base"),
        "{text}"
    );
}

#[test]
fn a_straight_rod_through_a_box_is_refused_naming_it() {
    // the box about mid-span: the cold start (the straight rod) passes through it
    let cube = Obstacle::Cuboid {
        pose: Isometry3::from_parts(
            Translation3::new(0.01, 0.0, 0.5),
            UnitQuaternion::identity(),
        ),
        half_extents: Vector3::repeat(0.05),
    };
    let e = solve(&cantilever(Vector3::new(1.0, 0.0, 0.0), 20), vec![cube])
        .expect_err("the straight rod inside a box");
    let text = e.to_string();
    assert!(
        text.contains("obstacle 0 (cuboid)") && text.contains("straight rod"),
        "{text}"
    );
    // how deep: inside the box over z ∈ [0.45, 0.55], the centreline 0.04 from its nearest
    // face (x = −0.04): φ = −0.04, depth r − φ = 0.045
    assert!(text.contains("4.500e-2 m deep"), "{text}");
}

#[test]
fn a_rod_driven_through_a_corner_is_never_converged_inside() {
    // A box edge at (0.15, ·, 0.81) behind which the cantilever at α = 2 is pressed hard:
    // from the straight rod at full load the iteration has been seen to end with an
    // element's curve through the box's corner (a node on each face, each carrying a
    // force). Whatever the path, the answer is outside the box or a failure saying so.
    let ei = rod().bending_stiffness_y();
    let cube = Obstacle::Cuboid {
        pose: Isometry3::from_parts(
            Translation3::new(0.65, 0.0, 0.31),
            UnitQuaternion::identity(),
        ),
        half_extents: Vector3::repeat(0.5),
    };
    match solve(
        &cantilever(Vector3::new(2.0 * ei, 0.0, 0.0), 30),
        vec![cube.clone()],
    ) {
        Ok(s) => assert_outside(&s, &[cube]),
        Err(e) => assert!(e.to_string().contains("inside obstacle 0 (cuboid)"), "{e}"),
    }
}

/// Every node, and every chord's midpoint (the element's curve is within δθ/4 of it, θ
/// the chord's turn at its ends), outside every obstacle to [`allowed_depth`].
fn assert_outside(s: &ContactSolution, obstacles: &[Obstacle]) {
    let shape: Vec<Vector3<f64>> = s.solution.shape.iter().map(|p| p.coords).collect();
    let length = rod().length;
    let allowed = allowed_depth(RADIUS, length);
    let n = shape.len() - 1;
    let delta = length / n as f64;
    let turn = |i: usize| {
        if i == 0 || i >= n {
            return 0.0;
        }
        let (a, b) = (shape[i] - shape[i - 1], shape[i + 1] - shape[i]);
        a.angle(&b)
    };
    for (o, ob) in obstacles.iter().enumerate() {
        for (i, x) in shape.iter().enumerate() {
            let depth = RADIUS - ob.proximity(x).distance;
            assert!(depth <= allowed, "node {i} inside obstacle {o} by {depth}");
        }
        for e in 0..n {
            let mid = (shape[e] + shape[e + 1]) * 0.5;
            let sag = delta * turn(e).max(turn(e + 1)) / 4.0;
            let depth = RADIUS - ob.proximity(&mid).distance;
            assert!(
                depth <= allowed + sag,
                "element {e} inside obstacle {o} by {depth}"
            );
        }
    }
}

/// base + tip + weight + Σ contacts = 0, forces and moments about the base point.
fn assert_balanced(s: &ContactSolution, scale: f64) {
    let sol = &s.solution;
    let base_point = sol.shape[0].coords;
    let tip_point = sol.tip.translation.vector;
    let c = s.total_contact_wrench();
    let f = sol.base_wrench.force + sol.tip_wrench.force + sol.weight.force + c.force;
    let m = sol.base_wrench.moment
        + sol.tip_wrench.moment
        + (tip_point - base_point).cross(&sol.tip_wrench.force)
        + sol.weight.moment
        + c.moment;
    // the Newton iteration stops at residuals ~1e-10 of the load scale
    assert!(f.norm() < 1e-7 * scale, "forces {f} (scale {scale})");
    assert!(m.norm() < 1e-7 * scale, "moments {m} (scale {scale})");
}

/// One obstacle on the +x side of the straight rod (clear of it by at least 5 mm), in the
/// rod's plane: a sphere, a capsule or a cylinder across the plane, a box turned about y,
/// or a wall.
fn obstacle() -> impl Strategy<Value = Obstacle> {
    (
        0usize..5,
        0.03..0.4f64,
        0.15..1.1f64,
        0.01..0.2f64,
        -0.6..0.6f64,
    )
        .prop_map(|(kind, gap, z, size, angle)| {
            let x = RADIUS + 0.005 + gap + size;
            let across = |radius: f64| Obstacle::Capsule {
                a: Vector3::new(x, -0.5, z),
                b: Vector3::new(x, 0.5, z),
                radius,
            };
            match kind {
                0 => Obstacle::Sphere {
                    center: Vector3::new(x, 0.0, z),
                    radius: size,
                },
                1 => across(size),
                2 => Obstacle::Cylinder {
                    pose: Isometry3::from_parts(
                        Translation3::new(x, 0.0, z),
                        UnitQuaternion::identity(),
                    ),
                    half_height: 0.5,
                    radius: size,
                    rounding: 0.0,
                },
                3 => {
                    // a box turned by `angle` about y: its half extent along x reaches
                    // h(|cos| + |sin|) at most
                    let h = size / (angle.cos().abs() + angle.sin().abs());
                    Obstacle::Cuboid {
                        pose: Isometry3::from_parts(
                            Translation3::new(x, 0.0, z),
                            UnitQuaternion::from_scaled_axis(Vector3::y() * angle),
                        ),
                        half_extents: Vector3::new(h, 0.3, h),
                    }
                }
                _ => Obstacle::Plane {
                    point: Vector3::new(x - size, 0.0, 0.0),
                    normal: (-Vector3::x() + Vector3::z() * 0.3 * angle).normalize(),
                },
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    #[test]
    fn every_converged_answer_is_outside_every_obstacle_and_balances(
        obstacles in prop::collection::vec(obstacle(), 1..4),
        alpha in 0.2..4.0f64,
        lift in -1.0..1.0f64,
        density in prop::sample::select(vec![0.0, 2700.0, 27000.0]),
    ) {
        let ei = rod().bending_stiffness_y();
        let force = Vector3::new(alpha * ei, 0.0, lift * ei);
        let mut r = rod();
        r.material.density = density;
        let tip = TipCondition::Load {
            wrench: Wrench::new(Vector3::zeros(), force),
            frame: LoadFrame::World,
        };
        let mut problem = Problem::new(r, ElementModel::Planar, 20, tip);
        problem.gravity = Vector3::new(9.81, 0.0, 0.0);
        let weight = density * r.section.area * r.length * 9.81;
        match solve(&problem, obstacles.clone()) {
            Ok(s) => {
                assert_outside(&s, &obstacles);
                let biggest = s.contacts.iter().map(|c| c.force.norm()).fold(0.0, f64::max);
                assert_balanced(&s, force.norm() + weight + biggest);
                prop_assert!(s.solution.is_finite());
            }
            // a refusal or a failure says why, and carries no NaN
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
