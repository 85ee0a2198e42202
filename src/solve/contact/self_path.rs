//! The rod never through itself \[contact.md "Self-contact"\]: a step (or a restart) that
//! carries one element's centreline through another's capsule is refused, and an answer
//! with two stretches of the rod inside each other is no answer.
//!
//! A step moves every node along the straight segment from where it was to where it goes.
//! For each pair of elements a, b (b ≥ a + the separation, `self_pairs::separation`) whose
//! boxes swept by the move and grown by r meet, the chords' closest points are followed
//! along the move at K = max(8, ⌈2 Δ/r⌉) fractions (Δ the largest node move, K ≤ 64): the
//! step passes one through the other when the separation along the normal changes sign,
//! n(0)·n(1) < 0, with the distance somewhere on the way below 2r by more than
//! `contact::allowed_depth` (a contact sliding round the end of a chord at d ≥ 2r turns
//! its normal without coming closer).

use nalgebra::Vector3;

use super::self_pairs::{candidates, closest, overlapping, separation};
use crate::contact::{allowed_depth, Environment};
use crate::rod::chain::Kinematics;

/// Two elements the step carries through each other, and how close their centrelines came.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SelfCrossing {
    /// The elements (a < b).
    pub(crate) elements: (usize, usize),
    /// The least distance of their chords on the way \[m\].
    pub(crate) distance: f64,
}

/// y = x_a − x_b at the closest points of chords a and b of `nodes`.
fn separation_of(nodes: &[Vector3<f64>], a: usize, b: usize) -> Vector3<f64> {
    let (s, t) = closest(&nodes[a], &nodes[a + 1], &nodes[b], &nodes[b + 1]);
    nodes[a] * (1.0 - s) + nodes[a + 1] * s - nodes[b] * (1.0 - t) - nodes[b + 1] * t
}

/// The largest element length of `nodes`.
fn longest(nodes: &[Vector3<f64>]) -> f64 {
    nodes
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, f64::max)
}

/// The first pair of elements the straight move from `before` to `after` carries through
/// each other (tubes of `radius`, rod `length`), if any.
pub(crate) fn self_crossing(
    before: &Kinematics,
    after: &Kinematics,
    radius: f64,
    length: f64,
) -> Option<SelfCrossing> {
    let (p, q) = (&before.shape, &after.shape);
    let n = p.len().checked_sub(1)?;
    if q.len() != p.len() {
        return None;
    }
    let least = separation(radius, longest(p).max(longest(q)));
    let allowed = allowed_depth(radius, length);
    let grow = Vector3::repeat(radius);
    let boxes: Vec<_> = (0..n)
        .map(|e| {
            let lo = p[e].inf(&p[e + 1]).inf(&q[e]).inf(&q[e + 1]);
            let hi = p[e].sup(&p[e + 1]).sup(&q[e]).sup(&q[e + 1]);
            (lo - grow, hi + grow)
        })
        .collect();
    let moved = p
        .iter()
        .zip(q)
        .map(|(a, b)| (b - a).norm())
        .fold(0.0, f64::max);
    let k = if radius > 0.0 {
        ((2.0 * moved / radius).ceil() as usize).clamp(8, 64)
    } else {
        8
    };
    let mut at = [Vector3::zeros(); 4];
    for (a, b) in overlapping(&boxes, least) {
        let (y0, y1) = (separation_of(p, a, b), separation_of(q, a, b));
        if y0.dot(&y1) >= 0.0 {
            continue;
        }
        let mut least_distance = y0.norm().min(y1.norm());
        for i in 1..k {
            let f = i as f64 / k as f64;
            for (slot, node) in [a, a + 1, b, b + 1].into_iter().enumerate() {
                at[slot] = p[node] * (1.0 - f) + q[node] * f;
            }
            let (s, t) = closest(&at[0], &at[1], &at[2], &at[3]);
            let y = at[0] * (1.0 - s) + at[1] * s - at[2] * (1.0 - t) - at[3] * t;
            least_distance = least_distance.min(y.norm());
        }
        if least_distance < 2.0 * radius - allowed {
            return Some(SelfCrossing {
                elements: (a, b),
                distance: least_distance,
            });
        }
    }
    None
}

/// The deepest overlap of two stretches of the rod in `kin` (tubes of `radius`) beyond
/// `contact::allowed_depth`: (a, b, 2r − d), if any.
pub(crate) fn self_overlap(
    kin: &Kinematics,
    radius: f64,
    length: f64,
) -> Option<(usize, usize, f64)> {
    let p = &kin.shape;
    let least = separation(radius, longest(p));
    let allowed = allowed_depth(radius, length);
    candidates(p, radius, least)
        .into_iter()
        .map(|(a, b)| (a, b, 2.0 * radius - separation_of(p, a, b).norm()))
        .filter(|c| c.2 > allowed)
        .max_by(|x, y| x.2.total_cmp(&y.2))
}

/// With self-contact, why the converged rod `kin` is no answer: two stretches of it inside
/// each other by more than `contact::allowed_depth` (`None`: apart).
pub(crate) fn left_through(kin: &Kinematics, env: &Environment, length: f64) -> Option<String> {
    if !env.self_contact {
        return None;
    }
    let (a, b, depth) = self_overlap(kin, env.radius, length)?;
    Some(format!(
        "the converged rod passes through itself: elements {a} and {b} overlap by {depth:.3e} m, more than the {:.1e} m (1 % of the rod radius r = {} m) accepted",
        allowed_depth(env.radius, length),
        env.radius
    ))
}

/// What a failure's message says the rod was solved with: obstacles, itself, or both.
pub(crate) fn with_what(env: &Environment) -> &'static str {
    match (env.obstacles.is_empty(), env.self_contact) {
        (true, true) => "with self-contact",
        (false, true) => "with obstacles and self-contact",
        _ => "with obstacles",
    }
}
