//! The URDF tree in f64: link poses with every joint at zero, and the planarity rule.
//!
//! A joint's origin is the child link's frame in the parent link's frame (at zero joint
//! coordinate): root_from_child = root_from_parent · parent_from_child (see `frames` for
//! the `rpy` convention).

use std::collections::HashMap;

use nalgebra::{Isometry3, Vector3};
use rapier3d_urdf::urdf_rs::{self, Robot};
use roxmltree::Document;

use super::error::UrdfError;
use super::frames::origin_pose;
use super::joint_type::{mobility, JointDof, Mobility};
use super::xml::urdf_site;

/// How parallel or perpendicular two unit axes must be for the planarity rule: |a × b| or
/// |a · b| below this. The axes come from f64 compositions of the file's numbers, so they
/// are exact to ~1e-16 per rotation.
pub(crate) const AXIS_TOLERANCE: f64 = 1e-9;

/// The links of a robot arranged as a tree.
#[derive(Clone, Debug)]
pub(crate) struct Tree {
    /// Every link's frame in the root's frame, every joint at zero (roots at the identity).
    pub(crate) root_from_link: HashMap<String, Isometry3<f64>>,
    /// The index (into `Robot::joints`) of each non-root link's parent joint.
    pub(crate) parent_joint: HashMap<String, usize>,
    /// The links no joint has as child.
    pub(crate) roots: Vec<String>,
}

/// Arranges `robot` as a tree, checking that every joint names existing links, that no
/// link has two parent joints and that there is no cycle (rapier3d-urdf would panic or
/// misplace links otherwise).
pub(crate) fn tree(robot: &Robot, doc: &Document<'_>, file: &str) -> Result<Tree, UrdfError> {
    let invalid = |joint: &str, attribute: &str, message: String| {
        UrdfError::invalid(
            file,
            &urdf_site(doc, "joint", joint),
            Some(attribute),
            message,
        )
    };
    let exists = |name: &str| robot.links.iter().any(|l| l.name == name);
    let mut parent_joint = HashMap::new();
    for (i, joint) in robot.joints.iter().enumerate() {
        for (end, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
            if !exists(link) {
                return Err(invalid(
                    &joint.name,
                    end,
                    format!("no <link name=\"{link}\"> in the robot"),
                ));
            }
        }
        if let Some(first) = parent_joint.insert(joint.child.link.clone(), i) {
            return Err(invalid(
                &joint.name,
                "child",
                format!(
                    "link `{}` is already the child of joint `{}`; URDF is a tree (close loops with <rodchain:loop_joint>)",
                    joint.child.link, robot.joints[first].name
                ),
            ));
        }
    }
    let roots: Vec<String> = robot
        .links
        .iter()
        .filter(|l| !parent_joint.contains_key(&l.name))
        .map(|l| l.name.clone())
        .collect();
    let mut root_from_link: HashMap<String, Isometry3<f64>> = roots
        .iter()
        .map(|r| (r.clone(), Isometry3::identity()))
        .collect();
    let mut stack = roots.clone();
    while let Some(link) = stack.pop() {
        let pose = root_from_link[&link];
        for joint in robot.joints.iter().filter(|j| j.parent.link == link) {
            root_from_link.insert(joint.child.link.clone(), pose * origin_pose(&joint.origin));
            stack.push(joint.child.link.clone());
        }
    }
    if let Some(joint) = robot
        .joints
        .iter()
        .find(|j| !root_from_link.contains_key(&j.child.link))
    {
        return Err(invalid(
            &joint.name,
            "parent",
            "this joint is part of a cycle of joints; URDF is a tree (close loops with <rodchain:loop_joint>)".into(),
        ));
    }
    Ok(Tree {
        root_from_link,
        parent_joint,
        roots,
    })
}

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
    pub(crate) fn of(mobility: Mobility, axis: Vector3<f64>) -> Self {
        match mobility {
            Mobility::Fixed => Freedom::None,
            Mobility::One(JointDof::Revolute) => Freedom::Rotation(axis),
            Mobility::One(JointDof::Prismatic) => Freedom::Translation(axis),
            Mobility::Several => Freedom::Several,
        }
    }
}

/// What a URDF joint lets move, its axis in the root frame (`root_from_joint` is the joint
/// frame, i.e. the child link's frame at zero).
pub(crate) fn freedom(joint: &urdf_rs::Joint, root_from_joint: &Isometry3<f64>) -> Freedom {
    let axis = Vector3::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]);
    let world_axis = root_from_joint.rotation * axis.try_normalize(0.0).unwrap_or_else(Vector3::x);
    Freedom::of(mobility(&joint.joint_type), world_axis)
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
