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
//!
//! (y = the point in the cuboid's frame; d the distance to the closest feature.) At a point
//! where the closest surface point is not unique (a sphere's centre, a capsule's axis) the
//! normal is a fixed perpendicular and the Hessian is taken as zero; such points are far
//! inside the obstacle, where no converged rod is.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use super::cuboid::{box_around, cuboid};
use super::revolved::{self, Profile};

/// One rigid obstacle, in the frame its coordinates are given in (W in a case file).
#[derive(Clone, Copy, Debug, PartialEq)]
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn obstacles() -> Vec<Obstacle> {
        vec![
            Obstacle::Plane {
                point: Vector3::new(0.1, -0.2, 0.3),
                normal: Vector3::new(1.0, 2.0, -2.0) / 3.0,
            },
            Obstacle::Sphere {
                center: Vector3::new(0.2, 0.1, -0.1),
                radius: 0.3,
            },
            Obstacle::Capsule {
                a: Vector3::new(-0.2, 0.0, 0.1),
                b: Vector3::new(0.3, 0.2, 0.0),
                radius: 0.15,
            },
            Obstacle::Cuboid {
                pose: Isometry3::from_parts(
                    Translation3::new(0.05, -0.1, 0.2),
                    UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.7)),
                ),
                half_extents: Vector3::new(0.2, 0.1, 0.3),
            },
        ]
    }

    /// Points spread around the obstacles, inside and out, away from their medial axes.
    fn points() -> Vec<Vector3<f64>> {
        let mut out = Vec::new();
        for i in 0..7 {
            for j in 0..7 {
                for k in 0..7 {
                    let v = Vector3::new(i as f64, j as f64, k as f64) / 6.0 * 1.2
                        - Vector3::repeat(0.6)
                        + Vector3::new(0.013, 0.007, -0.011);
                    out.push(v);
                }
            }
        }
        out
    }

    #[test]
    fn gradient_and_hessian_match_central_differences() {
        // Central differences with step h: error O(h² φ''') ≈ h²/d² ≤ 1e-8 here; rounding
        // ε/h ≈ 2e-10 (gradient) and ε/h² ≈ 2e-6·d⁻¹ (Hessian from gradient differences
        // of the analytic gradient, so ε/h only). Points within 4h of an edge or medial
        // set are skipped: there φ is not twice differentiable.
        let h = 1e-6;
        let mut checked = 0;
        for ob in obstacles() {
            for x in points() {
                let p = ob.proximity(&x);
                let mut near_kink = false;
                let mut grad = Vector3::zeros();
                let mut hess = Matrix3::zeros();
                for a in 0..3 {
                    let mut e = Vector3::zeros();
                    e[a] = 4.0 * h;
                    let (pp, pm) = (ob.proximity(&(x + e)), ob.proximity(&(x - e)));
                    if (pp.hessian - pm.hessian).norm() > 1e-3 * (1.0 + p.hessian.norm()) {
                        near_kink = true;
                    }
                    e[a] = h;
                    let (fp, fm) = (ob.proximity(&(x + e)), ob.proximity(&(x - e)));
                    grad[a] = (fp.distance - fm.distance) / (2.0 * h);
                    hess.set_column(a, &((fp.normal - fm.normal) / (2.0 * h)));
                }
                if near_kink || p.distance.abs() < 1e-9 {
                    continue;
                }
                checked += 1;
                assert!((grad - p.normal).norm() < 1e-7, "{ob:?} at {x:?}");
                assert!((p.normal.norm() - 1.0).abs() < 1e-12);
                let scale = 1.0 + p.hessian.norm();
                assert!(
                    (hess - p.hessian).norm() < 1e-5 * scale,
                    "{ob:?} at {x:?}: {hess} vs {}",
                    p.hessian
                );
                // the closest point is on the surface: φ there is zero
                assert!(ob.proximity(&p.closest).distance.abs() < 1e-12);
            }
        }
        assert!(checked > 1000, "only {checked} points checked");
    }

    #[test]
    fn distances_are_those_of_the_shapes() {
        let sphere = Obstacle::Sphere {
            center: Vector3::zeros(),
            radius: 1.0,
        };
        assert!((sphere.proximity(&Vector3::new(0.0, 3.0, 4.0)).distance - 4.0).abs() < 1e-15);
        let cap = Obstacle::Capsule {
            a: Vector3::zeros(),
            b: Vector3::new(0.0, 0.0, 2.0),
            radius: 0.5,
        };
        let side = cap.proximity(&Vector3::new(1.5, 0.0, 1.0));
        assert!((side.distance - 1.0).abs() < 1e-15);
        assert!((side.normal - Vector3::x()).norm() < 1e-15);
        let beyond = cap.proximity(&Vector3::new(0.0, 0.0, 3.0));
        assert!((beyond.distance - 0.5).abs() < 1e-15);
        let cube = Obstacle::Cuboid {
            pose: Isometry3::identity(),
            half_extents: Vector3::new(1.0, 2.0, 3.0),
        };
        let inside = cube.proximity(&Vector3::new(0.5, 0.0, 0.0));
        assert!((inside.distance + 0.5).abs() < 1e-15);
        assert_eq!(inside.normal, Vector3::x());
        let corner = cube.proximity(&Vector3::new(2.0, 3.0, 4.0));
        assert!((corner.distance - 3f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn transforming_moves_the_distance_field() {
        let iso = Isometry3::from_parts(
            Translation3::new(0.3, -0.2, 0.5),
            UnitQuaternion::from_scaled_axis(Vector3::new(-0.4, 0.9, 0.2)),
        );
        for ob in obstacles() {
            let moved = ob.transformed(&iso);
            for x in points().iter().step_by(17) {
                let y = (iso * Point3::from(*x)).coords;
                let (a, b) = (ob.proximity(x), moved.proximity(&y));
                assert!((a.distance - b.distance).abs() < 1e-14);
                assert!((iso.rotation * a.normal - b.normal).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn degenerate_points_get_a_unit_normal_and_no_curvature() {
        let cap = Obstacle::Capsule {
            a: Vector3::zeros(),
            b: Vector3::z(),
            radius: 0.2,
        };
        for x in [Vector3::new(0.0, 0.0, 0.5), Vector3::zeros(), Vector3::z()] {
            let p = cap.proximity(&x);
            assert!((p.normal.norm() - 1.0).abs() < 1e-15);
            assert!(p.normal.z.abs() < 1e-15, "normal {:?}", p.normal);
            assert_eq!(p.hessian, Matrix3::zeros());
            assert!((p.distance + 0.2).abs() < 1e-15);
        }
    }
}
