//! The components of a rod entity: its handle and a readable mirror of its last state.

use bevy_ecs::prelude::Component;
use nalgebra::{Isometry3, Point3};

use crate::math::Wrench;
use crate::rapier::{RodHandle, RodLink};
use crate::solve::SolveError;

/// Marks an entity as a rod link: the handle of its link in [`crate::ecs::RodLinks`].
///
/// Immutable (a changed handle would point the entity at another rod): to re-point an
/// entity, insert a new component.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[component(immutable)]
pub struct RodLinkComponent {
    /// The link's handle in [`crate::ecs::RodLinks`].
    pub handle: RodHandle,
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
        let s = link.solution.as_ref()?;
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
    pub last_error: Option<SolveError>,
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
