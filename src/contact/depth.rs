//! Never inside: how deep the rod's tube is in an obstacle along a straight rod or along
//! one element's curve, and the depth a solve tolerates \[contact.md §1a\].
//!
//! The tube of radius r is inside obstacle o at x by d(x) = r − φ_o(x) when that is
//! positive. Along a straight segment a convex obstacle (every kind but a non-convex
//! mesh) has φ convex along the line (a convex set's signed distance is convex), and its
//! minimum is found by golden-section search; along a curve, or a segment against a
//! non-convex mesh, the best of 9 samples is refined the same way between its neighbours.

use nalgebra::Vector3;

use super::Obstacle;

/// The depth a solve tolerates, as a fraction of the rod's radius r: 1 %.
pub const DEPTH_TOLERANCE: f64 = 0.01;

/// The depth inside an obstacle a rod of radius r and length L may have: 1 % of r
/// ([`DEPTH_TOLERANCE`]) plus 1e-6·L (the complementarity's compliance leaves
/// ελ = 1e-6·λ/κ, λ/κ the tip deflection the force alone would cause, at most L for any
/// sensible force; a centreline rod, r = 0, is then judged by that alone). A base that
/// lies exactly on a surface (6e-18 m deep by rounding) is well inside it.
pub fn allowed_depth(radius: f64, length: f64) -> f64 {
    DEPTH_TOLERANCE * radius + 1e-6 * length
}

/// The deepest point of a stretch of the rod inside one obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Depth {
    /// The obstacle's index.
    pub obstacle: usize,
    /// r − φ \[m\] (positive: inside).
    pub depth: f64,
    /// The parameter of the deepest point along the stretch, in \[0, 1\].
    pub at: f64,
}

/// min over t ∈ \[lo, hi\] of f by golden section (to 0.618⁴⁸ ≈ 1e-10 of the interval for
/// a unimodal f: the depth to 1e-10 of the stretch's length times its slope, far inside the
/// tolerance it is judged by), the ends included: (t, f(t)).
fn golden(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..48 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
    }
    [(lo, f(lo)), (hi, f(hi)), (c, fc), (d, fd)]
        .into_iter()
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap_or((lo, f(lo)))
}

/// The deepest point of the straight segment from `a` to `b` (a tube of `radius`) inside
/// each obstacle, the deepest of all (`None` without obstacles).
pub fn segment_depth(
    obstacles: &[Obstacle],
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    radius: f64,
) -> Option<Depth> {
    obstacles
        .iter()
        .enumerate()
        .map(|(o, ob)| {
            let (at, depth) = if ob.is_convex() {
                let (t, phi) = golden(|t| ob.proximity(&(a + (b - a) * t)).distance, 0.0, 1.0);
                (t, radius - phi)
            } else {
                // a non-convex mesh: sampled as a curve
                curve_depth(ob, |t| a + (b - a) * t, radius)
            };
            Depth {
                obstacle: o,
                depth,
                at,
            }
        })
        .max_by(|x, y| x.depth.total_cmp(&y.depth))
}

/// The deepest point inside `ob` of the curve `x(u)`, u ∈ \[0, 1\], of a tube of `radius`:
/// (u, r − φ(x(u))). The best of the samples u = k/8, refined between its neighbours.
pub fn curve_depth(ob: &Obstacle, x: impl Fn(f64) -> Vector3<f64>, radius: f64) -> (f64, f64) {
    let phi = |u: f64| ob.proximity(&x(u)).distance;
    let best = (0..=8)
        .min_by(|a, b| phi(f64::from(*a) / 8.0).total_cmp(&phi(f64::from(*b) / 8.0)))
        .unwrap_or(0);
    let lo = (f64::from(best) - 1.0).max(0.0) / 8.0;
    let hi = (f64::from(best) + 1.0).min(8.0) / 8.0;
    let (u, value) = golden(phi, lo, hi);
    (u, radius - value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Isometry3;

    #[test]
    fn the_deepest_point_of_a_segment_through_a_ball_is_its_nearest_to_the_centre() {
        // the segment from (−1, 0.1, 0) to (2, 0.1, 0) through the ball of radius 0.5 at the
        // origin: the deepest point is (0, 0.1, 0), φ = 0.1 − 0.5, at t = 1/3
        let ball = Obstacle::Sphere {
            center: Vector3::zeros(),
            radius: 0.5,
        };
        let d = segment_depth(
            &[ball],
            &Vector3::new(-1.0, 0.1, 0.0),
            &Vector3::new(2.0, 0.1, 0.0),
            0.01,
        )
        .expect("one obstacle");
        assert!((d.depth - 0.41).abs() < 1e-12, "{d:?}");
        assert!((d.at - 1.0 / 3.0).abs() < 1e-7, "{d:?}");
    }

    #[test]
    fn a_segment_clear_of_a_box_has_a_negative_depth_and_one_crossing_its_edge_does_not() {
        let cube = Obstacle::Cuboid {
            pose: Isometry3::identity(),
            half_extents: Vector3::repeat(0.5),
        };
        // passing 0.1 over the edge at (0.5, ·, 0.5) along the diagonal direction: its
        // nearest distance to the edge is 0.1 (the line x + z = 1 + 0.1·√2)
        let c = 1.0 + 0.1 * 2f64.sqrt();
        let clear = segment_depth(
            std::slice::from_ref(&cube),
            &Vector3::new(c, 0.0, 0.0),
            &Vector3::new(0.0, 0.0, c),
            0.05,
        )
        .expect("one obstacle");
        assert!((clear.depth + 0.05).abs() < 1e-12, "{clear:?}");
        // the chord x + z = 0.9 cuts the box's corner: deepest at x = z = 0.45, 0.05 inside
        // both faces
        let c = 0.9;
        let cut = segment_depth(
            &[cube],
            &Vector3::new(c, 0.0, 0.0),
            &Vector3::new(0.0, 0.0, c),
            0.0,
        )
        .expect("one obstacle");
        // (a kink, not a smooth minimum: the error is the bracket's 0.618⁴⁸ ≈ 1e-10 times
        // |dφ/dt| ≤ the segment's length, 1.27)
        assert!((cut.depth - 0.05).abs() < 1e-10, "{cut:?}");
    }
}
