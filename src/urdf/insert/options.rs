//! How a robot is put into the world ([`UrdfLoadOptions`]). Part of the `insert` layer.

use std::path::PathBuf;

use nalgebra::Isometry3;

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
    /// Where meshes are looked up. Default `None`: the file's directory for
    /// [`load`](crate::urdf::load), the current directory for
    /// [`load_str`](crate::urdf::load_str).
    pub mesh_dir: Option<PathBuf>,
    /// Whether a world whose dt is too large for a body that rods alone hold is refused
    /// ([`UrdfError::TimeStep`](crate::urdf::UrdfError::TimeStep): its slowest mode on the
    /// rods must have ω·dt ≤ 2, or dt ≤ 1/60 s; `docs/coupling.md`, "Joint limits, sleep and large
    /// steps"). Default: true; false loads it anyway (to measure what such a step does).
    pub check_time_step: bool,
}

impl Default for UrdfLoadOptions {
    fn default() -> Self {
        Self {
            world_from_root: Isometry3::identity(),
            fixed_root: true,
            collision_shapes: true,
            squeeze_empty_fixed_links: true,
            mesh_dir: None,
            check_time_step: true,
        }
    }
}
