//! The rod against itself \[contact.md "Self-contact"\]: the capsules of radius r about the
//! chords p_e p_{e+1} of non-adjacent elements kept at least 2r apart.
//!
//! | symbol | identifier |
//! |---|---|
//! | (s*, t*) = argmin |x_a(s) − x_b(t)|, x_a(s) = (1−s) p_a + s p_{a+1} | [`closest`] |
//! | g = d − 2r, d = |y|, y = x_a − x_b, n = y/d | [`Pair::gap`], [`Pair::proximity`] |
//! | H = (I − nnᵀ)/d; w_σ = (H y_σ)ᵀ J_y + nᵀ J_σ, F_σσ = y_σᵀ H y_σ per free parameter | [`Pair::proximity`]`.hessian`, [`Pair::sliding`], `Pair::second_slide` |
//! | b − a ≥ k = max(2, 1 + ⌈πr/δ⌉), the separation rule | [`separation`] |
//! | the grid broad phase, O(n) for a bounded density | [`candidates`] |
//!
//! **One pair, two elements.** A pair's point is the relative position y = x_a − x_b with
//! the material points p_a, p_{a+1} (weights 1 − s, s) and p_b, p_{b+1} (weights −(1 − t),
//! −t), so that its rows J_y = ∂y/∂θ are those of an obstacle pair (`pairs::pair_rows`), the
//! force λn acts on a at x_a and −λn on b at x_b (`pairs::point_forces`: equal and opposite,
//! and on one line, so their sum and moment vanish), and the gap's gradient is
//! ∂g/∂θ = nᵀ J_y (the closest points are stationary: the envelope theorem). Its curvature
//! is that of the distance d(θ) = min_{s,t} |y(θ, s, t)|: with φ = |y|, H = ∇²_y φ =
//! (I − nnᵀ)/d at fixed (s, t), and each closest point free inside its chord sliding as θ
//! moves, ∇²d = φ_θθ − φ_θσ Φ⁻¹ φ_σθ (the implicit function theorem on φ_σ = 0), where
//! φ_θσ = w_σ = (H y_σ)ᵀ J_y + nᵀ ∂J_y/∂σ and Φ = φ_σσ = [y_σᵀ H y_σ'] (y_σσ' = 0: y is
//! bilinear in s and t), y_s = p_{a+1} − p_a, y_t = p_b − p_{b+1}: the obstacle curve's
//! sliding row (`pairs::pair_rows`) once per eigenvector of Φ.
//!
//! **The separation rule.** Two points of a centreline whose curvature never exceeds 1/R are,
//! at arc length s ≤ πR apart, at least the circle's chord 2R sin(s/2R) apart (Schur's
//! comparison theorem; the chord grows with R at fixed s). A tube of radius r cannot bend
//! sharper than R = r without folding into itself, so points less than πr apart along the
//! arc may be within 2r of each other merely as neighbours (a bent rod's sections overlap
//! on the inside of the bend), and points πr or more apart are within 2r only if the rod
//! comes back to itself. The nearest points of elements a and b are (b − a − 1)δ apart
//! along the arc, so pairs with b − a − 1 < πr/δ are never candidates, and adjacent
//! elements (they share a node) never.
//!
//! **Slots.** Each element a has [`PER_ELEMENT`] slots of force: its nearest partner b > a,
//! then its nearest partner at least the separation away from that one (a rod crossing two
//! stretches of itself, as in a plectoneme's end loop). The nearest keeps the first slot
//! however far the second comes and goes (ordering them by b moved the one contact between
//! slots as a far second partner appeared, and the Newton iteration stalled). A partner
//! that changes between iterations (the contact sliding along b) changes the pair, not the
//! force, as a contact sliding past a node does with an obstacle.

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use nalgebra::{Isometry3, Point3};

use super::eval::ContactState;
use super::pairs::{Pair, Spot, Weighted};
use super::{ContactForce, SelfPartner, SELF_CONTACT};
use crate::contact::{Environment, Proximity};
use crate::rod::chain::Kinematics;
use crate::solve::report::State;

/// Force slots per element: its two nearest partners along the rod (see the module's notes).
pub(crate) const PER_ELEMENT: usize = 2;

/// The obstacle index of a self pair (it has none).
pub(crate) const NO_OBSTACLE: usize = usize::MAX;

/// The self-contact slots of a rod of `segments` elements in `env`, after its 2nm obstacle
/// slots.
pub(crate) fn self_slots(segments: usize, env: &Environment) -> usize {
    if env.self_contact {
        PER_ELEMENT * segments
    } else {
        0
    }
}

/// k, the least b − a of a candidate pair (a < b): max(2, 1 + ⌈πr/δ⌉) (the module's
/// separation rule; δ the element length).
pub(crate) fn separation(radius: f64, delta: f64) -> usize {
    let arc = (std::f64::consts::PI * radius / delta).ceil();
    let arc = if arc.is_finite() && arc > 0.0 {
        arc.min(1e9) as usize
    } else {
        0
    };
    (1 + arc).max(2)
}

/// (s*, t*) ∈ \[0, 1\]², the closest points of the segments a₀a₁ and b₀b₁ (Ericson, *Real-Time
/// Collision Detection*, 2005, §5.1.9): the unconstrained minimum of
/// |a₀ + s u − b₀ − t v|² clamped to the square edge by edge, each parameter re-projected
/// after the other is clamped. Degenerate segments (zero length) are points.
pub(crate) fn closest(
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    b0: &Vector3<f64>,
    b1: &Vector3<f64>,
) -> (f64, f64) {
    let (u, v, w) = (a1 - a0, b1 - b0, a0 - b0);
    let (aa, ee, ff) = (u.dot(&u), v.dot(&v), v.dot(&w));
    let tiny = 1e-300;
    if aa <= tiny && ee <= tiny {
        return (0.0, 0.0);
    }
    if aa <= tiny {
        return (0.0, (ff / ee).clamp(0.0, 1.0));
    }
    let c = u.dot(&w);
    if ee <= tiny {
        return ((-c / aa).clamp(0.0, 1.0), 0.0);
    }
    let b = u.dot(&v);
    let denom = aa * ee - b * b;
    // parallel chords (denominator ≤ rounding): any s, take s = 0
    let mut s = if denom > 1e-14 * aa * ee {
        ((b * ff - c * ee) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + ff) / ee;
    if t < 0.0 {
        t = 0.0;
        s = (-c / aa).clamp(0.0, 1.0);
    } else if t > 1.0 {
        t = 1.0;
        s = ((b - c) / aa).clamp(0.0, 1.0);
    }
    (s, t)
}

/// The element pairs (a, b), b ≥ a + `least`, whose chords' bounding boxes grown by `reach`
/// overlap: a uniform grid of cells no smaller than a grown box (each box meets at most two
/// cells per axis), each pair tested in the one cell that holds the low corner of the two
/// boxes' intersection (so once). O(n) for a bounded number of elements per cell.
pub(crate) fn candidates(nodes: &[Vector3<f64>], reach: f64, least: usize) -> Vec<(usize, usize)> {
    let n = nodes.len().saturating_sub(1);
    let boxes: Vec<(Vector3<f64>, Vector3<f64>)> = (0..n)
        .map(|e| {
            let (p, q) = (nodes[e], nodes[e + 1]);
            let grow = Vector3::repeat(reach);
            (p.inf(&q) - grow, p.sup(&q) + grow)
        })
        .collect();
    overlapping(&boxes, least)
}

/// The pairs (a, b), b ≥ a + `least`, of `boxes` (low, high corners) that overlap, by the
/// grid of [`candidates`].
pub(crate) fn overlapping(
    boxes: &[(Vector3<f64>, Vector3<f64>)],
    least: usize,
) -> Vec<(usize, usize)> {
    let n = boxes.len();
    let cell = boxes
        .iter()
        .map(|(lo, hi)| (hi - lo).max())
        .fold(0.0, f64::max);
    let mut out = Vec::new();
    if n < least + 1 || !(cell.is_finite() && cell > 0.0) {
        return out;
    }
    let key = |x: &Vector3<f64>| {
        let k = |c: f64| (c / cell).floor() as i64;
        (k(x.x), k(x.y), k(x.z))
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (e, (lo, hi)) in boxes.iter().enumerate() {
        let (a, b) = (key(lo), key(hi));
        for i in a.0..=b.0 {
            for j in a.1..=b.1 {
                for k in a.2..=b.2 {
                    grid.entry((i, j, k)).or_default().push(e);
                }
            }
        }
    }
    for (here, list) in &grid {
        for (i, &a) in list.iter().enumerate() {
            for &b in &list[i + 1..] {
                let (a, b) = (a.min(b), a.max(b));
                if b < a + least {
                    continue;
                }
                let ((la, ha), (lb, hb)) = (boxes[a], boxes[b]);
                let (lo, hi) = (la.sup(&lb), ha.inf(&hb));
                if (0..3).any(|c| lo[c] > hi[c]) || key(&lo) != *here {
                    continue;
                }
                out.push((a, b));
            }
        }
    }
    out.sort_unstable();
    out
}

/// The self pair of elements a < b at their chords' closest points, in slot `slot`.
pub(crate) fn pair_of(kin: &Kinematics, a: usize, b: usize, radius: f64, slot: usize) -> Pair {
    let p = &kin.shape;
    let (s, t) = closest(&p[a], &p[a + 1], &p[b], &p[b + 1]);
    let xa = p[a] * (1.0 - s) + p[a + 1] * s;
    let xb = p[b] * (1.0 - t) + p[b + 1] * t;
    let y = xa - xb;
    let d = y.norm();
    let (ua, ub) = (p[a + 1] - p[a], p[b + 1] - p[b]);
    // n = y/d; on the centrelines' crossing (d = 0) the chords' common normal, else any
    // normal of a
    let normal = if d > 1e-300 {
        y / d
    } else {
        let c = ua.cross(&ub);
        if c.norm() > 1e-300 {
            c.normalize()
        } else {
            let e = if ua.x.abs() < 0.9 * ua.norm() {
                Vector3::x()
            } else {
                Vector3::y()
            };
            ua.cross(&e).normalize()
        }
    };
    // H = (I − nnᵀ)/d, the distance's curvature at fixed (s, t); each free (interior)
    // parameter σ slides the closest points: Φ_σσ' = y_σᵀ H y_σ' (y is bilinear in (s, t),
    // y_ss = y_tt = y_st = 0), reduced by the sliding rows (`pairs::pair_rows`)
    let point_hessian = if d > 1e-300 {
        (Matrix3::identity() - normal * normal.transpose()) / d
    } else {
        Matrix3::zeros()
    };
    let interior = |u: f64| u > 1e-12 && u < 1.0 - 1e-12;
    // ∂wᵢ/∂s, ∂wᵢ/∂t on (p_a, p_{a+1}, p_b, p_{b+1}) and y_s = u_a, y_t = −u_b
    let mut free: Vec<([f64; 4], Vector3<f64>)> = Vec::new();
    if interior(s) {
        free.push(([-1.0, 1.0, 0.0, 0.0], ua));
    }
    if interior(t) {
        free.push(([0.0, 0.0, 1.0, -1.0], -ub));
    }
    let (slides, hessian) = sliding_directions(&free, point_hessian, d);
    let weighted = |proximal: usize, weight: f64, weight_u: f64| {
        Some(Weighted {
            proximal,
            point: p[proximal],
            weight,
            weight_u,
        })
    };
    let first_u = slides.first().map_or([0.0; 4], |x| x.0);
    Pair {
        slot,
        spot: Spot::Between {
            a: (a, s),
            b: (b, t),
        },
        obstacle: NO_OBSTACLE,
        point: xa,
        points: [
            weighted(a, 1.0 - s, first_u[0]),
            weighted(a + 1, s, first_u[1]),
            weighted(b, -(1.0 - t), first_u[2]),
            weighted(b + 1, -t, first_u[3]),
        ],
        sliding: slides.first().map(|x| x.1),
        second_slide: slides.get(1).copied(),
        gap: d - 2.0 * radius,
        proximity: Proximity {
            distance: d,
            normal,
            closest: xb,
            hessian,
        },
        kept: true,
    }
}

/// The sliding directions of a pair's free parameters (their weights ∂wᵢ/∂σ and y_σ): the
/// eigenvectors eₖ of Φ = [y_σᵀ H y_σ'] with their eigenvalues F_k = eₖᵀΦeₖ, so that
/// ∇²d = J_yᵀ H J_y − Σₖ wₖwₖᵀ/F_k (+ the points' own second derivatives). A direction with
/// F_k ≤ [`FLAT_SLIDE`]·|y_σ|²/d (chords near parallel where they overlap: the closest points
/// move fast along them, the Newton model holds only very near) is left out, and H taken as
/// the line's there, H − (Hy_σ)(Hy_σ)ᵀ/F_k (the chords' turning then omitted): returned with
/// the sliding directions kept.
fn sliding_directions(
    free: &[([f64; 4], Vector3<f64>)],
    hessian: Matrix3<f64>,
    d: f64,
) -> (Vec<([f64; 4], f64)>, Matrix3<f64>) {
    let combine = |e: [f64; 2]| {
        let mut w = [0.0; 4];
        let mut y = Vector3::zeros();
        for (k, (dw, dy)) in free.iter().enumerate() {
            for i in 0..4 {
                w[i] += e[k] * dw[i];
            }
            y += dy * e[k];
        }
        (w, y)
    };
    let directions: Vec<[f64; 2]> = match free.len() {
        1 => vec![[1.0, 0.0]],
        2 => {
            // the symmetric 2 × 2 Φ's eigenvectors (Jacobi's rotation by ½ atan2(2b, a − c))
            let (y0, y1) = (free[0].1, free[1].1);
            let (a, b, c) = (
                y0.dot(&(hessian * y0)),
                y0.dot(&(hessian * y1)),
                y1.dot(&(hessian * y1)),
            );
            let angle = 0.5 * (2.0 * b).atan2(a - c);
            let (sn, cs) = angle.sin_cos();
            vec![[cs, sn], [-sn, cs]]
        }
        _ => Vec::new(),
    };
    let mut kept = Vec::new();
    let mut h = hessian;
    for (w, y) in directions.into_iter().map(combine) {
        let f = y.dot(&(hessian * y));
        if d > 1e-300 && f > FLAT_SLIDE * y.norm_squared() / d {
            kept.push((w, f));
        } else if f > 0.0 {
            // the line model along it: H less its curvature there
            let hy = hessian * y;
            h -= hy * hy.transpose() / f;
        }
    }
    (kept, h)
}

/// F_σσ d/|y_σ|² below which a sliding direction is left out (`sliding_directions`): the
/// chords within ~18° of parallel where they overlap.
const FLAT_SLIDE: f64 = 0.1;

/// The self pairs of a configuration (slots from `first`, [`PER_ELEMENT`] per element a):
/// each element's nearest partners b > a within the separation rule whose gap is below
/// max(2r, δ), or below 2 max(2r, δ) where its slot carries a force (`loaded(slot)`).
pub(crate) fn self_pairs(
    kin: &Kinematics,
    radius: f64,
    first: usize,
    loaded: impl Fn(usize) -> bool,
) -> Vec<Pair> {
    let n = kin.shape.len() - 1;
    let delta = (0..n)
        .map(|e| (kin.shape[e + 1] - kin.shape[e]).norm())
        .fold(0.0, f64::max);
    let least = separation(radius, delta);
    let margin = (2.0 * radius).max(delta);
    let wide = 2.0 * margin;
    // boxes grown by r + wide/2 meet wherever the capsules come within the wide margin
    let near = candidates(&kin.shape, radius + 0.5 * wide, least);
    // per element a: its partners (b, gap)
    let mut partners: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for (a, b) in near {
        let p = &kin.shape;
        let (s, t) = closest(&p[a], &p[a + 1], &p[b], &p[b + 1]);
        let y = p[a] * (1.0 - s) + p[a + 1] * s - p[b] * (1.0 - t) - p[b + 1] * t;
        let gap = y.norm() - 2.0 * radius;
        if gap < wide {
            partners[a].push((b, gap));
        }
    }
    let mut out = Vec::new();
    for (a, list) in partners.iter().enumerate() {
        let best = |among: &mut dyn Iterator<Item = &(usize, f64)>| {
            among.min_by(|x, y| x.1.total_cmp(&y.1)).copied()
        };
        let Some(first_partner) = best(&mut list.iter()) else {
            continue;
        };
        let second = best(
            &mut list
                .iter()
                .filter(|(b, _)| b.abs_diff(first_partner.0) >= least),
        );
        let chosen = std::iter::once(first_partner).chain(second);
        for (k, (b, gap)) in chosen.enumerate() {
            let slot = first + PER_ELEMENT * a + k;
            if gap < margin || loaded(slot) {
                out.push(pair_of(kin, a, b, radius, slot));
            }
        }
    }
    out
}

/// The two entries of self pair `pair` carrying λ = `lam` (element length `delta`, B seen
/// from W by `wb`): on a, λn at x_a; on b, −λn at x_b; `position` each side's surface
/// point towards the other (x_a − r n and x_b + r n, one point when touching, d = 2r).
pub(crate) fn reported(
    pair: &Pair,
    lam: f64,
    delta: f64,
    wb: &Isometry3<f64>,
) -> [ContactForce; 2] {
    let Spot::Between { a, b } = pair.spot else {
        unreachable!("reported is only asked of self pairs");
    };
    let (n, r) = (
        pair.proximity.normal,
        0.5 * (pair.proximity.distance - pair.gap),
    );
    let (xa, xb) = (pair.point, pair.proximity.closest);
    let side =
        |(e, u): (usize, f64), other: (usize, f64), x: Vector3<f64>, sign: f64| ContactForce {
            obstacle: SELF_CONTACT,
            element: e,
            arc_length: delta * (e as f64 + u),
            position: (wb * Point3::from(x - n * (sign * r))).coords,
            rod_point: (wb * Point3::from(x)).coords,
            normal: wb.rotation * (n * sign),
            force: wb.rotation * (n * (sign * lam)),
            partner: Some(SelfPartner {
                element: other.0,
                arc_length: delta * (other.0 as f64 + other.1),
            }),
        };
    [side(a, b, xa, 1.0), side(b, a, xb, -1.0)]
}

impl ContactState {
    /// A warm start for [`solve_with_obstacles`](crate::solve::solve_with_obstacles) from a
    /// state of the plain solver (`Solution::state`): no contact force yet, every slot
    /// filled with zero on its first evaluation.
    pub fn unloaded(state: State) -> Self {
        Self {
            state,
            normal_forces: Vec::new(),
            friction_forces: Vec::new(),
            anchors: Vec::new(),
        }
    }
}
