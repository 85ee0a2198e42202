//! Loading in two phases, as rapier3d-urdf does: [`parse`] reads and checks the file into
//! plain data ([`UrdfDescription`]); [`insert`] creates the bodies, joints, motors and
//! rods in a world and hands back every handle ([`UrdfScene`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use rapier3d::prelude::{PhysicsWorld, RigidBodyType};
use rapier3d_urdf::urdf_rs::{self, Robot};
use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};

use super::error::{UrdfError, XmlSite};
use super::extension::{read_extension, Extension};
use super::joint_type::{mobility, JointDof};
use super::joints::{apply_motors, insert_loop_joints};
use super::plan::{plan, Plan, TipPlan};
use super::rod_links::insert_rods;
use super::scene::UrdfScene;
use crate::rapier::convert::na_to_pose;
use crate::rapier::Rods;

/// How a robot is put into the world.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfLoadOptions {
    /// The pose of the robot's root link in the world (world_from_root). Default: identity.
    pub world_from_root: Isometry3<f64>,
    /// Whether the root link is a fixed body (else dynamic). Default: true.
    pub fixed_root: bool,
    /// Whether each `<collision>` becomes a collider (of density 0: masses come from
    /// `<inertial>`; colliders of adjacent links do not collide with each other). Default:
    /// true. `<visual>` never makes colliders.
    pub collision_shapes: bool,
    /// rapier3d-urdf's `squeeze_empty_fixed_links`: links with no `<inertial>`, `<visual>`
    /// or `<collision>` are merged into their neighbours. Default: true. Links the
    /// extension names must not be empty.
    pub squeeze_empty_fixed_links: bool,
    /// Where meshes are looked up. Default `None`: the file's directory for [`load`], the
    /// current directory for [`load_str`].
    pub mesh_dir: Option<PathBuf>,
}

impl Default for UrdfLoadOptions {
    fn default() -> Self {
        Self {
            world_from_root: Isometry3::identity(),
            fixed_root: true,
            collision_shapes: true,
            squeeze_empty_fixed_links: true,
            mesh_dir: None,
        }
    }
}

/// A URDF file read and checked, nothing inserted yet. Read-only: [`insert`] uses the plan
/// checked at [`parse`].
#[derive(Clone, Debug)]
pub struct UrdfDescription {
    file: String,
    robot: Robot,
    extension: Extension,
    plan: Plan,
}

impl UrdfDescription {
    /// Where the text came from, as used in messages.
    pub fn file(&self) -> &str {
        &self.file
    }
    /// The robot as urdf-rs reads it (flexible links included, rodchain elements dropped).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    /// The rodchain elements.
    pub fn extension(&self) -> &Extension {
        &self.extension
    }
}

/// Reads `text` (named `file` in messages): XML and namespaces with roxmltree (errors
/// carry line:column), the robot with urdf-rs, the rodchain elements, and checks them
/// against each other.
pub fn parse(text: &str, file: &str) -> Result<UrdfDescription, UrdfError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| UrdfError::Xml {
        file: file.to_string(),
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })?;
    let extension = read_extension(&doc, file)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Urdf {
        file: file.to_string(),
        message: e.to_string(),
    })?;
    let plan = plan(&robot, &extension, &doc, file)?;
    Ok(UrdfDescription {
        file: file.to_string(),
        robot,
        extension,
        plan,
    })
}

/// Reads, checks and inserts the URDF file at `path` (see [`insert`]).
pub fn load(
    path: &Path,
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    options: &UrdfLoadOptions,
) -> Result<UrdfScene, UrdfError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| UrdfError::Read {
        path: file.clone(),
        source,
    })?;
    let mut options = options.clone();
    if options.mesh_dir.is_none() {
        options.mesh_dir = path.parent().map(Path::to_path_buf);
    }
    insert(parse(&text, &file)?, world, rods, &options)
}

/// Reads, checks and inserts URDF text, named `file` in messages (see [`insert`]).
pub fn load_str(
    text: &str,
    file: &str,
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    options: &UrdfLoadOptions,
) -> Result<UrdfScene, UrdfError> {
    insert(parse(text, file)?, world, rods, options)
}

/// Inserts a parsed robot: 1. rapier3d-urdf builds the rigid links (impulse joints); 2.
/// every body is placed at its pose with all joints at zero, composed in f64 (a flexible
/// link's child at the parent's pose × the removed joints' origins) and given its type
/// (root fixed if asked, children of flexible links dynamic, carried links kinematic); 3.
/// loop joints, satisfied at load; 4. motors; 5. rods (their base frames at the flexible
/// links' parent joints). Rods use the world's gravity when they carry their weight, and
/// `model="auto"` is resolved here (see `docs/urdf-extension.md`).
///
/// Every check that can fail is made before the world is touched, except a rod's initial
/// solve when `tolerance` chooses n ([`UrdfError::Rod`]): then the bodies and joints stay.
pub fn insert(
    desc: UrdfDescription,
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    options: &UrdfLoadOptions,
) -> Result<UrdfScene, UrdfError> {
    let UrdfDescription { file, plan, .. } = desc;
    let invalid = |site: &XmlSite, attribute: Option<&str>, message: String| {
        UrdfError::invalid(&file, site, attribute, message)
    };
    for rod in &plan.rods {
        if rods.handle(&rod.name).is_some() {
            return Err(invalid(
                &rod.site,
                Some("link"),
                format!("a rod named `{}` is already in the world's rods", rod.name),
            ));
        }
    }
    // 1. the rigid robot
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
    let names: Vec<String> = urdf
        .links
        .iter()
        .map(|l| plan.rigid.links[l.urdf_link_index].name.clone())
        .collect();
    let index: HashMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let squeezed = |name: &str| {
        format!("link `{name}` has no <inertial>, <visual> or <collision>, so rapier3d-urdf merged it away (squeeze_empty_fixed_links); give it an <inertial>")
    };
    for rod in &plan.rods {
        let held = rod.tip.held().map(|(l, _)| l);
        let carried = match &rod.tip {
            TipPlan::Guide { carried, .. } => carried.as_deref(),
            _ => None,
        };
        if let Some(l) = [Some(rod.base_link.as_str()), held, carried]
            .into_iter()
            .flatten()
            .find(|l| !index.contains_key(l))
        {
            return Err(invalid(&rod.site, None, squeezed(l)));
        }
    }
    for l in &plan.loops {
        if let Some(link) = [&l.parent, &l.child]
            .into_iter()
            .find(|n| !index.contains_key(n.as_str()))
        {
            return Err(invalid(&l.site, None, squeezed(link)));
        }
    }
    // 2. poses and body types
    let world_from = |link: &str| plan.world_from(&options.world_from_root, link);
    for (link, name) in urdf.links.iter_mut().zip(&names) {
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
    let joint_names: Vec<Vec<String>> = urdf
        .joints
        .iter()
        .map(|j| {
            std::iter::once(j.urdf_joint_index)
                .chain(j.merged_urdf_joint_indices.iter().copied())
                .map(|i| plan.rigid.joints[i].name.clone())
                .collect()
        })
        .collect();
    for (m, _) in &plan.motors {
        let present = joint_names
            .iter()
            .flatten()
            .chain(plan.loops.iter().map(|l| &l.name));
        if !present.into_iter().any(|n| *n == m.joint) {
            let message = format!("joint `{}` was merged away by rapier3d-urdf (it leads to a link without <inertial>, <visual> or <collision>); give that link an <inertial>", m.joint);
            return Err(invalid(&m.site, Some("joint"), message));
        }
    }
    let joint_dofs: Vec<Option<JointDof>> = urdf
        .joints
        .iter()
        .map(|j| mobility(&plan.rigid.joints[j.source_urdf_joint_index()].joint_type).dof())
        .collect();
    let handles = urdf.insert_using_impulse_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.impulse_joints,
    );
    let mut scene = UrdfScene {
        links: names
            .iter()
            .cloned()
            .zip(handles.links.iter().map(|l| l.body))
            .collect(),
        planar_axis: plan
            .planar_axis
            .map(|a| options.world_from_root.rotation * a),
        ..UrdfScene::default()
    };
    for ((names, dof), handle) in joint_names.iter().zip(&joint_dofs).zip(&handles.joints) {
        for name in names {
            scene.joints.insert(name.clone(), handle.joint);
            if let Some(dof) = dof {
                scene.joint_dofs.insert(name.clone(), *dof);
            }
        }
    }
    // 3. loop joints; 4. motors; 5. rods
    insert_loop_joints(world, &plan, &options.world_from_root, &mut scene);
    apply_motors(world, &plan, &mut scene);
    insert_rods(
        world,
        rods,
        &plan,
        &options.world_from_root,
        options.fixed_root,
        &mut scene,
    )
    .map_err(|(rod, source)| UrdfError::Rod {
        file: file.clone(),
        rod,
        source,
    })?;
    Ok(scene)
}
