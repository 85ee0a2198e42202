//! Exact helical solution: isotropic rod under a dead tip couple.
//!
//! With no force (`n ≡ 0`) the moment balance `m' = −p' × n` gives a constant
//! internal moment `m(s) = M` (world).  For an isotropic rod
//! (`K = diag(EI, EI, GJ)`) the body curvature is
//!
//! ```text
//! u = K⁻¹ Rᵀ M = Rᵀ M/EI + c e3,   c = m₃ (1/GJ − 1/EI),   m₃ = (R e3)·M.
//! ```
//!
//! `m₃` is conserved: `(R e3)·M` has derivative `(R (u × e3))·M =
//! ((Rᵀ M/EI) × e3)·(Rᵀ M) = 0`, so `m₃ = M·e3 = M_z` (since `R(0) = I`).
//! The ansatz `R(s) = exp(s hat ω) exp(s c hat e3)` with `ω = M/EI` satisfies
//! `R' = hat(ω) R + R hat(c e3) = R hat(Rᵀ ω + c e3) = R hat(u)` and `R(0) = I`,
//! hence by uniqueness it is the solution (cf. Kehrbaum & Maddocks 1997;
//! Antman, *Nonlinear Problems of Elasticity*, §8.5 for the "Kirchhoff
//! helices").  Because `exp(s c hat e3)` fixes `e3`, the centreline tangent is
//! `t(s) = exp(s hat ω) e3`: it precesses about the helix axis `ŵ = M/|M|` at
//! the rate `|ω|`, independently of `GJ`.  With `φ = |ω| L`, the tip is
//!
//! ```text
//! p(L) = ∫₀ᴸ exp(s hat ω) e3 ds
//!      = L sinc φ · e3 + L³ ω_z ω · (1 − sinc φ)/φ² + L² (ω × e3) · (1 − cos φ)/φ²
//! ```
//!
//! (Rodrigues' formula integrated term by term; Taylor series are used for the
//! two divided differences when `φ < 0.1`).  The centreline is a circular helix
//! of radius `sin ϑ/|ω|` and pitch `2π cos ϑ/|ω|` about an axis parallel to
//! `ŵ`, where `cos ϑ = ŵ·e3`; it is a planar circle when `M_z = 0`.

use crate::{RefResult, ReferenceError};
use nalgebra::{Rotation3, Vector3};
use std::f64::consts::PI;

/// Tip of the rod under a pure couple.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HelixTip {
    /// Tip position `p(L)` (m).
    pub position: Vector3<f64>,
    /// Tip rotation `R(L) = exp(L hat(M/EI)) exp(L c hat e3)`.
    pub rotation: Rotation3<f64>,
    /// Helix axis `M/|M|` (zero for `M = 0`).
    pub axis: Vector3<f64>,
    /// Helix radius `sin ϑ/|ω|` (m; infinite for `M = 0`).
    pub radius: f64,
    /// Helix pitch per turn along the axis `2π cos ϑ/|ω|` (m).
    pub pitch: f64,
    /// Constant body twist rate `u₃ = M_z/GJ` (rad/m).
    pub twist_rate: f64,
}

/// `sinc φ`, `(1 − sinc φ)/φ²` and `(1 − cos φ)/φ²` without cancellation.
fn divided_differences(phi: f64) -> (f64, f64, f64) {
    let p2 = phi * phi;
    if phi.abs() < 0.1 {
        let sinc = 1.0 - p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0 * (1.0 - p2 / 72.0)));
        let a = 1.0 / 6.0 - p2 / 120.0 * (1.0 - p2 / 42.0 * (1.0 - p2 / 72.0 * (1.0 - p2 / 110.0)));
        let b = 0.5 - p2 / 24.0 * (1.0 - p2 / 30.0 * (1.0 - p2 / 56.0 * (1.0 - p2 / 90.0)));
        (sinc, a, b)
    } else {
        let sinc = phi.sin() / phi;
        let h = (0.5 * phi).sin();
        (sinc, (1.0 - sinc) / p2, 2.0 * h * h / p2)
    }
}

/// Exact tip of an isotropic rod (`EI`, `GJ`, length `L`) under a dead tip
/// couple `moment` (world components) and no force.  See the module docs.
pub fn pure_couple(length: f64, ei: f64, gj: f64, moment: Vector3<f64>) -> RefResult<HelixTip> {
    let ok = |v: f64| v > 0.0 && v.is_finite();
    if !(ok(length) && ok(ei) && ok(gj)) {
        return Err(ReferenceError::InvalidInput(
            "length, EI and GJ must be positive",
        ));
    }
    if !moment.iter().all(|v| v.is_finite()) {
        return Err(ReferenceError::InvalidInput("moment must be finite"));
    }
    let e3 = Vector3::z();
    let omega = moment / ei;
    let c = moment.z * (1.0 / gj - 1.0 / ei);
    let w = omega.norm();
    let phi = w * length;
    let (sinc, a, b) = divided_differences(phi);
    let position = e3 * (length * sinc)
        + omega * (length.powi(3) * omega.z * a)
        + omega.cross(&e3) * (length * length * b);
    let rotation = Rotation3::from_scaled_axis(omega * length)
        * Rotation3::from_scaled_axis(e3 * (c * length));
    let (axis, radius, pitch) = if w > 0.0 {
        let axis = omega / w;
        let cos_t = axis.z;
        let sin_t = axis.cross(&e3).norm();
        (axis, sin_t / w, 2.0 * PI * cos_t / w)
    } else {
        (Vector3::zeros(), f64::INFINITY, f64::INFINITY)
    };
    Ok(HelixTip {
        position,
        rotation,
        axis,
        radius,
        pitch,
        twist_rate: moment.z / gj,
    })
}

/// Tip couple producing a genuine 1.5-turn helix.
///
/// Definition: `M = (3π EI/L) (0, sin ϑ, cos ϑ)` with `ϑ = π/3`.  Then
///
/// * the tangent precesses about the helix axis `ŵ = (0, sin ϑ, cos ϑ)` by
///   `|M| L/EI = 3π`, i.e. exactly 1.5 turns;
/// * the initial bending is towards `+x` (`t'(0) = ω × e3 ∥ +x`);
/// * the twisting component `m₃ = M·e3 = |M|/2 ≠ 0`, so the centreline is a
///   helix (radius `(√3/2) L/(3π)`, pitch `L/3` per turn, rise `L/2` in total)
///   rather than a circle.
///
/// The shape does not depend on `GJ` (only the tip frame's roll does); the
/// argument is kept for symmetry with [`pure_couple`].
pub fn one_and_a_half_turn_moment(length: f64, ei: f64, _gj: f64) -> Vector3<f64> {
    let theta = PI / 3.0;
    Vector3::new(0.0, theta.sin(), theta.cos()) * (3.0 * PI * ei / length)
}
