//! From the URDF robot and its rodchain elements to the checked plan of a whole file
//! ([`Plan`]): which links and joints go to rapier3d-urdf, which bodies become dynamic or
//! kinematic, each rod, loop joint and motor, and the planarity facts `model="auto"` needs.
//! Everything here is plain data; nothing touches a world. The top of the `plan` layer.

use std::collections::HashSet;

use nalgebra::{Isometry3, Vector3};
use rapier3d_urdf::urdf_rs::Robot;
use roxmltree::Document;

use super::flexible::{rod_plan, RodContext};
use super::joints::{check_loops, check_motors};
use super::planar::{freedoms, held_by_rods_only, planar_axis};
use super::rod::RodPlan;
use crate::urdf::error::UrdfError;
use crate::urdf::extension::{Extension, LoopJoint, Motor};
use crate::urdf::joint_type::JointDof;
use crate::urdf::robot::{tree, Tree};

/// The checked plan of a whole file.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    /// The rigid robot for rapier3d-urdf: without the flexible links, their joints and the
    /// carried links' parent joints.
    pub(crate) rigid: Robot,
    /// The full robot's tree (poses at zero joint coordinates, in the root frame).
    pub(crate) tree: Tree,
    pub(crate) rods: Vec<RodPlan>,
    pub(crate) loops: Vec<LoopJoint>,
    pub(crate) motors: Vec<(Motor, JointDof)>,
    /// Children of flexible links: roots of the rigid robot that must be dynamic.
    pub(crate) orphans: Vec<String>,
    /// Links carried at a guided rod's end: kinematic.
    pub(crate) carried: Vec<String>,
    /// The mechanism's plane normal (root frame) when it is planar.
    pub(crate) planar_axis: Option<Vector3<f64>>,
    /// Rigid links that no chain of joints (URDF or loop) ties to a root of the robot: they
    /// are held only by rods (a payload at a flexible link's end, and its own children).
    pub(crate) held_by_rods_only: HashSet<String>,
}

impl Plan {
    /// A link's frame in the world at load (all joints at zero).
    pub(crate) fn world_from(
        &self,
        world_from_root: &Isometry3<f64>,
        link: &str,
    ) -> Isometry3<f64> {
        world_from_root * self.tree.root_from_link[link]
    }
}

/// Checks the robot and its extension and plans the load.
pub(crate) fn plan(
    robot: &Robot,
    ext: &Extension,
    doc: &Document<'_>,
    file: &str,
) -> Result<Plan, UrdfError> {
    let tree = tree(robot, doc, file)?;
    let flexible: HashSet<&str> = ext.flexible.iter().map(|f| f.link.as_str()).collect();
    let cx = RodContext {
        robot,
        tree: &tree,
        flexible: &flexible,
        doc,
        file,
    };
    let mut rods = Vec::new();
    let mut orphans = Vec::new();
    let mut carried: Vec<String> = Vec::new();
    for f in &ext.flexible {
        let planned = rod_plan(f, &cx, &carried)?;
        orphans.extend(planned.orphan);
        carried.extend(planned.carried);
        rods.push(planned.rod);
    }
    for rod in &rods {
        let invalid = |message: String| UrdfError::invalid(file, &rod.site, None, message);
        if let Some(c) = rod.tip.carried().filter(|c| orphans.iter().any(|o| o == c)) {
            return Err(invalid(format!("link `{c}` is the child of a flexible link and carried by a rod's end; it can be only one")));
        }
        if let Some(l) = rod.end_links().find(|l| carried.iter().any(|c| c == l)) {
            return Err(invalid(format!(
                "link `{l}` is carried (kinematic) by a rod's end; it cannot also hold a rod"
            )));
        }
    }
    let mut rigid = robot.clone();
    rigid.links.retain(|l| !flexible.contains(l.name.as_str()));
    rigid.joints.retain(|j| {
        !flexible.contains(j.parent.link.as_str())
            && !flexible.contains(j.child.link.as_str())
            && !carried.contains(&j.child.link)
    });
    let loops = check_loops(ext, &rigid, &flexible, file)?;
    let motors = check_motors(ext, robot, &rigid, file)?;
    let planar_axis = planar_axis(&freedoms(&rigid, &loops, &tree));
    let held_by_rods_only = held_by_rods_only(&rigid, &loops, &tree.roots);
    Ok(Plan {
        held_by_rods_only,
        planar_axis,
        rigid,
        tree,
        rods,
        loops,
        motors,
        orphans,
        carried,
    })
}
