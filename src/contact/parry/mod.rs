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
//! | `Ball`, `Cuboid`, `Capsule`, `HalfSpace`, `Cylinder`, `Cone`, `ConvexPolyhedron` (round ones too), an oriented `TriMesh` | exactly an [`Obstacle`] ([`obstacle_of`]) |
//! | any other shape | the tangent plane at the closest points of a [`ShapeContact`] |

pub mod convert;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use parry3d::bounding_volume::{Aabb as ParryAabb, BoundingVolume};
use std::sync::Arc;

use parry3d::math::{Pose, Vector};
use parry3d::shape::{Ball, Capsule, Cuboid, HalfSpace, Shape, SharedShape, TypedShape};

use super::{Obstacle, Polyhedron, Tube};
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
/// cone, convex polyhedron, their round variants but the cuboid's, and a trimesh parry3d
/// knows closed and oriented); `None` for any other shape.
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
        TypedShape::ConvexPolyhedron(c) => mesh(c.to_trimesh(), true, 0.0)?,
        TypedShape::RoundConvexPolyhedron(c) => {
            mesh(c.inner_shape.to_trimesh(), true, f64::from(c.border_radius))?
        }
        // a trimesh is a solid only when parry3d knows it closed and oriented (its
        // pseudo-normals are then defined)
        TypedShape::TriMesh(t) if t.pseudo_normals_if_oriented().is_some() => {
            mesh((t.vertices().to_vec(), t.indices().to_vec()), false, 0.0)?
        }
        _ => return None,
    };
    Some(local.transformed(frame_from_shape))
}

/// A triangle mesh from parry3d's f32 vertices and triangles.
fn mesh(
    (vertices, triangles): (Vec<Vector>, Vec<[u32; 3]>),
    convex: bool,
    rounding: f64,
) -> Option<Obstacle> {
    let vertices = vertices.into_iter().map(vector_to_na).collect();
    let triangles = triangles
        .into_iter()
        .map(|t| t.map(|i| i as usize))
        .collect();
    Some(Obstacle::Polyhedron {
        pose: Isometry3::identity(),
        mesh: Arc::new(Polyhedron::new(vertices, triangles, convex)?),
        rounding,
    })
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
        Obstacle::Polyhedron {
            pose,
            mesh,
            rounding,
        } => {
            let points: Vec<Vector> = mesh.vertices().iter().map(na_to_vector).collect();
            let hull = if *rounding > 0.0 {
                SharedShape::round_convex_hull(&points, *rounding as f32)
            } else {
                SharedShape::convex_hull(&points)
            };
            // (a non-convex mesh is drawn as its hull: parry3d's view is for culling)
            (*pose, hull.unwrap_or_else(|| SharedShape::ball(0.0)))
        }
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
mod tests;
