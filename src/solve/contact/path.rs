//! No tunnelling along the path \[contact.md §1a\]: a step of the iteration (or a restart)
//! may not carry the centreline through an obstacle.
//!
//! Between two configurations each control point of the centreline (the nodes and joint
//! centres, `eval::anchor_points`) is taken along the straight segment from where it was to
//! where it goes, and that segment's deepest point inside each obstacle found
//! (`contact::segment_depth`). A point passes *through* an obstacle when the segment goes
//! deeper than either end (by more than `contact::allowed_depth`) and either goes through
//! its core — deeper than a quarter of its length below the ends (a chord of a convex
//! surface dips by Δ²/8ρ, less than Δ/4 while Δ < 2ρ: a contact sliding by less than
//! about 115° of a drum per step is not mistaken for one) — or, both ends outside, ends
//! with the obstacle's normal turned by more than 90° (it has come out on the other side). φ is 1-Lipschitz, so
//! along the segment φ ≥ (φ_a + φ_b − |b − a|)/2: a point whose bound keeps it outside is
//! ruled out with the two end queries.

use super::eval::anchor_points;
use crate::contact::{allowed_depth, segment_depth, Environment};
use crate::rod::chain::Kinematics;

/// A control point carried through an obstacle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Crossing {
    /// The obstacle.
    pub(crate) obstacle: usize,
    /// How deep the segment goes inside it \[m\].
    pub(crate) depth: f64,
}

/// The first control point that the straight move from `before` to `after` carries through
/// an obstacle of `env` (in B), if any; without `turned_rule`, only through its core.
pub(crate) fn crossing(
    before: &Kinematics,
    after: &Kinematics,
    env: &Environment,
    length: f64,
    turned_rule: bool,
) -> Option<Crossing> {
    let (a, b) = (anchor_points(before), anchor_points(after));
    let r = env.radius;
    let allowed = allowed_depth(r, length);
    for (pa, pb) in a.iter().zip(&b) {
        let span = (pb - pa).norm();
        for (obstacle, ob) in env.obstacles.iter().enumerate() {
            let (qa, qb) = (ob.proximity(pa), ob.proximity(pb));
            let lipschitz = match ob {
                crate::contact::Obstacle::Plane { normal, .. } => normal.norm().max(1.0),
                _ => 1.0,
            };
            if 0.5 * (qa.distance + qb.distance - lipschitz * span) - r >= -allowed {
                continue;
            }
            let Some(deepest) = segment_depth(std::slice::from_ref(ob), pa, pb, r) else {
                continue;
            };
            let ends = (r - qa.distance).max(r - qb.distance).max(0.0);
            let below = deepest.depth - ends;
            if below <= allowed {
                continue;
            }
            let turned = qa.normal.dot(&qb.normal) < 0.0;
            if below > 0.25 * span || (turned_rule && turned && ends <= allowed) {
                return Some(Crossing {
                    obstacle,
                    depth: deepest.depth,
                });
            }
        }
    }
    None
}
