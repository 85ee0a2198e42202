//! A start laid along a given centreline: a planar chain aimed at a polyline, for a rod that
//! starts where it lies (a rope draped over a cylinder) instead of from the straight rod.
//!
//! The planar chain of n elements of length δ = L/n is straight from its node p_e to its
//! joint centre c_e and from there to p_{e+1}, turning by θ_e at c_e (design §3). It is laid
//! element by element: c₀ = p₀ + (δ/2) t₀, and each next joint centre c_{e+1} = c_e + δ d_e
//! with d_e the unit vector from c_e towards the point of the offset curve
//!
//!   target(s) = C(s) − (δ²/8) κ(s)
//!
//! δ from c_e beyond the last one aimed at (so that the joint centres walk along the offset
//! curve; aimed at s = (e + ½)δ they fell behind it, and inside the curve),
//! C the polyline at arc length s and κ its curvature vector (towards the centre of
//! curvature, from the circle through C(s ∓ h) and C(s), h = δ/2 or twice the polyline's
//! longest segment if more). On a circle of radius ρ the
//! joint centres then lie on the circumscribed polygon, ρ/cos(Δφ/2) ≈ ρ + δ²/8ρ, whose side
//! midpoints, the nodes, touch the circle, so the chain's centreline curve (each element's
//! quadratic Bézier p_e, c_e, p_{e+1}, `docs/contact.md` §1) lies on or just outside the
//! curve instead of a sagitta δ²/8ρ inside it. The base frame is p₀ = C(0) with its z axis
//! along p₀ → c₀ and its y axis the given base rotation's (the plane's normal).

use nalgebra::{DVector, Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::error::SolveError;
use super::problem::Problem;
use super::report::State;
use crate::rod::ElementModel;

/// The polyline's point at arc length s (continued straight along its last segment past
/// its end, and along its first before its start).
fn at(points: &[Vector3<f64>], cumulative: &[f64], s: f64) -> Vector3<f64> {
    let m = points.len() - 1;
    let k = match cumulative.iter().position(|c| *c > s) {
        Some(0) => 0,
        Some(k) => k - 1,
        None => m - 1,
    }
    .min(m - 1);
    let span = (cumulative[k + 1] - cumulative[k]).max(f64::MIN_POSITIVE);
    let t = (s - cumulative[k]) / span;
    points[k] + (points[k + 1] - points[k]) * t
}

/// κ at B from three points A, B, C: (O − B)/|O − B|², O the circle's centre through them
/// (zero when they are collinear).
fn curvature(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> Vector3<f64> {
    let (u, v) = (a - b, c - b);
    let w = u.cross(&v);
    let w2 = w.norm_squared();
    if w2 <= 1e-24 * u.norm_squared() * v.norm_squared() {
        return Vector3::zeros();
    }
    // the circumcentre relative to B: (|u|² v − |v|² u) × w / (2|w|²)
    let o = (v * u.norm_squared() - u * v.norm_squared()).cross(&w) / (2.0 * w2);
    o / o.norm_squared()
}

/// The base pose and planar state of `problem`'s chain laid along `shape` (points in W, base
/// first; see the module). `problem.world_from_base`'s y axis is the plane's normal: the
/// points must lie in the plane through the first point normal to it, within 1e-6 L.
/// Refused (naming `start.shape`) for fewer than two points, repeated points, points off the
/// plane, or a model other than `planar`.
pub fn planar_start(
    problem: &Problem,
    shape: &[Vector3<f64>],
) -> Result<(Isometry3<f64>, State), SolveError> {
    let invalid = |message: String| SolveError::Invalid {
        field: "start.shape",
        message,
    };
    if problem.model != ElementModel::Planar {
        return Err(invalid(format!(
            "a start shape is laid for the `planar` model only (got `{}`): give `model: \"planar\"` and a shape in the base frame's x–z plane",
            problem.model.name()
        )));
    }
    if shape.len() < 2 || shape.iter().flatten().any(|v| !v.is_finite()) {
        return Err(invalid(
            "needs at least two finite points [x, y, z], base first".into(),
        ));
    }
    let length = problem.rod.length;
    let normal = problem.world_from_base.rotation * Vector3::y();
    if let Some((k, p)) = shape
        .iter()
        .enumerate()
        .find(|(_, p)| (*p - shape[0]).dot(&normal).abs() > 1e-6 * length)
    {
        return Err(invalid(format!(
            "point {k} ({:?}) is {:.3e} m off the plane through the first point normal to the base frame's y axis: a planar start lies in the base frame's x–z plane",
            p.as_slice(),
            (p - shape[0]).dot(&normal)
        )));
    }
    let mut cumulative = vec![0.0];
    for w in shape.windows(2) {
        let d = (w[1] - w[0]).norm();
        if d <= 1e-12 * length {
            return Err(invalid("has two equal consecutive points".into()));
        }
        cumulative.push(cumulative.last().copied().unwrap_or(0.0) + d);
    }
    let n = problem.segments;
    let delta = length / n as f64;
    // the curvature's stencil: δ/2, or twice the longest segment of a coarser polyline
    // (three points on one chord read no curvature, and one at a vertex a spike)
    let longest = cumulative
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(0.0_f64, f64::max);
    let stencil = (delta / 2.0).max(2.0 * longest);
    let target = |s: f64| {
        let b = at(shape, &cumulative, s);
        let k = curvature(
            at(shape, &cumulative, s - stencil),
            b,
            at(shape, &cumulative, s + stencil),
        );
        b - k * (delta * delta / 8.0)
    };
    // the base frame: z towards the first joint centre's target, y the plane's normal
    let p0 = shape[0];
    let aim = target(delta / 2.0) - p0;
    let z = (aim - normal * aim.dot(&normal)).normalize();
    let x = normal.cross(&z).normalize();
    let rotation =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, normal, z]));
    let base = Isometry3::from_parts(Translation3::from(p0), rotation);
    let to_b = base.inverse();
    // the angle of a direction in B's x–z plane, about y (z → (sin ψ, 0, cos ψ))
    let angle = |d: Vector3<f64>| {
        let b = to_b.rotation * d;
        b.x.atan2(b.z)
    };
    let mut q = DVector::zeros(n);
    let mut c = p0 + z * (delta / 2.0);
    let mut psi = 0.0_f64;
    // the arc length of the target the last joint centre was aimed at
    let mut along = delta / 2.0;
    for (e, qe) in q.iter_mut().enumerate() {
        let aim = if e + 1 < n {
            // the next target exactly δ from c (bisection on s past the last one), so that
            // the joint centres walk along the offset curve instead of falling behind it
            let (mut lo, mut hi) = (along, along + 2.0 * delta);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (target(mid) - c).norm() < delta {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            along = 0.5 * (lo + hi);
            target(along)
        } else {
            at(shape, &cumulative, along + delta / 2.0)
        };
        let d = (aim - c).normalize();
        // the turn at joint e, unwrapped to (−π, π]
        let mut turn = angle(d) - psi;
        turn -= (turn / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        *qe = turn;
        psi += turn;
        c += d * delta;
    }
    Ok((
        base,
        State {
            q,
            reaction: nalgebra::Vector6::zeros(),
            length,
            boundary: None,
        },
    ))
}
