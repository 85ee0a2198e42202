//! Closed triangle meshes as signed distance functions (parry3d's convex hulls, convex
//! polyhedra and oriented trimeshes), in f64 \[contact.md §1\].
//!
//! φ(y) = ±‖y − c(y)‖, c(y) the closest point of the nearest triangle (Ericson, *Real-Time
//! Collision Detection*, §5.1.5, which also says which feature it lies on: a face, an edge
//! or a vertex). The sign: for a convex mesh, inside is where every face plane has
//! n_f·(y − p_f) ≤ 0, and there φ = max_f n_f·(y − p_f) (the nearest face's plane);
//! otherwise by the angle-weighted pseudo-normal of the nearest feature (Bærentzen and
//! Aanæs, *IEEE TVCG* 11 (2005) 243: y is outside iff (y − c)·N_feature > 0, for a closed,
//! consistently oriented mesh). With n = ∇φ and d = ‖y − c‖,
//!
//! ```text
//! face:   ∇²φ = 0
//! edge e: ∇²φ = ±(I − n nᵀ − e eᵀ)/d      (+ outside, − inside)
//! vertex: ∇²φ = ±(I − n nᵀ)/d
//! ```
//!
//! A closest point on an edge or a vertex whose normal is a neighbouring face's (a
//! diagonal of a flat face split into triangles) is a face. The cost is one closest-point
//! query per triangle: for meshes of tens to hundreds of triangles.

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::obstacle::Proximity;

/// Where on a triangle its closest point lies.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Feature {
    /// Inside the face.
    Face,
    /// On the edge from vertex slot i to slot (i + 1) % 3.
    Edge(usize),
    /// At vertex slot i.
    Vertex(usize),
}

/// A closed triangle mesh in its own frame, its triangles wound counter-clockwise seen
/// from outside.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    vertices: Vec<Vector3<f64>>,
    triangles: Vec<[usize; 3]>,
    normals: Vec<Vector3<f64>>,
    /// Per triangle, each edge's pseudo-normal (the sum of its two faces' normals).
    edge_normals: Vec<[Vector3<f64>; 3]>,
    /// Per vertex, the angle-weighted sum of its faces' normals.
    vertex_normals: Vec<Vector3<f64>>,
    convex: bool,
}

impl Polyhedron {
    /// The mesh of `vertices` and `triangles` (indices into `vertices`, wound
    /// counter-clockwise seen from outside), `convex` if it bounds a convex solid. `None`
    /// for an empty mesh, an index out of range or a degenerate triangle.
    pub fn new(
        vertices: Vec<Vector3<f64>>,
        triangles: Vec<[usize; 3]>,
        convex: bool,
    ) -> Option<Self> {
        if triangles.is_empty() || triangles.iter().flatten().any(|&i| i >= vertices.len()) {
            return None;
        }
        let mut normals = Vec::with_capacity(triangles.len());
        let mut vertex_normals = vec![Vector3::zeros(); vertices.len()];
        for t in &triangles {
            let [a, b, c] = t.map(|i| vertices[i]);
            let n = (b - a).cross(&(c - a));
            if n.norm().is_nan() || n.norm() <= 0.0 {
                return None;
            }
            let n = n.normalize();
            normals.push(n);
            for k in 0..3 {
                let (p, q, r) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let angle = (vertices[q] - vertices[p]).angle(&(vertices[r] - vertices[p]));
                vertex_normals[p] += n * angle;
            }
        }
        let mut edge_sum = std::collections::HashMap::new();
        for (t, n) in triangles.iter().zip(&normals) {
            for k in 0..3 {
                let key = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                *edge_sum.entry(key).or_insert_with(Vector3::zeros) += n;
            }
        }
        let edge_normals = triangles
            .iter()
            .map(|t| {
                [0, 1, 2].map(|k| {
                    let key = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                    edge_sum.get(&key).copied().unwrap_or_else(Vector3::zeros)
                })
            })
            .collect();
        Some(Self {
            vertices,
            triangles,
            normals,
            edge_normals,
            vertex_normals,
            convex,
        })
    }

    /// The vertices, in the mesh's frame \[m\].
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// Whether the mesh bounds a convex solid.
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// φ, ∇φ, ∇²φ at y (the mesh's frame).
    fn local(&self, y: &Vector3<f64>) -> Proximity {
        let mut best = (f64::INFINITY, 0, Vector3::zeros(), Feature::Face);
        for (i, t) in self.triangles.iter().enumerate() {
            let (c, feature) = closest_on_triangle(y, t.map(|k| self.vertices[k]));
            let d2 = (y - c).norm_squared();
            if d2 < best.0 {
                best = (d2, i, c, feature);
            }
        }
        let (d2, tri, c, feature) = best;
        let d = d2.sqrt();
        let face_normal = self.normals[tri];
        let pseudo = match feature {
            Feature::Face => face_normal,
            Feature::Edge(k) => self.edge_normals[tri][k],
            Feature::Vertex(k) => self.vertex_normals[self.triangles[tri][k]],
        };
        if self.convex {
            let (f, plane) = self
                .triangles
                .iter()
                .zip(&self.normals)
                .map(|(t, n)| (n.dot(&(y - self.vertices[t[0]])), *n))
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap_or((d, face_normal));
            if f <= 0.0 {
                return Proximity {
                    distance: f,
                    normal: plane,
                    closest: y - plane * f,
                    hessian: Matrix3::zeros(),
                };
            }
        }
        if d <= 0.0 {
            let n = pseudo.normalize();
            return Proximity {
                distance: 0.0,
                normal: n,
                closest: *y,
                hessian: Matrix3::zeros(),
            };
        }
        let outside = self.convex || (y - c).dot(&pseudo) > 0.0;
        let sign = if outside { 1.0 } else { -1.0 };
        let n = (y - c) / d * sign;
        let flat = n.dot(&face_normal).abs() > 1.0 - 1e-12;
        let hessian = match feature {
            _ if flat => Matrix3::zeros(),
            Feature::Face => Matrix3::zeros(),
            Feature::Edge(k) => {
                let t = self.triangles[tri];
                let e = (self.vertices[t[(k + 1) % 3]] - self.vertices[t[k]]).normalize();
                (Matrix3::identity() - n * n.transpose() - e * e.transpose()) * (sign / d)
            }
            Feature::Vertex(_) => (Matrix3::identity() - n * n.transpose()) * (sign / d),
        };
        Proximity {
            distance: sign * d,
            normal: n,
            closest: c,
            hessian,
        }
    }
}

/// The closest point of triangle (a, b, c) to p and the feature it lies on (Ericson §5.1.5).
fn closest_on_triangle(p: &Vector3<f64>, [a, b, c]: [Vector3<f64>; 3]) -> (Vector3<f64>, Feature) {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), Feature::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (a + ab * v + ac * w, Feature::Face)
}

/// φ, ∇φ, ∇²φ at x of `mesh` with frame `pose`, rounded by `rounding`.
pub(crate) fn proximity(
    mesh: &Polyhedron,
    pose: &Isometry3<f64>,
    rounding: f64,
    x: &Vector3<f64>,
) -> Proximity {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    let y = r.transpose() * (x - pose.translation.vector);
    let p = mesh.local(&y);
    let normal = r * p.normal;
    let distance = p.distance - rounding;
    Proximity {
        distance,
        normal,
        closest: x - normal * distance,
        hessian: r * p.hessian * r.transpose(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Obstacle;
    use nalgebra::{Translation3, UnitQuaternion};
    use std::sync::Arc;

    /// The box of half extents h as 12 triangles, wound outwards.
    fn box_mesh(h: Vector3<f64>, convex: bool) -> Polyhedron {
        let v: Vec<Vector3<f64>> = (0..8)
            .map(|i| {
                Vector3::new(
                    if i & 1 == 0 { -h.x } else { h.x },
                    if i & 2 == 0 { -h.y } else { h.y },
                    if i & 4 == 0 { -h.z } else { h.z },
                )
            })
            .collect();
        let quads = [
            [0, 2, 3, 1], // z−
            [4, 5, 7, 6], // z+
            [0, 1, 5, 4], // y−
            [2, 6, 7, 3], // y+
            [0, 4, 6, 2], // x−
            [1, 3, 7, 5], // x+
        ];
        let t = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        Polyhedron::new(v, t, convex).expect("a box")
    }

    #[test]
    fn a_box_mesh_is_the_cuboid_convex_or_not() {
        // the same φ, n and ∇²φ as the cuboid's closed form (`obstacle`), inside and out,
        // by the planes (convex) and by pseudo-normals (general)
        let pose = Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.5, 0.7)),
        );
        let h = Vector3::new(0.2, 0.1, 0.3);
        let cuboid = Obstacle::Cuboid {
            pose,
            half_extents: h,
        };
        let mut checked = 0;
        for convex in [true, false] {
            let mesh = Obstacle::Polyhedron {
                pose,
                mesh: Arc::new(box_mesh(h, convex)),
                rounding: 0.0,
            };
            for i in 0..9 {
                for j in 0..9 {
                    for k in 0..9 {
                        let x = pose.translation.vector
                            + Vector3::new(i as f64, j as f64, k as f64) / 8.0 * 0.9
                            - Vector3::repeat(0.45)
                            + Vector3::new(0.0031, -0.0017, 0.0023);
                        let (a, b) = (cuboid.proximity(&x), mesh.proximity(&x));
                        assert!((a.distance - b.distance).abs() < 1e-14, "{x:?} {a:?} {b:?}");
                        // inside, the general mesh's normal is the nearest face's (the same
                        // as the planes' but where two faces are equally near)
                        if a.distance > 0.0 || convex {
                            assert!((a.normal - b.normal).norm() < 1e-12, "{x:?}");
                            assert!((a.hessian - b.hessian).norm() < 1e-9, "{x:?}");
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 2 * 729);
    }

    #[test]
    fn a_non_convex_mesh_tells_inside_from_out_by_its_pseudo_normals() {
        // two boxes stacked into an L (the second on top of the first's +x half): a point
        // in the notch is outside, a point in either box inside
        let lower = box_mesh(Vector3::new(0.2, 0.1, 0.05), true);
        let mut v = lower.vertices().to_vec();
        let mut t: Vec<[usize; 3]> = lower.triangles.clone();
        let upper = box_mesh(Vector3::new(0.1, 0.1, 0.05), true);
        let shift = Vector3::new(0.1, 0.0, 0.1);
        v.extend(upper.vertices().iter().map(|p| p + shift));
        t.extend(upper.triangles.iter().map(|q| q.map(|i| i + 8)));
        // (the two boxes touch along z = 0.05: as one closed mesh they are two shells,
        // each closed and outward, which is all the pseudo-normal test needs)
        let l = Polyhedron::new(v, t, false).expect("a mesh");
        let at = |x: Vector3<f64>| l.local(&x).distance;
        assert!(
            at(Vector3::new(-0.1, 0.0, 0.1)) > 0.0,
            "the notch is outside"
        );
        assert!((at(Vector3::new(-0.1, 0.0, 0.1)) - 0.05).abs() < 1e-15);
        assert!(
            at(Vector3::new(-0.1, 0.0, 0.0)) < 0.0,
            "the lower box is inside"
        );
        assert!(
            at(Vector3::new(0.1, 0.0, 0.12)) < 0.0,
            "the upper box is inside"
        );
        assert!((at(Vector3::new(0.1, 0.0, 0.3)) - 0.15).abs() < 1e-15);
    }
}
