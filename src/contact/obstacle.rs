//! Rigid obstacles as signed distance functions φ(x), with their gradient and Hessian.
//!
//! φ(x) is the distance from x to the obstacle's surface, positive outside and negative
//! inside; its gradient n = ∇φ is the unit outward normal (out of the obstacle, towards the
//! rod) at the closest surface point x − φ n, and its Hessian ∇²φ is the obstacle's
//! curvature seen from x. A rod node at x with tube radius r has the gap g = φ(x) − r
//! \[contact.md §1\].
//!
//! | obstacle | φ(x) | ∇²φ(x) |
//! |---|---|---|
//! | plane (p, n) | n·(x − p) | 0 |
//! | sphere (c, R) | \|x − c\| − R | (I − n nᵀ)/\|x − c\| |
//! | capsule (a, b, R) | \|x − c(x)\| − R, c the closest axis point | (I − n nᵀ − e eᵀ)/d inside the axis span, (I − n nᵀ)/d beyond an end |
//! | cuboid (pose, h) | outside: \|y − clamp(y, −h, h)\|; inside: maxᵢ(\|yᵢ\| − hᵢ) | outside: (P_c − n nᵀ)/d, P_c the clamped axes; inside: 0 |
//! | cylinder, cone (pose, h, R, b) | f(ρ, a) − b, the distance to the profile in the (radius, axis) half-plane | through ρ (`revolved`) |
//! | polyhedron (pose, mesh, b) | ±‖y − c(y)‖ − b, c the nearest triangle's closest point | 0 on a face, (I − n nᵀ − e eᵀ)/d on an edge, (I − n nᵀ)/d at a vertex (`polyhedron`) |
//!
//! (y = the point in the cuboid's frame; d the distance to the closest feature.) At a point
//! where the closest surface point is not unique (a sphere's centre, a capsule's axis) the
//! normal is a fixed perpendicular and the Hessian is taken as zero; such points are far
//! inside the obstacle, where no converged rod is.

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use super::polyhedron::{self, Polyhedron};

use super::cuboid::{box_around, cuboid};
use super::revolved::{self, Profile};

/// One rigid obstacle, in the frame its coordinates are given in (W in a case file).
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// The half-space behind a plane: {x : n·(x − p) ≤ 0}; `normal` points out of it.
    Plane {
        /// A point p of the plane \[m\].
        point: Vector3<f64>,
        /// The unit normal n, pointing out of the obstacle (towards the rod).
        normal: Vector3<f64>,
    },
    /// A solid ball.
    Sphere {
        /// The centre c \[m\].
        center: Vector3<f64>,
        /// R \[m\].
        radius: f64,
    },
    /// The points within `radius` of the segment from `a` to `b` (a cylinder with
    /// hemispherical ends).
    Capsule {
        /// One end of the axis \[m\].
        a: Vector3<f64>,
        /// The other end of the axis \[m\].
        b: Vector3<f64>,
        /// R \[m\].
        radius: f64,
    },
    /// A solid box.
    Cuboid {
        /// The box's frame: its centre and axes (frame_from_box).
        pose: Isometry3<f64>,
        /// Half the box's side along each of its axes \[m\].
        half_extents: Vector3<f64>,
    },
    /// A solid cylinder about its frame's y axis (rapier's and parry3d's `Cylinder`),
    /// rounded by `rounding` (`RoundCylinder`; 0 for sharp rims).
    Cylinder {
        /// The cylinder's frame: its centre and axes, the axis along its y (frame_from_cylinder).
        pose: Isometry3<f64>,
        /// h \[m\]: the end faces are at y = ±h.
        half_height: f64,
        /// R \[m\].
        radius: f64,
        /// b \[m\]: the surface is the points at b from the sharp cylinder (0: sharp).
        rounding: f64,
    },
    /// A solid cone about its frame's y axis (rapier's and parry3d's `Cone`): apex at
    /// y = +h, base disc of radius R at y = −h, rounded by `rounding` (`RoundCone`).
    Cone {
        /// The cone's frame: the centre of its axis and its axes, the axis along its y.
        pose: Isometry3<f64>,
        /// h \[m\]: half the apex-to-base height.
        half_height: f64,
        /// R \[m\], the base disc's radius.
        radius: f64,
        /// b \[m\]: the surface is the points at b from the sharp cone (0: sharp).
        rounding: f64,
    },
    /// A closed triangle mesh (parry3d's convex hulls and convex polyhedra, and oriented
    /// trimeshes), rounded by `rounding` (`RoundConvexPolyhedron`).
    Polyhedron {
        /// The mesh's frame (frame_from_mesh).
        pose: Isometry3<f64>,
        /// The mesh, in its frame.
        mesh: Arc<Polyhedron>,
        /// b \[m\]: the surface is the points at b from the mesh (0: the mesh itself).
        rounding: f64,
    },
}

/// What an obstacle looks like from one point x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proximity {
    /// φ(x) \[m\]: the signed distance to the surface (negative inside).
    pub distance: f64,
    /// n = ∇φ(x): the unit outward normal at the closest surface point.
    pub normal: Vector3<f64>,
    /// The closest surface point x − φ n \[m\].
    pub closest: Vector3<f64>,
    /// ∇²φ(x) \[1/m\]: how the normal turns as x moves (symmetric, n in its null space).
    pub hessian: Matrix3<f64>,
}

/// The smallest distance from a centre or axis at which the normal is still defined; closer
/// points get a fixed normal and no curvature.
const DEGENERATE: f64 = 1e-300;

/// A unit vector perpendicular to `axis` (or e_x for a zero axis).
fn perpendicular(axis: &Vector3<f64>) -> Vector3<f64> {
    let trial = if axis.x.abs() < 0.9 * axis.norm() {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let p = trial - axis * (axis.dot(&trial) / axis.norm_squared().max(DEGENERATE));
    p.normalize()
}

/// The proximity of x to a point c (a ball of radius `radius` about it), with `axis` (a unit
/// vector or zero) the direction along which c itself follows x.
fn from_point(x: &Vector3<f64>, c: &Vector3<f64>, radius: f64, axis: &Vector3<f64>) -> Proximity {
    let diff = x - c;
    let d = diff.norm();
    let (normal, hessian) = if d > DEGENERATE {
        let n = diff / d;
        // ∇²|x − c| = (I − n nᵀ − e eᵀ)/d when c slides along e with x, (I − n nᵀ)/d otherwise
        (
            n,
            (Matrix3::identity() - n * n.transpose() - axis * axis.transpose()) / d,
        )
    } else {
        (perpendicular(axis), Matrix3::zeros())
    };
    Proximity {
        distance: d - radius,
        normal,
        closest: c + normal * radius,
        hessian,
    }
}

impl Obstacle {
    /// φ, ∇φ and ∇²φ at the point x (same frame as the obstacle).
    pub fn proximity(&self, x: &Vector3<f64>) -> Proximity {
        match self {
            Obstacle::Plane { point, normal } => {
                let distance = normal.dot(&(x - point));
                Proximity {
                    distance,
                    normal: *normal,
                    closest: x - normal * distance,
                    hessian: Matrix3::zeros(),
                }
            }
            Obstacle::Sphere { center, radius } => {
                from_point(x, center, *radius, &Vector3::zeros())
            }
            Obstacle::Capsule { a, b, radius } => {
                let ab = b - a;
                let len2 = ab.norm_squared();
                let t = if len2 > 0.0 {
                    (x - a).dot(&ab) / len2
                } else {
                    0.0
                };
                if t > 0.0 && t < 1.0 {
                    from_point(x, &(a + ab * t), *radius, &(ab / len2.sqrt()))
                } else {
                    let end = if t <= 0.0 { a } else { b };
                    let mut p = from_point(x, end, *radius, &Vector3::zeros());
                    if (x - end).norm() <= DEGENERATE && len2 > 0.0 {
                        p.normal = perpendicular(&ab);
                        p.closest = end + p.normal * *radius;
                    }
                    p
                }
            }
            Obstacle::Cuboid { pose, half_extents } => cuboid(pose, half_extents, x),
            Obstacle::Cylinder {
                pose,
                half_height,
                radius,
                rounding,
            } => revolved::proximity(Profile::Cylinder, pose, *half_height, *radius, *rounding, x),
            Obstacle::Cone {
                pose,
                half_height,
                radius,
                rounding,
            } => revolved::proximity(Profile::Cone, pose, *half_height, *radius, *rounding, x),
            Obstacle::Polyhedron {
                pose,
                mesh,
                rounding,
            } => polyhedron::proximity(mesh, pose, *rounding, x),
        }
    }

    /// The same obstacle seen from another frame: `other_from_this * obstacle`.
    pub fn transformed(&self, other_from_this: &Isometry3<f64>) -> Obstacle {
        let point = |v: &Vector3<f64>| (other_from_this * Point3::from(*v)).coords;
        match self {
            Obstacle::Plane { point: p, normal } => Obstacle::Plane {
                point: point(p),
                normal: other_from_this.rotation * normal,
            },
            Obstacle::Sphere { center, radius } => Obstacle::Sphere {
                center: point(center),
                radius: *radius,
            },
            Obstacle::Capsule { a, b, radius } => Obstacle::Capsule {
                a: point(a),
                b: point(b),
                radius: *radius,
            },
            Obstacle::Cuboid { pose, half_extents } => Obstacle::Cuboid {
                pose: other_from_this * pose,
                half_extents: *half_extents,
            },
            Obstacle::Cylinder {
                pose,
                half_height,
                radius,
                rounding,
            } => Obstacle::Cylinder {
                pose: other_from_this * pose,
                half_height: *half_height,
                radius: *radius,
                rounding: *rounding,
            },
            Obstacle::Cone {
                pose,
                half_height,
                radius,
                rounding,
            } => Obstacle::Cone {
                pose: other_from_this * pose,
                half_height: *half_height,
                radius: *radius,
                rounding: *rounding,
            },
            Obstacle::Polyhedron {
                pose,
                mesh,
                rounding,
            } => Obstacle::Polyhedron {
                pose: other_from_this * pose,
                mesh: mesh.clone(),
                rounding: *rounding,
            },
        }
    }

    /// Whether the obstacle is convex (every kind but a non-convex mesh): then φ is convex
    /// along any line.
    pub fn is_convex(&self) -> bool {
        match self {
            Obstacle::Polyhedron { mesh, .. } => mesh.is_convex(),
            _ => true,
        }
    }

    /// A short name of the obstacle's kind, for messages ("plane", "sphere", …).
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Plane { .. } => "plane",
            Obstacle::Sphere { .. } => "sphere",
            Obstacle::Capsule { .. } => "capsule",
            Obstacle::Cuboid { .. } => "cuboid",
            Obstacle::Cylinder { .. } => "cylinder",
            Obstacle::Cone { .. } => "cone",
            Obstacle::Polyhedron { mesh, .. } if mesh.is_convex() => "convex polyhedron",
            Obstacle::Polyhedron { .. } => "mesh",
        }
    }

    /// The axis-aligned box that holds the obstacle, or `None` for a plane (unbounded).
    pub fn aabb(&self) -> Option<super::Aabb> {
        match self {
            Obstacle::Plane { .. } => None,
            Obstacle::Sphere { center, radius } => Some(super::Aabb::around(&[*center], *radius)),
            Obstacle::Capsule { a, b, radius } => Some(super::Aabb::around(&[*a, *b], *radius)),
            Obstacle::Cuboid { pose, half_extents } => Some(box_around(pose, half_extents)),
            Obstacle::Cylinder {
                pose,
                half_height,
                radius,
                rounding,
            }
            | Obstacle::Cone {
                pose,
                half_height,
                radius,
                rounding,
            } => Some(box_around(
                pose,
                &(Vector3::new(*radius, *half_height, *radius).add_scalar(*rounding)),
            )),
            Obstacle::Polyhedron {
                pose,
                mesh,
                rounding,
            } => {
                let points: Vec<Vector3<f64>> = mesh
                    .vertices()
                    .iter()
                    .map(|v| (pose * Point3::from(*v)).coords)
                    .collect();
                Some(super::Aabb::around(&points, *rounding))
            }
        }
    }
}

#[cfg(test)]
#[path = "obstacle_tests.rs"]
mod tests;
