//! Rod links in a bevy_ecs world (feature `ecs`), headless: no bevy_app needed.
//!
//! The rapier world is the resource [`Physics`]; the solver side of every rod (descriptions,
//! warm starts, last solutions) is one [`crate::rapier::Rods`] in the resource [`RodLinks`],
//! the single source of truth. Each rod is also an entity carrying a [`RodLinkComponent`]
//! (its handle, immutable), a [`Name`](bevy_ecs::name::Name) and a [`RodState`] that
//! [`sync_rod_states`] refreshes every tick from the last solution, for queries.
//!
//! One tick is three chained [`RodSet`]s: [`RodSet::Solve`] ([`solve_rods`]: read poses,
//! solve, apply the end wrenches and implicit springs: [`crate::rapier::Rods::update`]),
//! [`RodSet::Sync`] ([`sync_rod_states`]) and [`RodSet::Step`] ([`step_physics`]).
//!
//! ```
//! use bevy_ecs::prelude::*;
//! use rapier3d::prelude::PhysicsWorld;
//! use rodchain::ecs::{add_rod_systems, init_rod_resources, PhysicsTick, RodTicks};
//!
//! let mut world = World::new();
//! init_rod_resources(&mut world, PhysicsWorld::default());
//! let mut schedule = Schedule::new(PhysicsTick);
//! add_rod_systems(&mut schedule);
//! schedule.run(&mut world);
//! let ticks = world.resource::<RodTicks>();
//! assert_eq!((ticks.solves, ticks.steps), (1, 1), "one tick solves once and steps once");
//! ```

mod components;
mod plugin;
mod resources;
mod systems;

pub use components::{RodLinkComponent, RodState, RodSummary};
pub use plugin::{add_rod_systems, init_rod_resources, spawn_rod_link, PhysicsTick, RodSet};
pub use resources::{Physics, RodLinks, RodTicks};
pub use systems::{solve_rods, step_physics, sync_rod_states};
