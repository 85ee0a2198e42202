//! URDF's frame conventions in f64: a pose from `xyz` and `rpy`, a joint's `<origin>`, and
//! the joint frame whose x axis is a joint's `<axis>`. A foundation layer of `urdf`: plain
//! nalgebra, used by the XML readers and the layers above.
//!
//! `rpy` are URDF's fixed-axis roll, pitch, yaw: R = R_z(yaw) R_y(pitch) R_x(roll), the
//! convention urdf-rs and rapier3d-urdf use.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_urdf::urdf_rs;

/// The pose of `xyz` and fixed-axis roll-pitch-yaw `rpy` (rad).
pub(crate) fn xyz_rpy_pose(xyz: &Vector3<f64>, rpy: &Vector3<f64>) -> Isometry3<f64> {
    // nalgebra applies roll about x, then pitch about y, then yaw about z, all about fixed
    // axes: R_z(yaw) R_y(pitch) R_x(roll), URDF's convention.
    Isometry3::from_parts(
        Translation3::from(*xyz),
        UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
    )
}

/// A URDF `<origin>` as an isometry.
pub(crate) fn origin_pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    xyz_rpy_pose(
        &Vector3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        &Vector3::new(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// The frame whose x axis is `axis`: the minimal rotation taking x to it, as rapier3d-urdf
/// builds its joint frames (`GenericJoint::complete_ang_frame`).
pub(crate) fn axis_basis(axis: &Vector3<f64>) -> Isometry3<f64> {
    let rotation = UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = −x: half a turn about z
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    });
    Isometry3::from_parts(Translation3::identity(), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// URDF's rpy is R_z(yaw) R_y(pitch) R_x(roll) (fixed axes, roll first); exact to
    /// rounding (1e-15) for a generic triple.
    #[test]
    fn rpy_is_fixed_axis_roll_then_pitch_then_yaw() {
        let (r, p, y) = (0.3, -0.7, 1.9);
        let got = xyz_rpy_pose(&Vector3::zeros(), &Vector3::new(r, p, y)).rotation;
        let want = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
        assert!(got.angle_to(&want) < 1e-14, "{got} vs {want}");
    }
}
