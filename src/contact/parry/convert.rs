//! The one place where the f32 glam types of parry3d and rapier meet the solver's f64
//! nalgebra types (`rapier::convert` re-exports it).
//!
//! Poses are read from rapier in f32 and promoted to f64 at once (quaternions are
//! renormalised: an f32 quaternion cast to f64 is off unit norm by ~1e-8); relative poses
//! are then formed in f64, so that a rod's deflection is not lost to the f32 resolution of
//! absolute coordinates (an ulp is 1.2e-7 m at 1 m from the origin).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use parry3d::math::{Pose, Rot3 as Rotation, Vector};

/// A rapier vector as f64.
pub fn vector_to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// An f64 vector as a rapier vector (rounded to f32).
pub fn na_to_vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A rapier rotation (glam quaternion, xyzw) as a unit quaternion in f64.
pub fn rotation_to_na(q: Rotation) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(
        f64::from(q.w),
        f64::from(q.x),
        f64::from(q.y),
        f64::from(q.z),
    ))
}

/// An f64 unit quaternion as a rapier rotation.
pub fn na_to_rotation(q: &UnitQuaternion<f64>) -> Rotation {
    Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

/// A rapier pose as an f64 isometry.
pub fn pose_to_na(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(vector_to_na(p.translation)),
        rotation_to_na(p.rotation),
    )
}

/// An f64 isometry as a rapier pose.
pub fn na_to_pose(iso: &Isometry3<f64>) -> Pose {
    Pose::from_parts(
        na_to_vector(&iso.translation.vector),
        na_to_rotation(&iso.rotation),
    )
}
