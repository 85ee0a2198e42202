//! Planar rods in contact with rigid obstacles: independent references for rodchain's
//! contact solve.
//!
//! Conventions as in the crate root: the rod is clamped at the origin along `+z` and
//! deflects in the x–z plane, tangent `(sin θ, 0, cos θ)`. The internal force `n(s)` and
//! moment `m(s) e_y` are those of the part `(s, L]` on `[0, s]`, so that for an
//! inextensible, unshearable Euler–Bernoulli rod (Kirchhoff, planar)
//!
//! ```text
//! x' = sin θ,  z' = cos θ,  EI θ' = m,  m' = −(t × n)·e_y = −(n_x cos θ − n_z sin θ),
//! n' = −q   (q: a distributed load per length),
//! n(s⁻) = n(s⁺) + F   at a point force F on the rod.
//! ```
//!
//! Each problem is a shooting problem in a few unknowns (the clamp's moment and force, the
//! contact location and force), integrated by the classical fourth-order Runge–Kutta
//! method on a fine fixed grid and solved by Newton's method with a central-difference
//! Jacobian ([`newton`]). Every one is checked by its own unit tests against a different
//! method: Euler–Bernoulli beam theory at small loads and, for the wall, the
//! elliptic-integral elastica.
//!
//! * [`wall`] – a cantilever whose tip is stopped by a frictionless plane, and the same
//!   tip held by friction (stick, or slip at the Coulomb limit).
//! * [`cylinder`] – a cantilever pressed at mid-span against a cylinder (point contact at
//!   an unknown location).
//! * [`floor`] – a heavy cantilever lying down onto a floor (touchdown point).

pub mod cylinder;
pub mod floor;
pub mod wall;

use crate::{RefResult, ReferenceError};
use nalgebra::{DMatrix, DVector};

/// Integration steps per rod length: RK4's error ~ (L/N)⁴ |θ⁽⁵⁾| is below 1e-13 L for the
/// loads these references take (α = |n| L²/EI ≲ 30).
pub const STEPS_PER_LENGTH: usize = 4000;

/// The planar state along the rod.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar {
    /// x (m).
    pub x: f64,
    /// z (m).
    pub z: f64,
    /// θ (rad), rotation about +y.
    pub theta: f64,
    /// m (N·m), the internal moment about +y.
    pub m: f64,
}

impl Planar {
    /// The clamp: at the origin, along +z, with internal moment `m0`.
    pub fn clamp(m0: f64) -> Self {
        Self {
            x: 0.0,
            z: 0.0,
            theta: 0.0,
            m: m0,
        }
    }

    fn add(&self, k: &Planar, h: f64) -> Planar {
        Planar {
            x: self.x + h * k.x,
            z: self.z + h * k.z,
            theta: self.theta + h * k.theta,
            m: self.m + h * k.m,
        }
    }
}

/// The derivative of the state at internal force (n_x, n_z).
fn rate(y: &Planar, ei: f64, n: (f64, f64)) -> Planar {
    let (s, c) = y.theta.sin_cos();
    Planar {
        x: s,
        z: c,
        theta: y.m / ei,
        m: -(n.0 * c - n.1 * s),
    }
}

/// Integrates from arc length `s0` to `s1` with the internal force
/// n(s) = n0 − q (s − s0) (components (x, z)), in `steps` RK4 steps; with `shape`, pushes
/// the state after every step.
pub fn integrate(
    start: Planar,
    ei: f64,
    n0: (f64, f64),
    q: (f64, f64),
    (s0, s1): (f64, f64),
    steps: usize,
    mut shape: Option<&mut Vec<Planar>>,
) -> Planar {
    let steps = steps.max(1);
    let h = (s1 - s0) / steps as f64;
    let n_at = |t: f64| (n0.0 - q.0 * t, n0.1 - q.1 * t);
    let mut y = start;
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = rate(&y, ei, n_at(t));
        let k2 = rate(&y.add(&k1, 0.5 * h), ei, n_at(t + 0.5 * h));
        let k3 = rate(&y.add(&k2, 0.5 * h), ei, n_at(t + 0.5 * h));
        let k4 = rate(&y.add(&k3, h), ei, n_at(t + h));
        y = Planar {
            x: y.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
            z: y.z + h / 6.0 * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z),
            theta: y.theta + h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
            m: y.m + h / 6.0 * (k1.m + 2.0 * k2.m + 2.0 * k3.m + k4.m),
        };
        if let Some(out) = shape.as_deref_mut() {
            out.push(y);
        }
    }
    y
}

/// The number of steps for an interval of `span` on a rod of `length`.
pub fn steps_for(span: f64, length: f64) -> usize {
    ((span.abs() / length) * STEPS_PER_LENGTH as f64)
        .ceil()
        .max(8.0) as usize
}

/// Newton's method on r(x) = 0 with a central-difference Jacobian (steps `h` per unknown)
/// and backtracking on |r|; stops when max |r_i| ≤ `tol`.
pub fn newton<F>(
    residual: F,
    start: DVector<f64>,
    h: &DVector<f64>,
    tol: f64,
    what: &'static str,
) -> RefResult<DVector<f64>>
where
    F: Fn(&DVector<f64>) -> DVector<f64>,
{
    let mut x = start;
    let mut r = residual(&x);
    for _ in 0..60 {
        if r.amax() <= tol {
            return Ok(x);
        }
        let n = x.len();
        let mut jac = DMatrix::zeros(r.len(), n);
        for j in 0..n {
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h[j];
            xm[j] -= h[j];
            jac.set_column(j, &((residual(&xp) - residual(&xm)) / (2.0 * h[j])));
        }
        let dx = jac
            .lu()
            .solve(&(-&r))
            .ok_or(ReferenceError::NoConvergence(what))?;
        let mut alpha = 1.0;
        loop {
            let trial = &x + &dx * alpha;
            let rt = residual(&trial);
            if rt.iter().all(|v| v.is_finite()) && rt.norm() < r.norm() {
                x = trial;
                r = rt;
                break;
            }
            alpha *= 0.5;
            if alpha < 1e-6 {
                return Err(ReferenceError::NoConvergence(what));
            }
        }
    }
    if r.amax() <= tol {
        Ok(x)
    } else {
        Err(ReferenceError::NoConvergence(what))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrating_a_tip_force_reproduces_the_elastica() {
        // The clamp moment of a cantilever under a tip force P e_x is m(0) = P·z_tip (the
        // moment of the tip force about the clamp), and then the integration must land on
        // the elliptic-integral tip with zero moment.
        let (l, ei, p) = (1.0, 2.0, 6.0);
        let tip = crate::elastica::cantilever_tip_force(l, ei, p, 0.0).expect("elastica");
        let y = integrate(
            Planar::clamp(p * tip.position.z),
            ei,
            (p, 0.0),
            (0.0, 0.0),
            (0.0, l),
            STEPS_PER_LENGTH,
            None,
        );
        assert!(
            (y.x - tip.position.x).abs() < 1e-11,
            "{} vs {}",
            y.x,
            tip.position.x
        );
        assert!((y.z - tip.position.z).abs() < 1e-11);
        assert!((y.theta - tip.angle).abs() < 1e-11);
        assert!(y.m.abs() < 1e-10);
    }
}
