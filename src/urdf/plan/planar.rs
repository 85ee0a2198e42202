//! The plan's part of `model="auto"` (see `docs/urdf-extension.md`): whether the rigid
//! mechanism is planar and about which axis (rule 1), and which links no joint ties to a
//! root (rule 2). Part of the `plan` layer; the rod's own rules (3, 4) need the world's
//! gravity and are applied at insertion (`insert::rods`).

use std::collections::HashSet;

use nalgebra::Vector3;
use rapier3d_urdf::urdf_rs::Robot;

use crate::urdf::extension::LoopJoint;
use crate::urdf::joint_type::{loop_joint_type, mobility, JointDof, Mobility};
use crate::urdf::robot::Tree;

/// How parallel or perpendicular two unit axes must be for the planarity rule: |a × b| or
/// |a · b| below this. The axes come from f64 compositions of the file's numbers, so they
/// are exact to ~1e-16 per rotation.
pub(crate) const AXIS_TOLERANCE: f64 = 1e-9;

/// What a joint lets move, for the planarity rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Freedom {
    /// Nothing (fixed).
    None,
    /// A rotation about this unit axis.
    Rotation(Vector3<f64>),
    /// A translation along this unit axis.
    Translation(Vector3<f64>),
    /// More than one coordinate (floating, planar, spherical).
    Several,
}

impl Freedom {
    /// What a joint of `mobility` lets move, about or along `axis` (unit, root frame).
    fn of(mobility: Mobility, axis: Vector3<f64>) -> Self {
        match mobility {
            Mobility::Fixed => Freedom::None,
            Mobility::One(JointDof::Revolute) => Freedom::Rotation(axis),
            Mobility::One(JointDof::Prismatic) => Freedom::Translation(axis),
            Mobility::Several => Freedom::Several,
        }
    }
}

/// What the joints of the rigid mechanism let move, their axes in the root frame: `rigid`'s
/// URDF joints (a joint's frame is its child link's frame at zero), then the loop joints.
pub(crate) fn freedoms(rigid: &Robot, loops: &[LoopJoint], tree: &Tree) -> Vec<Freedom> {
    let urdf = rigid.joints.iter().map(|j| {
        let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        let root_axis = tree.root_from_link[&j.child.link].rotation
            * axis.try_normalize(0.0).unwrap_or_else(Vector3::x);
        Freedom::of(mobility(&j.joint_type), root_axis)
    });
    let closing = loops.iter().map(|l| {
        let root_axis =
            tree.root_from_link[&l.parent].rotation * (l.parent_from_joint.rotation * l.axis);
        Freedom::of(mobility(&loop_joint_type(l.kind)), root_axis)
    });
    urdf.chain(closing).collect()
}

/// The mechanism's plane normal a when it is planar: every rotation axis parallel to one
/// axis a (the first one found), every translation perpendicular to a, nothing with several
/// coordinates. `None` when it is not planar, or has no rotation to define a.
pub(crate) fn planar_axis(freedoms: &[Freedom]) -> Option<Vector3<f64>> {
    let a = freedoms.iter().find_map(|f| match f {
        Freedom::Rotation(axis) => Some(*axis),
        _ => None,
    })?;
    freedoms
        .iter()
        .all(|f| match f {
            Freedom::None => true,
            Freedom::Rotation(b) => a.cross(b).norm() < AXIS_TOLERANCE,
            Freedom::Translation(b) => a.dot(b).abs() < AXIS_TOLERANCE,
            Freedom::Several => false,
        })
        .then_some(a)
}

/// The links of `rigid` that are not connected, through its joints and the loop joints, to a
/// root of the full robot (`roots`): they are held only by rods (a payload at a flexible
/// link's end, and its own children).
pub(crate) fn held_by_rods_only(
    rigid: &Robot,
    loops: &[LoopJoint],
    roots: &[String],
) -> HashSet<String> {
    let edges: Vec<(&str, &str)> = rigid
        .joints
        .iter()
        .map(|j| (j.parent.link.as_str(), j.child.link.as_str()))
        .chain(loops.iter().map(|l| (l.parent.as_str(), l.child.as_str())))
        .collect();
    let mut reached: HashSet<&str> = roots.iter().map(String::as_str).collect();
    loop {
        let before = reached.len();
        for (a, b) in &edges {
            if reached.contains(a) || reached.contains(b) {
                reached.insert(a);
                reached.insert(b);
            }
        }
        if reached.len() == before {
            break;
        }
    }
    rigid
        .links
        .iter()
        .filter(|l| !reached.contains(l.name.as_str()))
        .map(|l| l.name.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rotations about parallel axes and translations across them are planar; a
    /// translation along the axis, or a second rotation direction, is not.
    #[test]
    fn planar_axis_accepts_parallel_rotations_and_perpendicular_translations() {
        let y = Vector3::y();
        let planar = [
            Freedom::Rotation(y),
            Freedom::Rotation(-y),
            Freedom::Translation(Vector3::z()),
            Freedom::None,
        ];
        assert_eq!(planar_axis(&planar), Some(y));
        let lifted = [Freedom::Rotation(y), Freedom::Translation(y)];
        assert_eq!(planar_axis(&lifted), None);
        let spatial = [Freedom::Rotation(y), Freedom::Rotation(Vector3::x())];
        assert_eq!(planar_axis(&spatial), None);
        assert_eq!(planar_axis(&[Freedom::Translation(Vector3::z())]), None);
    }
}
