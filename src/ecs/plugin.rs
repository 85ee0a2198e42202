//! Putting the rod systems into a schedule and rods into a world ("a plugin" without
//! bevy_app).

use bevy_ecs::prelude::{Entity, IntoScheduleConfigs, Mut, Name, Schedule, SystemSet, World};
use bevy_ecs::schedule::ScheduleLabel;
use rapier3d::prelude::PhysicsWorld;

use super::components::{RodLinkComponent, RodState};
use super::resources::{Physics, RodLinks, RodTicks};
use super::systems::{solve_rods, step_physics, sync_rod_states};
use crate::rapier::{LinkError, RodLinkDesc};

/// The phases of one physics tick, chained in this order by [`add_rod_systems`].
///
/// Reading poses, solving and applying the wrenches are one call
/// ([`crate::rapier::Rods::update`]), so they are one set: schedule systems that move
/// bodies or change rod descriptions `.before(RodSet::Solve)`, and systems that add user
/// forces to bodies a rod touches `.after(RodSet::Solve).before(RodSet::Step)` (the solve
/// replaces those bodies' user forces).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RodSet {
    /// Read poses, solve every rod, apply its end wrenches and springs ([`solve_rods`]).
    Solve,
    /// Mirror each rod's link into its [`RodState`] ([`sync_rod_states`]).
    Sync,
    /// Step the rapier world once ([`step_physics`]).
    Step,
}

/// A label for a schedule that runs one physics tick (any label will do).
#[derive(ScheduleLabel, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PhysicsTick;

/// Adds [`solve_rods`], [`sync_rod_states`] and [`step_physics`] to `schedule`, each in its
/// [`RodSet`], with the sets chained Solve → Sync → Step. The world running it needs the
/// resources of [`init_rod_resources`].
pub fn add_rod_systems(schedule: &mut Schedule) {
    schedule.configure_sets((RodSet::Solve, RodSet::Sync, RodSet::Step).chain());
    schedule.add_systems((
        solve_rods.in_set(RodSet::Solve),
        sync_rod_states.in_set(RodSet::Sync),
        step_physics.in_set(RodSet::Step),
    ));
}

/// Inserts the resources the rod systems use: [`Physics`] (holding `physics`), an empty
/// [`RodLinks`] and zeroed [`RodTicks`]. Replaces any that exist.
pub fn init_rod_resources(world: &mut World, physics: PhysicsWorld) {
    world.insert_resource(Physics(physics));
    world.insert_resource(RodLinks::default());
    world.insert_resource(RodTicks::default());
}

/// Inserts a rod link into [`RodLinks`] (see [`crate::rapier::Rods::insert`]) and spawns its
/// entity: [`RodLinkComponent`], [`Name`] (the link's name) and an unsynced [`RodState`].
///
/// # Panics
/// If the resources of [`init_rod_resources`] are missing.
pub fn spawn_rod_link(world: &mut World, desc: RodLinkDesc) -> Result<Entity, LinkError> {
    let name = Name::new(desc.name.clone());
    let handle = world.resource_scope(|world, mut links: Mut<RodLinks>| {
        let mut physics = world.resource_mut::<Physics>();
        links.0.insert(&mut physics.0, desc)
    })?;
    let entity = world.spawn((RodLinkComponent { handle }, name, RodState::default()));
    Ok(entity.id())
}
