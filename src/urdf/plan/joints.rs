//! The loop joints and motors checked against the rigid robot. Part of the `plan` layer.

use std::collections::HashSet;

use rapier3d_urdf::urdf_rs::Robot;

use crate::urdf::error::UrdfError;
use crate::urdf::extension::{Extension, LoopJoint, Motor};
use crate::urdf::joint_type::{loop_joint_type, mobility, type_name, JointDof};

/// Checks each loop joint: a name of its own, rigid and distinct parent and child links.
pub(crate) fn check_loops(
    ext: &Extension,
    rigid: &Robot,
    flexible: &HashSet<&str>,
    file: &str,
) -> Result<Vec<LoopJoint>, UrdfError> {
    for (i, l) in ext.loop_joints.iter().enumerate() {
        let err = |attribute: &str, message: String| {
            UrdfError::invalid(file, &l.site, Some(attribute), message)
        };
        if rigid.joints.iter().any(|j| j.name == l.name)
            || ext.loop_joints[..i].iter().any(|k| k.name == l.name)
        {
            return Err(err(
                "name",
                format!(
                    "a joint named `{}` already exists; give the loop joint its own name",
                    l.name
                ),
            ));
        }
        for (attribute, link) in [("parent", &l.parent), ("child", &l.child)] {
            if flexible.contains(link.as_str()) {
                return Err(err(
                    attribute,
                    format!("link `{link}` is flexible; a loop joint joins rigid links"),
                ));
            }
            if !rigid.links.iter().any(|k| &k.name == link) {
                return Err(err(
                    attribute,
                    format!("no <link name=\"{link}\"> in the robot"),
                ));
            }
        }
        if l.parent == l.child {
            return Err(err(
                "child",
                "the child is the parent; a loop joint joins two links".into(),
            ));
        }
    }
    Ok(ext.loop_joints.clone())
}

/// Checks each motor: its joint exists between rigid links and has one coordinate.
pub(crate) fn check_motors(
    ext: &Extension,
    robot: &Robot,
    rigid: &Robot,
    file: &str,
) -> Result<Vec<(Motor, JointDof)>, UrdfError> {
    ext.motors
        .iter()
        .map(|m| {
            let err = |message: String| UrdfError::invalid(file, &m.site, Some("joint"), message);
            let joint_type = if let Some(j) = rigid.joints.iter().find(|j| j.name == m.joint) {
                j.joint_type.clone()
            } else if let Some(l) = ext.loop_joints.iter().find(|l| l.name == m.joint) {
                loop_joint_type(l.kind)
            } else if robot.joints.iter().any(|j| j.name == m.joint) {
                return Err(err(format!("joint `{}` joins a flexible or carried link, which the loader removes; a motor drives a joint between rigid links", m.joint)));
            } else {
                return Err(err(format!("no <joint name=\"{}\"> or <rodchain:loop_joint name=\"{}\"> in the robot", m.joint, m.joint)));
            };
            match mobility(&joint_type).dof() {
                Some(dof) => Ok((m.clone(), dof)),
                None => Err(err(format!("joint `{}` is `{}`; a motor needs a revolute, continuous or prismatic joint", m.joint, type_name(&joint_type)))),
            }
        })
        .collect()
}
