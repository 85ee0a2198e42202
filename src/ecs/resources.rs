//! The resources: the rapier world, the rods' solver side, and tick counters.

use bevy_ecs::prelude::Resource;
use rapier3d::prelude::PhysicsWorld;

use crate::rapier::{Rods, StepReport};

/// The rapier world the rods live in.
#[derive(Resource, Default)]
pub struct Physics(pub PhysicsWorld);

/// The solver side of every rod link in [`Physics`]: descriptions, warm starts and last
/// solutions. The one source of truth; [`crate::ecs::RodState`] components only mirror it.
///
/// Insert links with [`crate::ecs::spawn_rod_link`], which also spawns their entity; a link
/// inserted into the inner [`Rods`] directly is solved and applied, but has no entity.
#[derive(Resource, Clone, Debug, Default)]
pub struct RodLinks(pub Rods);

/// How often the rod systems ran, and what the last solve did.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct RodTicks {
    /// Times [`crate::ecs::solve_rods`] ran.
    pub solves: u64,
    /// Times [`crate::ecs::step_physics`] ran (world steps taken).
    pub steps: u64,
    /// The report of the last [`Rods::update`].
    pub last_report: StepReport,
}
