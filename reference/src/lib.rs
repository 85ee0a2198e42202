//! Independent reference solutions for quasi-static elastic rods, for testing and
//! benchmarking the `rodchain` solver.
//!
//! This crate deliberately does **not** depend on `rodchain`: it uses only `std` and
//! `nalgebra`, so that the solver's tests and its `bench` command compare against results
//! that share no code with the solver. Its own unit tests check every reference against a
//! different method (`cargo test -p rodchain-reference`).
//!
//! # Conventions (shared by every sub-module)
//!
//! * SI units throughout.
//! * The rod is clamped at the origin and is straight along world `+z` when
//!   unloaded; arc length `s ∈ [0, L]`.
//! * "Planar" means the x–z plane: deflection along `+x`, rotation about `+y`.
//!   A planar tangent with angle `θ` is `t = (sin θ, 0, cos θ)`, i.e. the frame is
//!   `R = R_y(θ)`.
//! * Positions are `Vector3 = [x, y, z]`; rotations are matrices whose columns
//!   are the body (director) axes `d1, d2, d3` expressed in world, `d3` being
//!   the tangent.
//! * Internal force `n(s)` / moment `m(s)` are those exerted by the part
//!   `(s, L]` on the part `[0, s]` (world components, moment about the point
//!   `p(s)`).  At the tip they equal the applied tip load; the clamp applies the
//!   reaction `-n(0)`, `-m(0)` to the rod.
//!
//! # Contents
//!
//! * [`elliptic`] – Carlson symmetric integrals `R_F`, `R_D`, Legendre forms,
//!   and an independent AGM evaluation of the complete integrals.
//! * [`elastica`] – exact planar cantilever under a dead tip force (elliptic
//!   integrals) and under a pure tip moment (circular arc).
//! * [`kirchhoff`] – high-resolution shooting solution of the 3D Kirchhoff rod
//!   boundary-value problem (RK4 + Richardson, quaternion attitude), with
//!   the multiple-shooting Newton engine in [`shooting`].
//! * [`guided`] – planar fixed–guided rod by antisymmetry.
//! * [`pinned`] – the pinned–pinned elastica (elliptic integrals) and a heavy rod hanging
//!   between two pins (clamp–pin shooting with the base angle found by Brent).
//! * [`guide_shooting`] – a planar rod through a guide at any axis angle, by shooting.
//! * [`helix`] – exact helical solution for a tip couple on an isotropic rod.
//! * [`dead_tip`] – a clamped Kirchhoff rod under a dead tip force and couple, by shooting
//!   on its base moment.
//! * [`contact`] – planar rods against a wall (frictionless, and Coulomb stick/slip), a
//!   cylinder (point contact at an unknown location) and a floor (a heavy rod's touchdown).
//! * [`second_variation`] – the out-of-plane stability of a clamped circular arc from the
//!   finite-element second variation of the Kirchhoff rod (its critical angle).

#![warn(missing_docs)]

pub mod contact;
pub mod dead_tip;
pub mod elastica;
pub mod elliptic;
pub mod guide_shooting;
pub mod guided;
pub mod helix;
pub mod kirchhoff;
pub mod pinned;
pub mod second_variation;
pub mod shooting;

#[cfg(test)]
mod selfcheck;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use std::fmt;

/// Failure of a reference computation.
#[derive(Debug, Clone, PartialEq)]
pub enum ReferenceError {
    /// An argument is outside the documented domain.
    InvalidInput(&'static str),
    /// A bracketing root finder was given an interval without a sign change.
    NoBracket(&'static str),
    /// An iteration did not converge within its budget.
    NoConvergence(&'static str),
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidInput(what) => write!(f, "invalid input: {what}"),
            Self::NoBracket(what) => write!(f, "root not bracketed: {what}"),
            Self::NoConvergence(what) => write!(f, "no convergence: {what}"),
        }
    }
}

impl std::error::Error for ReferenceError {}

/// Result alias for the reference computations.
pub type RefResult<T> = Result<T, ReferenceError>;

/// Brent's bracketed root finder (inverse quadratic interpolation / secant
/// safeguarded by bisection; Brent 1973, "Algorithms for Minimization without
/// Derivatives", ch. 4, in the `zbrent` formulation of Numerical Recipes).
///
/// Requires `f(a)` and `f(b)` of opposite sign (or one of them zero).  The
/// interval is shrunk until its half-width is below
/// `2 ε |b| + xtol / 2`, so `xtol = 0` requests full relative precision
/// (only safe when the root is away from zero).
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    what: &'static str,
) -> RefResult<f64> {
    let mut fa = f(a);
    let mut fb = f(b);
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || (fa > 0.0) == (fb > 0.0) {
        return Err(ReferenceError::NoBracket(what));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..300 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let q0 = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * q0 * (q0 - r) - (b - a) * (r - 1.0));
                q = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(ReferenceError::NoConvergence(what));
        }
    }
    Err(ReferenceError::NoConvergence(what))
}

/// Skew-symmetric matrix `hat(v)` with `hat(v) w = v × w`.
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Rotation about world `+y` by `angle` (right-handed): maps `e3` to
/// `(sin θ, 0, cos θ)`.
pub fn rot_y(angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), angle)
}

/// Rotation vector `φ` with `exp(hat φ) = q`, `|φ| ≤ π`, accurate for tiny
/// angles (uses `2 atan2(|v|, w) v/|v|`, never divides by a vanishing sine).
pub fn rotation_vector(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (w, v) = if q.w >= 0.0 {
        (q.w, q.vector().into_owned())
    } else {
        (-q.w, -q.vector().into_owned())
    };
    let s = v.norm();
    if s < 1e-150 {
        return 2.0 * v;
    }
    v * (2.0 * s.atan2(w) / s)
}

/// Rotation vector of a rotation matrix (via its unit quaternion).
pub fn rotation_vector_of_matrix(r: &Rotation3<f64>) -> Vector3<f64> {
    rotation_vector(&UnitQuaternion::from_rotation_matrix(r))
}

/// Largest absolute entry difference between two rotation matrices.
pub fn rotation_distance(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    (a.matrix() - b.matrix()).abs().max()
}
