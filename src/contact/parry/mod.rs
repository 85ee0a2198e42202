//! The rod's tube as parry3d shapes, and proximity queries of the tube against any parry3d
//! shape (feature `parry`).
//!
//! parry3d works in f32. Every query here is made relative to an origin near the rod (the
//! tube's base point): both the capsules and the shape's pose are moved there in f64 and
//! only then rounded, so that the f32 resolution is that of the rod's size, not of its
//! distance from W's origin.
//!
//! | parry3d | rodchain |
//! |---|---|
//! | `Capsule` per element, radius r | [`capsules`] of a [`Tube`] |
//! | `Aabb` of the tube | [`bounding_box`] |
//! | `Ball`, `Cuboid`, `Capsule`, `HalfSpace`, `Cylinder`, `Cone` (and round cylinders and cones) | exactly an [`Obstacle`] ([`obstacle_of`]) |
//! | any other shape | the tangent plane at the closest points of a [`ShapeContact`] |

pub mod convert;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use parry3d::bounding_volume::{Aabb as ParryAabb, BoundingVolume};
use parry3d::math::Pose;
use parry3d::shape::{Ball, Capsule, Cuboid, HalfSpace, Shape, SharedShape, TypedShape};

use super::{Obstacle, Tube};
use convert::{na_to_pose, na_to_vector, pose_to_na, vector_to_na};

/// Where one element's capsule comes closest to a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeContact {
    /// The element (capsule) index, 0 at the base.
    pub element: usize,
    /// The capsule's surface point closest to the shape (or deepest in it), in the tube's
    /// frame \[m\].
    pub point_on_rod: Vector3<f64>,
    /// The shape's surface point closest to the capsule, in the tube's frame \[m\].
    pub point_on_shape: Vector3<f64>,
    /// The unit normal out of the shape, towards the rod, in the tube's frame.
    pub normal: Vector3<f64>,
    /// The distance between the surfaces \[m\], negative when they overlap.
    pub distance: f64,
}

impl ShapeContact {
    /// The shape's tangent plane at the contact: the obstacle the equilibrium sees in place
    /// of a shape it has no distance function for (exact for flat faces, first order for
    /// curved ones; a new query after each solve moves it).
    pub fn tangent_plane(&self) -> Obstacle {
        Obstacle::Plane {
            point: self.point_on_shape,
            normal: self.normal,
        }
    }
}

/// The origin the f32 queries are made about: the tube's base point.
fn origin(tube: &Tube) -> Isometry3<f64> {
    let base = tube.points.first().copied().unwrap_or_else(Vector3::zeros);
    Isometry3::from_parts(Translation3::from(base), Default::default())
}

/// Element i's capsule as a parry3d shape, its axis in coordinates relative to the tube's
/// base point (add that point back for the tube's frame).
pub fn capsule(tube: &Tube, element: usize) -> Capsule {
    let o = tube.points.first().copied().unwrap_or_else(Vector3::zeros);
    let (a, b) = tube.capsule(element);
    Capsule::new(
        na_to_vector(&(a - o)),
        na_to_vector(&(b - o)),
        tube.radius as f32,
    )
}

/// Every element's capsule (see [`capsule`] for their coordinates).
pub fn capsules(tube: &Tube) -> Vec<Capsule> {
    (0..tube.elements()).map(|i| capsule(tube, i)).collect()
}

/// The tube's box as a parry3d `Aabb`, in the tube's frame (rounded outwards to f32).
pub fn bounding_box(tube: &Tube) -> ParryAabb {
    let grow = |v: &Vector3<f64>, s: f64| v.map(|x| x + s * (x.abs() * 1e-6 + 1e-9));
    ParryAabb::new(
        na_to_vector(&grow(&tube.bounds.min, -1.0)),
        na_to_vector(&grow(&tube.bounds.max, 1.0)),
    )
}

/// The obstacle a parry3d shape at `frame_from_shape` is, when it is one of the kinds the
/// equilibrium has a distance function for (ball, cuboid, capsule, half-space, cylinder,
/// cone, round cylinder, round cone); `None` for any other shape.
pub fn obstacle_of(shape: &dyn Shape, frame_from_shape: &Isometry3<f64>) -> Option<Obstacle> {
    let local = match shape.as_typed_shape() {
        TypedShape::Ball(b) => Obstacle::Sphere {
            center: Vector3::zeros(),
            radius: f64::from(b.radius),
        },
        TypedShape::Cuboid(c) => Obstacle::Cuboid {
            pose: Isometry3::identity(),
            half_extents: vector_to_na(c.half_extents),
        },
        TypedShape::Capsule(c) => Obstacle::Capsule {
            a: vector_to_na(c.segment.a),
            b: vector_to_na(c.segment.b),
            radius: f64::from(c.radius),
        },
        TypedShape::HalfSpace(h) => Obstacle::Plane {
            point: Vector3::zeros(),
            normal: vector_to_na(h.normal).normalize(),
        },
        TypedShape::Cylinder(c) => revolved(false, c.half_height, c.radius, 0.0),
        TypedShape::RoundCylinder(c) => revolved(
            false,
            c.inner_shape.half_height,
            c.inner_shape.radius,
            c.border_radius,
        ),
        TypedShape::Cone(c) => revolved(true, c.half_height, c.radius, 0.0),
        TypedShape::RoundCone(c) => revolved(
            true,
            c.inner_shape.half_height,
            c.inner_shape.radius,
            c.border_radius,
        ),
        _ => return None,
    };
    Some(local.transformed(frame_from_shape))
}

/// A cylinder (or a cone) about its own y axis, from parry3d's f32 dimensions.
fn revolved(cone: bool, half_height: f32, radius: f32, rounding: f32) -> Obstacle {
    let (pose, half_height, radius, rounding) = (
        Isometry3::identity(),
        f64::from(half_height),
        f64::from(radius),
        f64::from(rounding),
    );
    if cone {
        Obstacle::Cone {
            pose,
            half_height,
            radius,
            rounding,
        }
    } else {
        Obstacle::Cylinder {
            pose,
            half_height,
            radius,
            rounding,
        }
    }
}

/// The parry3d shape of an obstacle, with its pose in the obstacle's frame.
pub fn shape_of(obstacle: &Obstacle) -> (Isometry3<f64>, SharedShape) {
    let at = |p: &Vector3<f64>| Isometry3::from_parts(Translation3::from(*p), Default::default());
    match obstacle {
        Obstacle::Plane { point, normal } => (
            at(point),
            SharedShape::new(HalfSpace::new(na_to_vector(normal).normalize())),
        ),
        Obstacle::Sphere { center, radius } => {
            (at(center), SharedShape::new(Ball::new(*radius as f32)))
        }
        Obstacle::Capsule { a, b, radius } => {
            let mid = (a + b) * 0.5;
            (
                at(&mid),
                SharedShape::new(Capsule::new(
                    na_to_vector(&(a - mid)),
                    na_to_vector(&(b - mid)),
                    *radius as f32,
                )),
            )
        }
        Obstacle::Cuboid { pose, half_extents } => (
            *pose,
            SharedShape::new(Cuboid::new(na_to_vector(half_extents))),
        ),
        Obstacle::Cylinder {
            pose,
            half_height,
            radius,
            rounding,
        } => (
            *pose,
            if *rounding > 0.0 {
                SharedShape::round_cylinder(*half_height as f32, *radius as f32, *rounding as f32)
            } else {
                SharedShape::cylinder(*half_height as f32, *radius as f32)
            },
        ),
        Obstacle::Cone {
            pose,
            half_height,
            radius,
            rounding,
        } => (
            *pose,
            if *rounding > 0.0 {
                SharedShape::round_cone(*half_height as f32, *radius as f32, *rounding as f32)
            } else {
                SharedShape::cone(*half_height as f32, *radius as f32)
            },
        ),
    }
}

/// For each element whose capsule comes within `margin` of `shape` (at `frame_from_shape`,
/// in the tube's frame), where it comes closest: parry3d's contact query per capsule, after
/// culling by boxes. Shapes parry3d cannot pair with a capsule give nothing.
pub fn contacts(
    tube: &Tube,
    shape: &dyn Shape,
    frame_from_shape: &Isometry3<f64>,
    margin: f64,
) -> Vec<ShapeContact> {
    let o = origin(tube);
    let shape_pose: Pose = na_to_pose(&(o.inverse() * frame_from_shape));
    let margin32 = margin as f32;
    let shape_box = shape.compute_aabb(&shape_pose).loosened(margin32);
    let identity = Pose::IDENTITY;
    let back = |v| (o * Point3::from(vector_to_na(v))).coords;
    let mut out = Vec::new();
    for element in 0..tube.elements() {
        let cap = capsule(tube, element);
        if !cap.compute_aabb(&identity).intersects(&shape_box) {
            continue;
        }
        // the shape first: parry3d 0.31 gets capsule-then-half-space wrong (a sign and a
        // translation), half-space-then-capsule right
        let Ok(Some(c)) = parry3d::query::contact(&shape_pose, shape, &identity, &cap, margin32)
        else {
            continue;
        };
        out.push(ShapeContact {
            element,
            point_on_rod: back(c.point2),
            point_on_shape: back(c.point1),
            normal: vector_to_na(c.normal1).normalize(),
            distance: f64::from(c.dist),
        });
    }
    out
}

/// The pose of a parry3d shape as an f64 isometry (for shapes read from a world).
pub fn isometry_of(pose: &Pose) -> Isometry3<f64> {
    pose_to_na(pose)
}

#[cfg(test)]
mod tests {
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
            let back = obstacle_of(shape.as_ref(), &pose).expect("one of the four kinds");
            for x in [Vector3::new(10.0, 5.0, 3.5), Vector3::new(10.3, 4.9, 3.1)] {
                let (d0, d1) = (ob.proximity(&x).distance, back.proximity(&x).distance);
                assert!((d0 - d1).abs() < 1e-6, "{ob:?}: {d0} vs {d1}");
            }
        }
        assert!(obstacle_of(&Cuboid::new(Vector::splat(0.1)), &Isometry3::identity()).is_some());
        let hull = SharedShape::convex_hull(&[Vector::ZERO, Vector::X, Vector::Y, Vector::Z])
            .expect("a tetrahedron");
        assert!(obstacle_of(hull.as_ref(), &Isometry3::identity()).is_none());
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
}
