//! From the URDF robot and its rodchain elements to a checked plan: which links and joints
//! go to rapier3d-urdf, which bodies become dynamic or kinematic, and each rod's frames.
//! Everything here is plain data; nothing touches a world.

use std::collections::HashSet;

use nalgebra::{Isometry3, Vector3};
use rapier3d_urdf::urdf_rs::Robot;
use roxmltree::Document;

use super::error::{UrdfError, XmlSite};
use super::extension::{Extension, LoopJoint, Motor};
use super::joint_type::{loop_joint_type, mobility, JointDof};
use super::plan_joints::{check_loops, check_motors};
use super::plan_rod::{rod_plan, RodContext};
use super::tree::{freedom, planar_axis, tree, Freedom, Tree};
use crate::math::Wrench;
use crate::rapier::{Coupling, RodResolution};
use crate::rod::{ElementModel, Rod};
use crate::solve::LoadFrame;

/// The tip of a planned rod (links by name; frames in the tip link's frame).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum TipPlan {
    Free {
        load: Wrench,
        frame: LoadFrame,
    },
    Clamp {
        link: String,
        link_from_frame: Isometry3<f64>,
    },
    Pin {
        link: String,
        link_from_frame: Isometry3<f64>,
    },
    Guide {
        link: String,
        link_from_frame: Isometry3<f64>,
        total_length: f64,
        carried: Option<String>,
    },
}

impl TipPlan {
    /// The tip link and the tip (or guide) frame on it.
    pub(crate) fn held(&self) -> Option<(&str, &Isometry3<f64>)> {
        match self {
            TipPlan::Free { .. } => None,
            TipPlan::Clamp {
                link,
                link_from_frame,
            }
            | TipPlan::Pin {
                link,
                link_from_frame,
            }
            | TipPlan::Guide {
                link,
                link_from_frame,
                ..
            } => Some((link, link_from_frame)),
        }
    }
}

/// One rod, checked.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RodPlan {
    pub(crate) name: String,
    pub(crate) site: XmlSite,
    pub(crate) rod: Rod,
    pub(crate) model: Option<ElementModel>,
    pub(crate) resolution: RodResolution,
    pub(crate) weight: bool,
    pub(crate) coupling: Coupling,
    pub(crate) base_link: String,
    /// The rod's base frame in the base link (the flexible link's parent joint origin).
    pub(crate) link_from_base: Isometry3<f64>,
    pub(crate) tip: TipPlan,
}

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
    let invalid = |site: &XmlSite, message: String| UrdfError::invalid(file, site, None, message);
    for rod in &rods {
        let carries = |l: &str| carried.iter().any(|c| c == l);
        if let TipPlan::Guide {
            carried: Some(c), ..
        } = &rod.tip
        {
            if orphans.contains(c) {
                return Err(invalid(&rod.site, format!("link `{c}` is the child of a flexible link and carried by a rod's end; it can be only one")));
            }
        }
        let uses = std::iter::once(rod.base_link.as_str()).chain(rod.tip.held().map(|(l, _)| l));
        if let Some(l) = uses.into_iter().find(|l| carries(l)) {
            return Err(invalid(
                &rod.site,
                format!(
                    "link `{l}` is carried (kinematic) by a rod's end; it cannot also hold a rod"
                ),
            ));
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
    let mut freedoms: Vec<Freedom> = rigid
        .joints
        .iter()
        .map(|j| freedom(j, &tree.root_from_link[&j.child.link]))
        .collect();
    for l in &loops {
        let axis =
            tree.root_from_link[&l.parent].rotation * (l.parent_from_joint.rotation * l.axis);
        freedoms.push(Freedom::of(mobility(&loop_joint_type(l.kind)), axis));
    }
    let held_by_rods_only = held_by_rods_only(&rigid, &loops, &tree.roots);
    Ok(Plan {
        held_by_rods_only,
        planar_axis: planar_axis(&freedoms),
        rigid,
        tree,
        rods,
        loops,
        motors,
        orphans,
        carried,
    })
}

/// The links of `rigid` that are not connected, through its joints and the loop joints, to a
/// root of the full robot (`roots`).
fn held_by_rods_only(rigid: &Robot, loops: &[LoopJoint], roots: &[String]) -> HashSet<String> {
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
