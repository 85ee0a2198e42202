//! [`insert`], the second phase of loading: a parsed robot put into a world, step by step.
//! The top of the `insert` layer: it runs `rigid`, `joints` and `rods` in order.

use rapier3d::prelude::PhysicsWorld;

use super::joints::{apply_motors, insert_loop_joints};
use super::options::UrdfLoadOptions;
use super::rigid::rigid_robot;
use super::rods::insert_rods;
use super::time_step::unresolved;
use crate::rapier::Rods;
use crate::urdf::description::UrdfDescription;
use crate::urdf::error::UrdfError;
use crate::urdf::scene::UrdfScene;

/// Inserts a parsed robot: 1. rapier3d-urdf builds the rigid links (impulse joints); 2.
/// every body is placed at its pose with all joints at zero, composed in f64 (a flexible
/// link's child at the parent's pose × the removed joints' origins) and given its type
/// (root fixed if asked, children of flexible links dynamic, carried links kinematic); 3.
/// loop joints, satisfied at load; 4. motors; 5. rods (their base frames at the flexible
/// links' parent joints); 6. the time step checked against the slowest mode of every body
/// that rods alone hold ([`UrdfError::TimeStep`], unless `check_time_step` is off). Rods use the world's gravity when they carry their weight, and
/// `model="auto"` is resolved here (see `docs/urdf-extension.md`).
///
/// Every check that can fail is made before the world is touched, except a rod's initial
/// solve when `tolerance` chooses n ([`UrdfError::Rod`]) and the time step
/// ([`UrdfError::TimeStep`]): then the bodies and joints stay.
pub fn insert(
    desc: UrdfDescription,
    world: &mut PhysicsWorld,
    rods: &mut Rods,
    options: &UrdfLoadOptions,
) -> Result<UrdfScene, UrdfError> {
    let UrdfDescription { file, plan, .. } = desc;
    for rod in &plan.rods {
        if rods.handle(&rod.name).is_some() {
            return Err(UrdfError::invalid(
                &file,
                &rod.site,
                Some("link"),
                format!("a rod named `{}` is already in the world's rods", rod.name),
            ));
        }
    }
    // 1. the rigid robot; 2. poses and body types (checked, then inserted)
    let mut scene = rigid_robot(&plan, &file, options)?.insert(world);
    scene.planar_axis = plan
        .planar_axis
        .map(|a| options.world_from_root.rotation * a);
    // 3. loop joints; 4. motors; 5. rods
    insert_loop_joints(world, &plan, &options.world_from_root, &mut scene);
    apply_motors(world, &plan, &mut scene);
    insert_rods(
        world,
        rods,
        &plan,
        &options.world_from_root,
        options.fixed_root,
        options.collision_shapes,
        &mut scene,
    )
    .map_err(|(rod, source)| UrdfError::Rod {
        file: file.clone(),
        rod,
        source,
    })?;
    // 6. a time step the rod-held bodies' slowest mode needs
    if options.check_time_step {
        if let Some(u) = unresolved(world, rods, &scene) {
            return Err(UrdfError::TimeStep {
                file,
                link: u.link,
                dt: f64::from(world.integration_parameters.dt),
                omega: u.omega,
                largest: u.largest,
            });
        }
    }
    Ok(scene)
}
