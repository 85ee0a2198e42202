//! The box's signed distance function and its bounding box (see `obstacle` for the table).

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::obstacle::Proximity;

/// The axis-aligned box holding a box of frame `pose` and half extents `half_extents`.
pub(crate) fn box_around(pose: &Isometry3<f64>, half_extents: &Vector3<f64>) -> super::Aabb {
    let r = pose.rotation.to_rotation_matrix();
    let extent = r.matrix().abs() * half_extents;
    let c = pose.translation.vector;
    super::Aabb {
        min: c - extent,
        max: c + extent,
    }
}

/// φ, ∇φ, ∇²φ of a box with frame `pose` and half extents h, at x.
pub(crate) fn cuboid(pose: &Isometry3<f64>, h: &Vector3<f64>, x: &Vector3<f64>) -> Proximity {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    let y = r.transpose() * (x - pose.translation.vector);
    let q = y.abs() - h;
    let outside = q.iter().any(|v| *v > 0.0);
    let (distance, normal_local, hessian_local) =
        if outside {
            let clamped = Vector3::from_fn(|i, _| y[i].clamp(-h[i], h[i]));
            let diff = y - clamped;
            let d = diff.norm();
            let n = diff / d;
            // the closest point follows y along the axes where y is within the box (face,
            // edge, corner regions); P_c projects on the others
            let pc = Matrix3::from_diagonal(&Vector3::from_fn(|i, _| {
                if y[i].abs() > h[i] {
                    1.0
                } else {
                    0.0
                }
            }));
            (d, n, (pc - n * n.transpose()) / d)
        } else {
            let axis = q.imax();
            let mut n = Vector3::zeros();
            n[axis] = if y[axis] >= 0.0 { 1.0 } else { -1.0 };
            (q[axis], n, Matrix3::zeros())
        };
    let normal = r * normal_local;
    Proximity {
        distance,
        normal,
        closest: x - normal * distance,
        hessian: r * hessian_local * r.transpose(),
    }
}
