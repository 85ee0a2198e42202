//! The URDF robot as a tree in f64: every link's pose with every joint at zero, each
//! link's parent joint, the roots; checked to be a tree. The `robot` layer of `urdf`,
//! above `xml` and `extension`, below `plan`.
//!
//! A joint's origin is the child link's frame in the parent link's frame (at zero joint
//! coordinate): root_from_child = root_from_parent · parent_from_child (see `frames` for
//! the `rpy` convention).

use std::collections::HashMap;

use nalgebra::Isometry3;
use rapier3d_urdf::urdf_rs::Robot;
use roxmltree::Document;

use super::error::UrdfError;
use super::frames::origin_pose;
use super::xml::urdf_site;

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

impl Tree {
    /// Link `b`'s frame in link `a`'s frame, every joint at zero: a_from_b =
    /// root_from_a⁻¹ · root_from_b.
    pub(crate) fn link_from_link(&self, a: &str, b: &str) -> Isometry3<f64> {
        self.root_from_link[a].inverse() * self.root_from_link[b]
    }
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
