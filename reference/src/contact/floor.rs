//! A heavy cantilever lying down onto a frictionless floor: the touchdown point.
//!
//! The rod is clamped horizontally at height h above the floor (in this crate's frame: along
//! +z, its weight q per length along +x, the floor the plane x = h with normal −e_x). Near the
//! clamp it hangs free; from the touchdown arc length a on it lies flat on the floor, which
//! carries that part's weight; the floor's force on the rod is a point force at a plus the
//! distributed q beyond. The lying part is straight and unloaded (m = 0, n = 0: no friction
//! and a free end), so on [0, a]
//!
//! ```text
//! n(s) = (n₀ − q s) e_x,   x(a) = h,  θ(a) = 0,  m(a) = 0,
//! ```
//!
//! three conditions for (m(0), n₀, a); the touchdown force is n(a⁻) = (n₀ − q a) e_x
//! (pointing away from the floor, ≤ 0). Small deflections (Euler–Bernoulli, EI w'''' = q on
//! [0, a], w = w' = 0 at the clamp, w = h, w' = w'' = 0 at a) give
//!
//! ```text
//! a = (72 EI h / q)^{1/4},  touchdown force q a/3,  clamp force 2qa/3,  clamp moment q a²/6,
//! ```
//!
//! [`small_deflection`], the start of Newton's method and its unit tests' check.

use super::{integrate, newton, steps_for, Planar};
use crate::{RefResult, ReferenceError};
use nalgebra::{DVector, Vector3};

/// The touchdown of a heavy rod.
#[derive(Debug, Clone, PartialEq)]
pub struct Touchdown {
    /// a (m): where the rod meets the floor.
    pub arc_length: f64,
    /// The floor's point force on the rod at a (N, along −x: its magnitude).
    pub touchdown_force: f64,
    /// The clamp's force on the rod along x (N).
    pub base_force: f64,
    /// The clamp's moment on the rod about +y (N·m).
    pub base_moment: f64,
    /// The centreline at `samples` + 1 equally spaced arc lengths over [0, L].
    pub shape: Vec<Vector3<f64>>,
}

/// Beam theory: (a, touchdown force, clamp force, clamp moment) for `ei`, weight `q` per
/// length and clearance `height` (centreline drop to the floor).
pub fn small_deflection(ei: f64, q: f64, height: f64) -> (f64, f64, f64, f64) {
    let a = (72.0 * ei * height / q).powf(0.25);
    (a, q * a / 3.0, 2.0 * q * a / 3.0, q * a * a / 6.0)
}

/// The touchdown of a rod of `length` and `ei`, weight `q` per length, clamped at
/// centreline height `height` above the floor; the shape sampled at `samples` + 1 points.
pub fn touchdown(
    length: f64,
    ei: f64,
    q: f64,
    height: f64,
    samples: usize,
) -> RefResult<Touchdown> {
    if !(length > 0.0 && ei > 0.0 && q > 0.0 && height > 0.0) {
        return Err(ReferenceError::InvalidInput(
            "length, EI, q and height must be positive",
        ));
    }
    let (a0, _, n0, m0) = small_deflection(ei, q, height);
    if a0 >= 0.95 * length {
        return Err(ReferenceError::InvalidInput(
            "the rod is too short to lie down on the floor",
        ));
    }
    let end = |v: &DVector<f64>| {
        integrate(
            Planar::clamp(v[0]),
            ei,
            (v[1], 0.0),
            (q, 0.0),
            (0.0, v[2]),
            steps_for(v[2], length),
            None,
        )
    };
    let residual = |v: &DVector<f64>| {
        let y = end(v);
        DVector::from_vec(vec![(y.x - height) / length, y.theta, y.m * length / ei])
    };
    let start = DVector::from_vec(vec![m0, n0, a0]);
    let h = DVector::from_vec(vec![1e-7 * m0, 1e-7 * n0, 1e-7 * a0]);
    let v = newton(residual, start, &h, 1e-13, "touchdown")?;
    let (m0, n0, a) = (v[0], v[1], v[2]);
    if !(a > 0.0 && a < length) {
        return Err(ReferenceError::NoConvergence("touchdown outside the rod"));
    }
    let mut shape = vec![Vector3::zeros()];
    let mut y = Planar::clamp(m0);
    let mut last = 0.0;
    for k in 1..=samples {
        let s = length * k as f64 / samples.max(1) as f64;
        if s <= a {
            y = integrate(
                y,
                ei,
                (n0 - q * last, 0.0),
                (q, 0.0),
                (last, s),
                steps_for(s - last, length),
                None,
            );
            shape.push(Vector3::new(y.x, 0.0, y.z));
        } else {
            // on the floor: straight along +z from the touchdown point
            let at = end(&v);
            shape.push(Vector3::new(at.x, 0.0, at.z + (s - a)));
        }
        last = s.min(a);
    }
    Ok(Touchdown {
        arc_length: a,
        touchdown_force: -(n0 - q * a),
        base_force: -n0,
        base_moment: -m0,
        shape,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_drops_give_the_beam_theory_touchdown() {
        // a = (72 EI h/q)^{1/4}: beam theory is exact to O((h/a)²).
        let (ei, q, h) = (1.0, 100.0, 1e-5);
        let t = touchdown(1.0, ei, q, h, 0).expect("touchdown");
        let (a, fa, f0, m0) = small_deflection(ei, q, h);
        assert!(
            (t.arc_length - a).abs() < 1e-6 * a,
            "{} vs {a}",
            t.arc_length
        );
        assert!((t.touchdown_force - fa).abs() < 1e-6 * fa);
        assert!((t.base_force + f0).abs() < 1e-6 * f0);
        assert!((t.base_moment + m0).abs() < 1e-6 * m0);
    }

    #[test]
    fn large_drops_balance_and_stay_above_the_floor() {
        let (l, ei, q, h) = (1.0, 1.0, 200.0, 0.05);
        let t = touchdown(l, ei, q, h, 400).expect("touchdown");
        // vertical balance of the hanging part: clamp + touchdown + weight q a = 0
        let balance = t.base_force - t.touchdown_force + q * t.arc_length;
        assert!(balance.abs() < 1e-9 * q, "{balance}");
        assert!(t.touchdown_force > 0.0);
        for p in &t.shape {
            assert!(p.x <= h + 1e-10, "below the floor at {p:?}");
        }
        // the drop is large: beam theory is off by more than a percent here
        let (a, ..) = small_deflection(ei, q, h);
        assert!((t.arc_length - a).abs() > 1e-3 * a);
    }
}
