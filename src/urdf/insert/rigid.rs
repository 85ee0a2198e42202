//! The rigid robot through rapier3d-urdf (steps 1 and 2 of [`insert`](crate::urdf::insert())):
//! the rigid links and URDF joints built as impulse joints, every body placed at its pose
//! with all joints at zero (composed in f64) and given its type, every link and motor the
//! extension names checked to have survived rapier3d-urdf's squeezing; then inserted. Part
//! of the `insert` layer.

use std::collections::HashMap;
use std::path::PathBuf;

use rapier3d::prelude::{PhysicsWorld, RigidBodyType};
use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};

use super::options::UrdfLoadOptions;
use crate::rapier::convert::na_to_pose;
use crate::urdf::error::UrdfError;
use crate::urdf::joint_type::{mobility, JointDof};
use crate::urdf::plan::Plan;
use crate::urdf::scene::UrdfScene;

/// The rigid robot as rapier3d-urdf builds it, checked and placed, not yet in a world.
pub(crate) struct RigidRobot {
    urdf: UrdfRobot,
    /// The URDF name of each of `urdf.links`.
    link_names: Vec<String>,
    /// For each of `urdf.joints`: the URDF joints it stands for (its own and those
    /// rapier3d-urdf merged into it) and its coordinate.
    joints: Vec<(Vec<String>, Option<JointDof>)>,
}

/// Builds the rigid robot of `plan` and places its bodies; an error if a link or joint the
/// extension names was merged away. Touches no world.
pub(crate) fn rigid_robot(
    plan: &Plan,
    file: &str,
    options: &UrdfLoadOptions,
) -> Result<RigidRobot, UrdfError> {
    let loader_options = UrdfLoaderOptions {
        create_colliders_from_collision_shapes: options.collision_shapes,
        make_roots_fixed: options.fixed_root,
        squeeze_empty_fixed_links: options.squeeze_empty_fixed_links,
        ..UrdfLoaderOptions::default()
    };
    let mesh_dir = options
        .mesh_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from("."));
    let mut urdf = UrdfRobot::from_robot(&plan.rigid, loader_options, &mesh_dir);
    let link_names: Vec<String> = urdf
        .links
        .iter()
        .map(|l| plan.rigid.links[l.urdf_link_index].name.clone())
        .collect();
    let index: HashMap<&str, usize> = link_names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let squeezed = |name: &str| {
        format!("link `{name}` has no <inertial>, <visual> or <collision>, so rapier3d-urdf merged it away (squeeze_empty_fixed_links); give it an <inertial>")
    };
    for rod in &plan.rods {
        if let Some(l) = rod
            .end_links()
            .chain(rod.tip.carried())
            .find(|l| !index.contains_key(l))
        {
            return Err(UrdfError::invalid(file, &rod.site, None, squeezed(l)));
        }
    }
    for l in &plan.loops {
        if let Some(link) = [&l.parent, &l.child]
            .into_iter()
            .find(|n| !index.contains_key(n.as_str()))
        {
            return Err(UrdfError::invalid(file, &l.site, None, squeezed(link)));
        }
    }
    // poses and body types
    let world_from = |link: &str| plan.world_from(&options.world_from_root, link);
    for (link, name) in urdf.links.iter_mut().zip(&link_names) {
        link.body.set_position(na_to_pose(&world_from(name)), false);
        let body_type = if plan.carried.contains(name) {
            Some(RigidBodyType::KinematicPositionBased)
        } else if plan.orphans.contains(name) {
            Some(RigidBodyType::Dynamic)
        } else if plan.tree.roots.contains(name) {
            Some(if options.fixed_root {
                RigidBodyType::Fixed
            } else {
                RigidBodyType::Dynamic
            })
        } else {
            None
        };
        if let Some(t) = body_type {
            link.body.set_body_type(t, false);
        }
    }
    let joints: Vec<(Vec<String>, Option<JointDof>)> = urdf
        .joints
        .iter()
        .map(|j| {
            let names = std::iter::once(j.urdf_joint_index)
                .chain(j.merged_urdf_joint_indices.iter().copied())
                .map(|i| plan.rigid.joints[i].name.clone())
                .collect();
            let source = &plan.rigid.joints[j.source_urdf_joint_index()];
            (names, mobility(&source.joint_type).dof())
        })
        .collect();
    for (m, _) in &plan.motors {
        let present = joints
            .iter()
            .flat_map(|(names, _)| names)
            .chain(plan.loops.iter().map(|l| &l.name));
        if !present.into_iter().any(|n| *n == m.joint) {
            let message = format!("joint `{}` was merged away by rapier3d-urdf (it leads to a link without <inertial>, <visual> or <collision>); give that link an <inertial>", m.joint);
            return Err(UrdfError::invalid(file, &m.site, Some("joint"), message));
        }
    }
    Ok(RigidRobot {
        urdf,
        link_names,
        joints,
    })
}

impl RigidRobot {
    /// Inserts the bodies and impulse joints into `world`: a scene with every link, every
    /// URDF joint (under each name it stands for) and their coordinates.
    pub(crate) fn insert(self, world: &mut PhysicsWorld) -> UrdfScene {
        let handles = self.urdf.insert_using_impulse_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.impulse_joints,
        );
        let mut scene = UrdfScene {
            links: self
                .link_names
                .into_iter()
                .zip(handles.links.iter().map(|l| l.body))
                .collect(),
            ..UrdfScene::default()
        };
        for ((names, dof), handle) in self.joints.iter().zip(&handles.joints) {
            for name in names {
                scene.joints.insert(name.clone(), handle.joint);
                if let Some(dof) = dof {
                    scene.joint_dofs.insert(name.clone(), *dof);
                }
            }
        }
        scene
    }
}
