//! The components of a rod entity: its handle and a readable mirror of its last state.

use bevy_ecs::lifecycle::HookContext;
use bevy_ecs::prelude::{Component, Mut, World};
use bevy_ecs::world::DeferredWorld;
use nalgebra::{Isometry3, Point3};

use super::resources::{Physics, RodLinks};
use crate::math::Wrench;
use crate::rapier::{RodHandle, RodLink, StepError};

/// Marks an entity as a rod link: the handle of its link in [`crate::ecs::RodLinks`].
///
/// Immutable (a changed handle would point the entity at another rod): to re-point an
/// entity, insert a new component. Removing the component, or despawning the entity,
/// removes its link from [`crate::ecs::RodLinks`] and the world ([`Rods::remove`](crate::rapier::Rods::remove):
/// its springs and its wrench), at the next command flush.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[component(immutable, on_remove = remove_rod_link)]
pub struct RodLinkComponent {
    /// The link's handle in [`crate::ecs::RodLinks`].
    pub handle: RodHandle,
}

/// The `on_remove` hook of [`RodLinkComponent`]: queues the removal of its link.
fn remove_rod_link(mut world: DeferredWorld<'_>, context: HookContext) {
    let Some(handle) = world
        .get::<RodLinkComponent>(context.entity)
        .map(|c| c.handle)
    else {
        return;
    };
    world.commands().queue(move |world: &mut World| {
        if !world.contains_resource::<RodLinks>() {
            return;
        }
        world.resource_scope(|world, mut links: Mut<RodLinks>| {
            if let Some(mut physics) = world.get_resource_mut::<Physics>() {
                links.0.remove(&mut physics.0, handle);
            }
        });
    });
}

/// The readable part of a converged solution. Wrench convention: components in W, moment
/// about the end point named (see [`Wrench`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RodSummary {
    /// l (m): the effective length (base to guide) for a guide, else the rod length.
    pub effective_length: f64,
    /// The tip frame in W (world_from_tip).
    pub world_from_tip: Isometry3<f64>,
    /// The wrench the rod applies to its base body, moment about the base point.
    pub base_reaction: Wrench,
    /// The wrench the rod applies to its tip body (or to the free end's load), moment about
    /// the tip point.
    pub tip_reaction: Wrench,
    /// The centreline at the element boundaries in W, base first, tip last.
    pub shape: Vec<Point3<f64>>,
    /// Newton iterations of the solve.
    pub iterations: usize,
    /// Its final scaled residual (∞-norm).
    pub residual: f64,
}

impl RodSummary {
    /// The summary of a link's last converged solution, if it has one.
    pub fn of(link: &RodLink) -> Option<Self> {
        let s = link.solution()?;
        Some(Self {
            effective_length: s.state.length,
            world_from_tip: s.tip,
            base_reaction: link.base_reaction()?,
            tip_reaction: link.tip_reaction()?,
            shape: s.shape.clone(),
            iterations: s.report.iterations,
            residual: s.report.residual,
        })
    }
}

/// A rod link's state as of the last [`crate::ecs::sync_rod_states`]: a copy, for queries;
/// the link in [`crate::ecs::RodLinks`] is the source of truth.
#[derive(Component, Clone, Debug, Default)]
pub struct RodState {
    /// The last converged solution; `None` until a solve has converged.
    pub summary: Option<RodSummary>,
    /// The error of the last solve, if it failed (`summary` then keeps the last good one).
    pub last_error: Option<StepError>,
    /// Solves that failed in a row.
    pub failures: usize,
    /// Wall time of the last solve (s).
    pub solve_seconds: f64,
    /// [`crate::ecs::RodTicks::solves`] when this was copied (0: never synced).
    pub synced_at: u64,
}

impl RodState {
    /// The state of a link, stamped with the solve count `synced_at`.
    pub fn of(link: &RodLink, synced_at: u64) -> Self {
        Self {
            summary: RodSummary::of(link),
            last_error: link.last_error.clone(),
            failures: link.failures,
            solve_seconds: link.solve_seconds,
            synced_at,
        }
    }
}
