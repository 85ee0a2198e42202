//! Never inside \[contact.md §1a\]: a start the rod cannot leave is refused, naming the
//! obstacle, and an answer that leaves the rod inside an obstacle is no answer.
//!
//! - The base (fixed by the problem) more than [`allowed_depth`] inside an obstacle: refused.
//! - The cold start (the straight rod, q = 0) more than that inside one, anywhere along it
//!   (its segment's deepest point, [`segment_depth`]): refused. The contact rows see only
//!   candidates near the surface; from inside, a candidate's complementarity row can be
//!   satisfied with the rod left through the obstacle.
//! - A converged state whose centreline curve (each element's Bézier, as the candidates see
//!   it, between the nodes too) is more than that inside an obstacle: reported failed with
//!   where and how deep.

use nalgebra::{DVector, Vector3};

use super::super::error::SolveError;
use super::super::system::System;
use super::pairs::{clear, controls, curve};
use crate::contact::{allowed_depth, curve_depth, segment_depth, Environment};
use crate::rod::chain::Kinematics;

/// Refuses a problem whose base, or (`cold`) whose straight cold start, is inside an
/// obstacle of `env` (in B) by more than [`allowed_depth`].
pub(crate) fn refuse_start(
    system: &System,
    env: &Environment,
    cold: bool,
) -> Result<(), SolveError> {
    let (r, length) = (env.radius, system.rod.length);
    let allowed = allowed_depth(r, length);
    let base = Vector3::zeros();
    for (o, ob) in env.obstacles.iter().enumerate() {
        let depth = r - ob.proximity(&base).distance;
        if depth > allowed {
            return Err(SolveError::Invalid {
                field: "obstacles",
                message: format!(
                    "obstacle {o} ({}) holds the rod's base inside it, {depth:.3e} m deep (counting the rod radius r = {r} m; up to 1 % of r, {allowed:.1e} m, is accepted): the base could never leave it; move the obstacle or the base",
                    ob.kind()
                ),
            });
        }
    }
    if !cold {
        return Ok(());
    }
    let kin = system
        .chain(length)
        .forward(&DVector::zeros(system.chain(length).num_coordinates()));
    let (Some(first), Some(last)) = (kin.shape.first(), kin.shape.last()) else {
        return Ok(());
    };
    if let Some(d) = segment_depth(&env.obstacles, first, last, r) {
        if d.depth > allowed {
            return Err(SolveError::Invalid {
                field: "obstacles",
                message: format!(
                    "obstacle {} ({}) holds the straight rod, where the solve starts, inside it: {:.3e} m deep at s = {:.4} m (counting the rod radius r = {r} m; up to {allowed:.1e} m is accepted). From inside, the rod would be carried through it; move the obstacle off the straight rod, or solve warm from a state outside it",
                    d.obstacle,
                    env.obstacles[d.obstacle].kind(),
                    d.depth,
                    d.at * length
                ),
            });
        }
    }
    Ok(())
}

/// Why a converged state `kin` (in B, with `env` in B) is no answer: its centreline curve
/// more than [`allowed_depth`] inside an obstacle, where and how deep (`None`: outside).
pub(crate) fn left_inside(kin: &Kinematics, env: &Environment, length: f64) -> Option<String> {
    let r = env.radius;
    let allowed = allowed_depth(r, length);
    let n = kin.shape.len().saturating_sub(1);
    let delta = length / n.max(1) as f64;
    let mut worst: Option<(usize, f64, f64)> = None;
    for e in 0..n {
        let c = controls(kin, e);
        for (o, ob) in env.obstacles.iter().enumerate() {
            if clear(ob, &c, r) {
                continue;
            }
            let (u, depth) = curve_depth(ob, |u| curve(&c, u).0, r);
            if depth > allowed && worst.is_none_or(|w| depth > w.1) {
                worst = Some((o, depth, delta * (e as f64 + u)));
            }
        }
    }
    worst.map(|(o, depth, s)| {
        format!(
            "the converged rod is inside obstacle {o} ({}) by {depth:.3e} m at s = {s:.4} m, more than the {allowed:.1e} m (1 % of the rod radius r = {r} m) accepted: not an equilibrium outside the obstacles",
            env.obstacles[o].kind()
        )
    })
}
