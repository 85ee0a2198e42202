//! Planar fixed–guided rod (exact, by antisymmetry).
//!
//! Base clamped at the origin along `+z`; the far end (arc length `l`) is held
//! by a frictionless guide that keeps its tangent parallel to `+z` and its
//! lateral position at `x = d`, leaving it free to slide along `z` (zero axial
//! force).  The internal force is therefore the constant lateral force
//! `n = (P, 0, 0)`, and the moment `m_y(s) = EI θ'` is antisymmetric about the
//! midpoint `s = l/2`, where it vanishes (inflection).  Each half is thus a
//! cantilever of length `l/2` under a perpendicular tip force `P` with tip
//! deflection `d/2` (see e.g. Howell, *Compliant Mechanisms*, 2001, §5.6, or
//! Frisch-Fay 1962).  With the half-cantilever tip `(x_h, z_h)` from
//! [`cantilever_tip_force`]:
//!
//! ```text
//! x_h = d/2,   z_end = 2 z_h,   P = α_h EI/(l/2)²,
//! moment applied by the guide to the rod:  M = m_y(l) = −P z_h,
//! moment applied by the clamp to the rod:  −m_y(0) = −P z_h  (same value).
//! ```
//!
//! Linear limit: `P = 12 EI d/l³`, `M = −6 EI d/l²`.

use crate::elastica::cantilever_tip_force;
use crate::{brent, RefResult, ReferenceError};

/// Solution of the fixed–guided problem (signs for `d > 0`; mirrored for `d < 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guided {
    /// Arc length `l` from the clamp to the guide (m).
    pub effective_length: f64,
    /// Lateral offset `d` of the guided end (m).
    pub lateral_offset: f64,
    /// Lateral force `P` applied by the guide to the rod along `+x` (N).
    pub lateral_force: f64,
    /// Moment about `+y` applied by the guide to the rod, `−P z_end/2` (N·m).
    /// The clamp applies the same moment (antisymmetry).
    pub moment: f64,
    /// `z` coordinate of the guided end (m), `< l`.
    pub z_end: f64,
}

/// Half-cantilever of unit length and stiffness: `(x/l, z/l)` for load `α`.
fn unit_half(alpha: f64) -> RefResult<(f64, f64)> {
    let tip = cantilever_tip_force(1.0, 1.0, alpha, 0.0)?;
    Ok((tip.position.x, tip.position.z))
}

/// Largest half-cantilever load parameter searched (elastica limit `√α ≲ 300`).
const ALPHA_MAX: f64 = 8.0e4;

fn build(length: f64, ei: f64, d: f64, alpha: f64, zhat: f64) -> Guided {
    let half = 0.5 * length;
    let p = alpha * ei / (half * half) * d.signum();
    let z_h = half * zhat;
    Guided {
        effective_length: length,
        lateral_offset: d,
        lateral_force: p,
        moment: -p * z_h,
        z_end: 2.0 * z_h,
    }
}

/// Fixed–guided rod of length `length` with lateral offset `lateral_offset`.
///
/// Solves `x_h(α)/l_h = |d|/l` for the half-cantilever load parameter by
/// Brent's method in `ln α` (bracket: `α ≥ 3|d|/l`, since the nonlinear
/// deflection never exceeds the linear one).  Requires `|d| ≲ 0.995 l`
/// (the half-cantilever elastica is limited to `α ≲ 8·10⁴`).
pub fn fixed_guided(length: f64, ei: f64, lateral_offset: f64) -> RefResult<Guided> {
    if !(length > 0.0 && ei > 0.0 && length.is_finite() && ei.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "length and EI must be positive",
        ));
    }
    let delta = lateral_offset.abs() / length;
    if delta.is_nan() || delta >= 1.0 {
        return Err(ReferenceError::InvalidInput(
            "|offset| must be below the length",
        ));
    }
    if delta == 0.0 {
        return Ok(build(length, ei, 0.0, 0.0, 1.0));
    }
    let f = |ln_a: f64| unit_half(ln_a.exp()).map_or(f64::NAN, |(x, _)| x - delta);
    let mut lo = (3.0 * delta).ln();
    while f(lo) > 0.0 {
        lo -= 0.1; // only round-off can put the linear bound above the root
        if lo < -250.0 {
            return Err(ReferenceError::NoBracket("fixed-guided offset too small"));
        }
    }
    let mut hi = lo;
    loop {
        hi += 4f64.ln();
        if hi > ALPHA_MAX.ln() {
            return Err(ReferenceError::NoBracket("fixed-guided offset too large"));
        }
        if f(hi) > 0.0 {
            break;
        }
    }
    let ln_a = brent(f, lo, hi, 1e-15, "fixed-guided load")?;
    let alpha = ln_a.exp();
    let (_, zhat) = unit_half(alpha)?;
    Ok(build(length, ei, lateral_offset, alpha, zhat))
}

/// Fixed–guided rod whose guided end passes through the guide point
/// `(x_g, 0, z_g)` with guide axis `+z`; the arc length `l` is unknown.
///
/// Because the half-cantilever shape depends only on `α`, the aspect ratio
/// `z_h/x_h = z_g/|x_g|` fixes `α` (a monotonically decreasing function,
/// `≈ 3/α` for small loads), solved by Brent's method in `ln α`; then
/// `l = |x_g| / x̂_h(α)` with `x̂_h = x_h/l_h`.  Requires `z_g > 0`.
pub fn fixed_guided_through(ei: f64, x_g: f64, z_g: f64) -> RefResult<Guided> {
    if !(ei > 0.0 && ei.is_finite() && x_g.is_finite() && z_g.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "EI must be positive, guide point finite",
        ));
    }
    if z_g <= 0.0 {
        return Err(ReferenceError::InvalidInput(
            "guide point must lie above the clamp (z_g > 0)",
        ));
    }
    if x_g == 0.0 {
        return Ok(build(z_g, ei, 0.0, 0.0, 1.0));
    }
    let target = z_g / x_g.abs();
    let f = |ln_a: f64| unit_half(ln_a.exp()).map_or(f64::NAN, |(x, z)| z / x - target);
    let guess = (3.0 / target).ln();
    let step = 4f64.ln();
    let (mut lo, mut hi) = (guess, guess);
    while f(lo) <= 0.0 {
        lo -= step;
        if lo < -200.0 {
            return Err(ReferenceError::NoBracket(
                "guide point too close to the axis",
            ));
        }
    }
    while f(hi) >= 0.0 {
        hi += step;
        if hi > ALPHA_MAX.ln() {
            return Err(ReferenceError::NoBracket("guide point too far off axis"));
        }
    }
    let ln_a = brent(f, lo, hi, 1e-15, "fixed-guided-through load")?;
    let alpha = ln_a.exp();
    let (xhat, zhat) = unit_half(alpha)?;
    let length = x_g.abs() / xhat;
    Ok(build(length, ei, x_g, alpha, zhat))
}
