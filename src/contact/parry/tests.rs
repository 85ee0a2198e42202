//! Tests of `contact::parry`.

use super::*;
use nalgebra::UnitQuaternion;
use parry3d::math::Vector;
use parry3d::shape::Cylinder;

fn bent_tube() -> Tube {
    let points = (0..=20)
        .map(|i| {
            let s = i as f64 / 20.0;
            Vector3::new(10.0 + 0.2 * s * s, 5.0, 3.0 + s)
        })
        .collect();
    Tube::new(points, 0.01)
}

fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Plane {
            point: Vector3::new(10.1, 0.0, 0.0),
            normal: -Vector3::x(),
        },
        Obstacle::Sphere {
            center: Vector3::new(10.2, 5.0, 3.6),
            radius: 0.1,
        },
        Obstacle::Capsule {
            a: Vector3::new(10.1, 4.0, 3.3),
            b: Vector3::new(10.1, 6.0, 3.4),
            radius: 0.05,
        },
        Obstacle::Cuboid {
            pose: Isometry3::from_parts(
                Translation3::new(10.3, 5.0, 3.9),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.4, 0.2)),
            ),
            half_extents: Vector3::new(0.1, 0.2, 0.05),
        },
        Obstacle::Cylinder {
            pose: Isometry3::from_parts(
                Translation3::new(10.3, 5.0, 3.5),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 0.0, 0.1)),
            ),
            half_height: 0.3,
            radius: 0.2,
            rounding: 0.0,
        },
        Obstacle::Cone {
            pose: Isometry3::from_parts(
                Translation3::new(10.15, 5.0, 3.2),
                UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 1.4)),
            ),
            half_height: 0.1,
            radius: 0.08,
            rounding: 0.01,
        },
    ]
}

#[test]
fn parry_contacts_match_the_distance_functions_at_the_nodes() {
    // parry3d measures capsule to shape, the distance functions node to shape: they
    // agree where a node is the capsule's closest point, and the capsule is never
    // farther than its nodes. f32 about the tube's base point is ~1e-7 m, but parry3d's
    // capsule–capsule and capsule–box queries iterate (GJK in f32) and were measured
    // 2.4e-5 m off, and their normal 7e-3 off: the tolerances are 5e-5 m and 1e-2
    // (which is why the equilibrium uses the distance functions where it has them).
    // Against a cylinder or cone (GJK on a curved support map) parry3d was measured
    // 9e-5 m above the node's distance (checked by sampling the rim densely), its normal
    // 1.1e-2 off: 2e-4 m and 2e-2 there.
    // parry3d's capsule–cone query was measured 4e-3 m off near the apex here (its
    // closest point on the rod is not the capsule's nearest to the apex): the cone is
    // left out; its distance function is checked by closed forms in `revolved`.
    let tube = bent_tube();
    for ob in obstacles() {
        if let Obstacle::Cone { .. } = ob {
            continue;
        }
        let (tol, normal_tol) = match ob {
            Obstacle::Cylinder { .. } => (2e-4, 2e-2),
            _ => (5e-5, 1e-2),
        };
        let (pose, shape) = shape_of(&ob);
        let found = contacts(&tube, shape.as_ref(), &pose, 0.05);
        assert!(!found.is_empty(), "{ob:?}: nothing within 5 cm");
        for c in &found {
            let (a, b) = tube.capsule(c.element);
            let nodes = [a, b].map(|x| ob.proximity(&x).distance - tube.radius);
            assert!(
                c.distance <= nodes[0].min(nodes[1]) + tol,
                "{ob:?}: {c:?} {nodes:?}"
            );
            // the closest point on the rod's axis, seen by the distance function
            let axis_point = c.point_on_rod + c.normal * tube.radius;
            let p = ob.proximity(&axis_point);
            assert!(
                (p.distance - tube.radius - c.distance).abs() < tol,
                "{ob:?}: {c:?}"
            );
            assert!(
                (p.normal - c.normal).norm() < normal_tol,
                "{ob:?}: {c:?} {}",
                (p.normal - c.normal).norm()
            );
        }
    }
}

#[test]
fn the_exact_kinds_round_trip_and_other_shapes_do_not_map() {
    for ob in obstacles() {
        let (pose, shape) = shape_of(&ob);
        let back = obstacle_of(shape.as_ref(), &pose).expect("an exact kind");
        for x in [Vector3::new(10.0, 5.0, 3.5), Vector3::new(10.3, 4.9, 3.1)] {
            let (d0, d1) = (ob.proximity(&x).distance, back.proximity(&x).distance);
            assert!((d0 - d1).abs() < 1e-6, "{ob:?}: {d0} vs {d1}");
        }
    }
    assert!(obstacle_of(&Cuboid::new(Vector::splat(0.1)), &Isometry3::identity()).is_some());
    let hull = SharedShape::convex_hull(&[Vector::ZERO, Vector::X, Vector::Y, Vector::Z])
        .expect("a tetrahedron");
    let tetra = obstacle_of(hull.as_ref(), &Isometry3::identity()).expect("a polyhedron");
    // φ of the tetrahedron: beyond its slanted face x + y + z = 1, (x+y+z − 1)/√3; inside
    // near the corner at the origin, the nearest of the three faces there
    let d = tetra.proximity(&Vector3::repeat(1.0)).distance;
    assert!((d - 2.0 / 3f64.sqrt()).abs() < 1e-6, "{d}");
    assert!((tetra.proximity(&Vector3::repeat(0.1)).distance + 0.1).abs() < 1e-7);
    let round = SharedShape::round_cuboid(0.1, 0.1, 0.1, 0.01);
    assert!(obstacle_of(round.as_ref(), &Isometry3::identity()).is_none());
}

#[test]
fn a_shape_without_a_distance_function_gives_its_tangent_plane() {
    let tube = bent_tube();
    let cylinder = Cylinder::new(0.5, 0.05); // axis along its y
    let pose = Isometry3::from_parts(
        Translation3::new(10.12, 5.0, 3.5),
        UnitQuaternion::identity(),
    );
    let found = contacts(&tube, &cylinder, &pose, 0.02);
    assert!(!found.is_empty());
    let nearest = found
        .iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .copied()
        .expect("one contact");
    let plane = nearest.tangent_plane();
    let axis_point = nearest.point_on_rod + nearest.normal * tube.radius;
    let d = plane.proximity(&axis_point).distance - tube.radius;
    assert!((d - nearest.distance).abs() < 1e-6);
}

#[test]
fn the_bounding_box_holds_every_capsule() {
    let tube = bent_tube();
    let bb = bounding_box(&tube);
    let o = na_to_pose(&origin(&tube));
    for cap in capsules(&tube) {
        assert!(bb.contains(&cap.compute_aabb(&o)));
    }
}
