//! Both phases at once: [`load`] a file, or [`load_str`] a text, parsed and inserted. The
//! top layer of `urdf`.

use std::path::Path;

use rapier3d::prelude::PhysicsWorld;

use super::description::parse;
use super::error::UrdfError;
use super::insert::{insert, UrdfLoadOptions};
use super::scene::UrdfScene;
use crate::rapier::Rods;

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
