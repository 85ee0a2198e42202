//! The systems of one physics tick, in the order [`crate::ecs::RodSet`] chains them.

use bevy_ecs::prelude::{Query, Res, ResMut};

use super::components::{RodLinkComponent, RodState};
use super::resources::{Physics, RodLinks, RodTicks};

/// [`RodSet::Solve`](crate::ecs::RodSet::Solve): [`crate::rapier::Rods::update`] — reads the
/// bodies' poses, solves every rod (warm-started), replaces the touched bodies' user forces
/// with the rods' reactions and re-anchors the implicit springs. Does not step.
pub fn solve_rods(
    mut physics: ResMut<Physics>,
    mut links: ResMut<RodLinks>,
    mut ticks: ResMut<RodTicks>,
) {
    ticks.last_report = links.0.update(&mut physics.0);
    ticks.solves += 1;
}

/// [`RodSet::Sync`](crate::ecs::RodSet::Sync): copies every rod entity's link state into
/// its [`RodState`]. An entity whose handle has no link keeps its state, not stamped.
pub fn sync_rod_states(
    links: Res<RodLinks>,
    ticks: Res<RodTicks>,
    mut rods: Query<(&RodLinkComponent, &mut RodState)>,
) {
    for (rod, mut state) in &mut rods {
        if let Some(link) = links.0.get(rod.handle) {
            *state = RodState::of(link, ticks.solves);
        }
    }
}

/// [`RodSet::Step`](crate::ecs::RodSet::Step): one rapier step of [`Physics`].
pub fn step_physics(mut physics: ResMut<Physics>, mut ticks: ResMut<RodTicks>) {
    physics.0.step();
    ticks.steps += 1;
}
