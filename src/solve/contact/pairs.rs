//! The contact candidates at one configuration: where the rod's centreline comes closest
//! to each obstacle, the gaps, normals and curvatures there, their Jacobians, and the
//! contact forces as dead point loads on the chain \[contact.md §2\].
//!
//! The centreline the obstacles see is the C¹ curve made of one quadratic Bézier per
//! element, x(u) = (1−u)² p_e + 2u(1−u) c_e + u² p_{e+1} (u ∈ \[0, 1\]): it passes through
//! the nodes p_e, p_{e+1} tangent to the chain there, with the element's joint centre c_e
//! as control point, so it cuts the chain's corners as the smooth rod does (the chain's
//! polyline through its joint centres is a kink of κδ²/8 off the rod at every joint, and a
//! contact on it lands O(δ) away from where the rod touches).
//!
//! | symbol | identifier |
//! |---|---|
//! | x(u), its weights w = ((1−u)², 2u(1−u), u²) on (p_e, c_e, p_{e+1}) | [`Pair::points`] |
//! | u* = argmin φ(x(u)) inside an element (a contact on the curve) | [`Spot::Curve`] |
//! | a node p_e (e ≥ 1) | [`Spot::Node`] |
//! | g = φ(x) − r, n = ∇φ(x), H = ∇²φ(x), F_uu = ∂²φ(x(u))/∂u² | [`Pair::gap`], [`Pair::proximity`], [`Pair::sliding`] |
//! | J_x = Σ wᵢ ∂pᵢ/∂θ, w = ∂F_u/∂θ | [`pair_rows`] |

use nalgebra::{DMatrix, Matrix3x6, Vector3};

use super::super::loads::{point_velocity_map, LoadState};
use crate::contact::{Obstacle, Proximity};
use crate::math::se3::stack;
use crate::math::so3::hat;
use crate::rod::chain::Kinematics;

/// Where on the centreline a candidate sits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Spot {
    /// Node e (1 ≤ e ≤ n; n is the tip).
    Node(usize),
    /// Inside element e's curve, at parameter u (0 < u < 1).
    Curve(usize, f64),
    /// A contact of the rod with itself (`self_pairs`): element `a`'s chord at parameter s
    /// against element `b`'s (b > a) at t, the force +λn on a's point, −λn on b's.
    Between {
        /// (element a, s ∈ \[0, 1\]).
        a: (usize, f64),
        /// (element b, t ∈ \[0, 1\]).
        b: (usize, f64),
    },
}

/// A material point of the chain with the number of elements proximal to it (whose
/// joints move it) and its weight in x.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Weighted {
    /// Elements 0 … `proximal` − 1 move the point.
    pub(crate) proximal: usize,
    /// The point in B \[m\].
    pub(crate) point: Vector3<f64>,
    /// wᵢ, its weight in x.
    pub(crate) weight: f64,
    /// ∂wᵢ/∂u.
    pub(crate) weight_u: f64,
}

/// One candidate and one obstacle at a configuration. Pairs are node-major: for each node
/// e = 1 … n, the node's pair with every obstacle, then the curve pairs of element e − 1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pair {
    /// Its place among the unknowns λ (see [`slot`]).
    pub(crate) slot: usize,
    /// Where on the centreline.
    pub(crate) spot: Spot,
    /// The obstacle's index.
    pub(crate) obstacle: usize,
    /// x \[m\], the candidate point.
    pub(crate) point: Vector3<f64>,
    /// The material points x is made of (one for a node, three on a curve, four for a
    /// contact with itself: x is then x_a − x_b, weights −(1 − t), −t on b's nodes).
    pub(crate) points: [Option<Weighted>; 4],
    /// F_uu when the contact slides along its curve, else `None`.
    pub(crate) sliding: Option<f64>,
    /// A self pair's second sliding direction (both closest points inside their chords,
    /// `self_pairs`): ∂wᵢ/∂σ on its four points and F_σσ; its row follows w's.
    pub(crate) second_slide: Option<([f64; 4], f64)>,
    /// g = φ(x) − r \[m\].
    pub(crate) gap: f64,
    /// φ, n, H at x.
    pub(crate) proximity: Proximity,
    /// Whether the pair is a constraint (a node next to a curve contact on either side
    /// whose gap is no larger is implied by it: the node is on that curve).
    pub(crate) kept: bool,
}

/// The place of a candidate's normal force among the unknowns: 2m per element e, node
/// e + 1's pairs with the m obstacles then element e's curve pairs.
/// (A contact with itself has its own slot after these, `self_pairs::self_slot`.)
pub(crate) fn slot(spot: Spot, obstacle: usize, obstacles: usize) -> usize {
    match spot {
        Spot::Node(e) => (e - 1) * 2 * obstacles + obstacle,
        Spot::Curve(e, _) | Spot::Between { a: (e, _), .. } => {
            e * 2 * obstacles + obstacles + obstacle
        }
    }
}

/// Element e's three control points with their proximal counts.
pub(crate) fn controls(kin: &Kinematics, e: usize) -> [(usize, Vector3<f64>); 3] {
    [
        (e, kin.shape[e]),
        (e, kin.joint_frames[e].position),
        (e + 1, kin.shape[e + 1]),
    ]
}

/// x(u), x_u, x_uu of element e's curve.
pub(crate) fn curve(
    c: &[(usize, Vector3<f64>); 3],
    u: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (a, b, d) = (c[0].1, c[1].1, c[2].1);
    let x = a * (1.0 - u).powi(2) + b * (2.0 * u * (1.0 - u)) + d * (u * u);
    let xu = a * (-2.0 * (1.0 - u)) + b * (2.0 - 4.0 * u) + d * (2.0 * u);
    let xuu = (a - b * 2.0 + d) * 2.0;
    (x, xu, xuu)
}

/// The relative curvature (between the curve and the obstacle) below which an element's
/// interior minimum is no candidate and its nodes carry the contact: F_uu > 0.1 |x_u|²/L, a
/// radius of 10 L. A rod lying flat on a floor sags by q δ⁴/16EI between its nodes; with
/// a lower threshold that sag makes a curve contact, whose support takes the sag away and
/// the candidate with it, and the iteration cycles.
const FLAT: f64 = 0.1;

/// The interior local minimum of φ along element e's curve, if there is one strictly
/// inside where the curve bends towards the obstacle more than [`FLAT`]: (u*, proximity,
/// F_uu). It need not be lower than the element's ends: a node and a curve minimum near
/// it are two candidates until the curve's is the lower (then the node is implied).
fn curve_minimum(
    ob: &Obstacle,
    c: &[(usize, Vector3<f64>); 3],
    length: f64,
) -> Option<(f64, Proximity, f64)> {
    let value = |u: f64| ob.proximity(&curve(c, u).0).distance;
    // the best of the samples u = k/8 brackets the minimum between its neighbours; then
    // Newton on F_u(u) = n·x_u kept inside the bracket, bisecting on the sign of F_u where
    // Newton leaves it or F_uu ≤ 0 (Numerical Recipes' rtsafe). A bare Newton iteration
    // gave up wherever F_uu ≤ 0: on a box's face beside an edge (φ flat along the face, the
    // rod bending over the edge: F_uu = n·x_uu < 0), so an edge between two nodes was
    // missed and the nodes on the face carried its force.
    const SAMPLES: usize = 8;
    let best = (1..SAMPLES)
        .min_by(|a, b| value(*a as f64 / 8.0).total_cmp(&value(*b as f64 / 8.0)))
        .unwrap_or(SAMPLES / 2);
    let (mut lo, mut hi) = ((best - 1) as f64 / 8.0, (best + 1) as f64 / 8.0);
    let mut u = best as f64 / 8.0;
    for _ in 0..60 {
        let (x, xu, xuu) = curve(c, u);
        let q = ob.proximity(&x);
        let fu = q.normal.dot(&xu);
        let fuu = xu.dot(&(q.hessian * xu)) + q.normal.dot(&xuu);
        if fu > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let newton = u - fu / fuu;
        let next = if fuu > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let done = (next - u).abs() <= 1e-14 || hi - lo <= 1e-14;
        u = next;
        if done {
            break;
        }
    }
    if u <= 1e-9 || u >= 1.0 - 1e-9 {
        return None;
    }
    let (x, xu, xuu) = curve(c, u);
    let q = ob.proximity(&x);
    let fuu = xu.dot(&(q.hessian * xu)) + q.normal.dot(&xuu);
    // a stationary point (a bracket without a sign change of F_u ends on its side, not at
    // a minimum): |F_u| within rounding of the converged u
    let stationary = q.normal.dot(&xu).abs() <= 1e-8 * xu.norm();
    (stationary && fuu > FLAT * xu.norm_squared() / length).then_some((u, q, fuu))
}

/// Whether every point of element e's curve (control points `c`) is clear of `ob` by more
/// than the rod's `radius`, proven by one proximity query: the curve lies in the convex hull
/// of its control points, so within ρ = maxᵢ |cᵢ − x̄| of their centroid x̄, and φ changes by
/// at most ℓ|δx| (ℓ = 1 for a signed distance, |n| for a plane of a non-unit normal), so
/// g(x(u)) ≥ φ(x̄) − ℓρ − r for every u.
pub(crate) fn clear(ob: &Obstacle, c: &[(usize, Vector3<f64>); 3], radius: f64) -> bool {
    let centre = (c[0].1 + c[1].1 + c[2].1) / 3.0;
    let reach = c.iter().map(|p| (p.1 - centre).norm()).fold(0.0, f64::max);
    let lipschitz = match ob {
        Obstacle::Plane { normal, .. } => normal.norm(),
        _ => 1.0,
    };
    ob.proximity(&centre).distance - lipschitz * reach - radius > 0.0
}

/// Every candidate pair (see [`Pair`] for the order), but those of an element clear of an
/// obstacle ([`clear`]: its node and curve pairs would have g > 0, so with no force they
/// are inactive and their rows read 0) unless `held(element, obstacle)`: a force is carried
/// there or next to it, where a missing candidate would move it (`eval::settled`).
pub(crate) fn pairs(
    kin: &Kinematics,
    obstacles: &[Obstacle],
    radius: f64,
    length: f64,
    held: impl Fn(usize, usize) -> bool,
) -> Vec<Pair> {
    let n = kin.shape.len() - 1;
    let m = obstacles.len();
    let mut out = Vec::with_capacity(2 * n * m);
    let mut near = vec![true; m];
    for e in 1..=n {
        // element e − 1 ends at node e: one query rules out both of its candidates
        let c = controls(kin, e - 1);
        for (obstacle, ob) in obstacles.iter().enumerate() {
            near[obstacle] = held(e - 1, obstacle) || !clear(ob, &c, radius);
        }
        for (obstacle, ob) in obstacles.iter().enumerate() {
            if !near[obstacle] {
                continue;
            }
            let x = kin.shape[e];
            let proximity = ob.proximity(&x);
            out.push(Pair {
                slot: slot(Spot::Node(e), obstacle, m),
                spot: Spot::Node(e),
                obstacle,
                point: x,
                points: [
                    Some(Weighted {
                        proximal: e,
                        point: x,
                        weight: 1.0,
                        weight_u: 0.0,
                    }),
                    None,
                    None,
                    None,
                ],
                sliding: None,
                second_slide: None,
                gap: proximity.distance - radius,
                proximity,
                kept: true,
            });
        }
        // element e − 1's curve ends at node e
        let element = e - 1;
        for (obstacle, ob) in obstacles.iter().enumerate() {
            if !near[obstacle] {
                continue;
            }
            let Some((u, proximity, fuu)) = curve_minimum(ob, &c, length) else {
                continue;
            };
            let w = [(1.0 - u).powi(2), 2.0 * u * (1.0 - u), u * u];
            let wu = [-2.0 * (1.0 - u), 2.0 - 4.0 * u, 2.0 * u];
            let point = curve(&c, u).0;
            let mut points = [None; 4];
            for i in 0..3 {
                points[i] = Some(Weighted {
                    proximal: c[i].0,
                    point: c[i].1,
                    weight: w[i],
                    weight_u: wu[i],
                });
            }
            out.push(Pair {
                slot: slot(Spot::Curve(element, u), obstacle, m),
                spot: Spot::Curve(element, u),
                obstacle,
                point,
                points,
                sliding: Some(fuu),
                second_slide: None,
                gap: proximity.distance - radius,
                proximity,
                kept: true,
            });
        }
    }
    // a node next to a curve contact with the same obstacle whose gap is no larger is
    // implied by it (the node is on that curve): node e ends element e − 1's curve and
    // starts element e's, found by their slots (O(1) per node, not a scan of every curve)
    let mut curve_gap = vec![None; 2 * n * m];
    for p in &out {
        if let Spot::Curve(..) = p.spot {
            curve_gap[p.slot] = Some(p.gap);
        }
    }
    for pair in &mut out {
        if let Spot::Node(e) = pair.spot {
            let (o, gap) = (pair.obstacle, pair.gap);
            let lower_curve = [e - 1, e]
                .into_iter()
                .filter(|&c| c < n)
                .any(|c| curve_gap[slot(Spot::Curve(c, 0.5), o, m)].is_some_and(|cg| cg <= gap));
            pair.kept = !lower_curve;
        }
    }
    out
}

/// The rows of V for one pair: J_x = Σ wᵢ ∂pᵢ/∂θ (3 × N; ∂pᵢ/∂θ_j = Λ(pᵢ) ξ′_j for the
/// coordinates of the elements proximal to pᵢ), and for a sliding contact the row
/// w = x_uᵀ H J_x + nᵀ Σ ∂wᵢ/∂u ∂pᵢ/∂θ = ∂F_u/∂θ, so that ∇²g = J_xᵀ H J_x − w wᵀ/F_uu
/// (+ the dead-force terms of the material points pᵢ). With `slide_rows` (a sliding pair
/// with friction) three more: J_u = Σ ∂wᵢ/∂u ∂pᵢ/∂θ, through which the point a tangential
/// force acts at moves along the curve, ∂(J_xᵀ f_t)/∂θ ∋ −J_uᵀ f_t wᵀ/F_uu.
pub(crate) fn pair_rows(
    kin: &Kinematics,
    pair: &Pair,
    dofs: usize,
    slide_rows: bool,
) -> DMatrix<f64> {
    let n = kin.columns.len();
    let slides = match (pair.sliding.is_some(), slide_rows) {
        (false, _) => 3,
        (true, false) => 4,
        (true, true) => 7,
    };
    // a self pair's second sliding row (never with friction) last
    let second = pair.second_slide.filter(|_| slides == 4);
    let rows = slides + usize::from(second.is_some());
    let mut j = DMatrix::zeros(rows, n);
    let mut ju = DMatrix::zeros(3, n);
    let mut xu = Vector3::zeros();
    for wp in pair.points.iter().flatten() {
        let lam: Matrix3x6<f64> = point_velocity_map(&wp.point);
        xu += wp.point * wp.weight_u;
        for c in 0..(wp.proximal * dofs).min(n) {
            let v = lam * kin.columns[c];
            let mut col = j.fixed_view_mut::<3, 1>(0, c);
            col += v * wp.weight;
            let mut col_u = ju.fixed_view_mut::<3, 1>(0, c);
            col_u += v * wp.weight_u;
        }
    }
    if rows >= 4 {
        let hxu = pair.proximity.hessian * xu;
        let w = hxu.transpose() * j.rows(0, 3) + pair.proximity.normal.transpose() * &ju;
        j.row_mut(3).copy_from(&w);
    }
    if let Some((weights, _)) = second {
        // w₂ = (H y_σ)ᵀ J_y + nᵀ J_σ over the second direction's weights
        let mut j2 = DMatrix::zeros(3, n);
        let mut x2 = Vector3::zeros();
        for (wp, w) in pair.points.iter().zip(weights) {
            let Some(wp) = wp else { continue };
            let lam: Matrix3x6<f64> = point_velocity_map(&wp.point);
            x2 += wp.point * w;
            for c in 0..(wp.proximal * dofs).min(n) {
                let mut col = j2.fixed_view_mut::<3, 1>(0, c);
                col += lam * kin.columns[c] * w;
            }
        }
        let hx2 = pair.proximity.hessian * x2;
        let w2 = hx2.transpose() * j.rows(0, 3) + pair.proximity.normal.transpose() * &j2;
        j.row_mut(rows - 1).copy_from(&w2);
    }
    if rows == 7 {
        j.rows_mut(4, 3).copy_from(&ju);
    }
    j
}

/// The dead point forces of the contact force f at `pair`: wᵢ f at each material point.
pub(crate) fn point_forces(
    pair: &Pair,
    f: &Vector3<f64>,
) -> Vec<(usize, Vector3<f64>, Vector3<f64>)> {
    pair.points
        .iter()
        .flatten()
        .map(|w| (w.proximal, w.point, f * w.weight))
        .collect()
}

/// Adds dead point forces `forces` (proximal count e, point x, force f, in B) to `loads`:
/// each is distal to the joints of elements 0 … e − 1, so for element k,
/// Σ_{e > k} \[x × f; f\] joins the distal wrench and Σ_{e > k} f̂ Λ(x) the dead-force
/// gradient (as the weight does, `LoadState::new`): the Newton matrix of `Tangent` then
/// carries their K_J and K_F.
pub(crate) fn add_point_forces(
    loads: &mut LoadState,
    forces: &[(usize, Vector3<f64>, Vector3<f64>)],
) {
    let elements = loads.distal_weight.len();
    // per node, the wrench and gradient; then suffix sums over elements
    let mut wrench_at = vec![nalgebra::Vector6::zeros(); elements + 1];
    let mut gradient_at = vec![Matrix3x6::zeros(); elements + 1];
    for (proximal, x, f) in forces {
        wrench_at[*proximal] += stack(&x.cross(f), f);
        gradient_at[*proximal] += hat(f) * point_velocity_map(x);
    }
    let mut wrench = nalgebra::Vector6::zeros();
    let mut gradient = Matrix3x6::zeros();
    for e in (0..elements).rev() {
        // a point with proximal count e + 1 is distal to element e's joints
        wrench += wrench_at[e + 1];
        gradient += gradient_at[e + 1];
        loads.distal_weight[e] += wrench;
        loads.dead_gradient[e] += gradient;
    }
}
