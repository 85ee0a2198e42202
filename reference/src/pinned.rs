//! A rod pinned at both ends: the planar pinned–pinned elastica (elliptic integrals) and a
//! heavy rod hanging between two pins (the catenary with bending stiffness) by shooting.
//!
//! Frame: the pins at the origin and at `(0, 0, span)`, gravity along −x (the rod sags
//! towards −x), bending about y. The heavy rod is solved in its base frame B, the physical
//! frame turned by γ about y (the base tangent `(sin γ, 0, cos γ)`): there it is a rod
//! clamped at the origin along +z, under the distributed load q_B = R_y(γ)ᵀ(−w, 0, 0), with
//! its far end pinned at p_B = R_y(γ)ᵀ(0, 0, span) (the multiple-shooting Kirchhoff solve
//! of [`crate::kirchhoff::shoot`], residual p(L) − p_B and m(L)); the base angle γ is the
//! root of the clamp's moment m_y(0; γ) = 0 (Brent). The answer is then the pinned rod.

use nalgebra::{Rotation3, Vector3, Vector6};

use crate::elliptic::complete_agm;
use crate::kirchhoff::{centreline, shoot, Rod, RodState, ShootOptions};
use crate::{brent, RefResult, ReferenceError};

/// The planar pinned–pinned elastica's first mode with end rotation α (the tangent's angle
/// to the chord at either pin, 0 < α < π): `(P L²/EI, d/L)` with k = sin(α/2),
/// P L²/EI = 4K(k)² and d/L = 2E(k)/K(k) − 1 (Timoshenko & Gere, *Theory of Elastic
/// Stability*, §2.7): the compressive end force and the chord over the length.
pub fn pinned_pinned_elastica(alpha: f64) -> RefResult<(f64, f64)> {
    if !(alpha > 0.0 && alpha < std::f64::consts::PI) {
        return Err(ReferenceError::InvalidInput("need 0 < α < π"));
    }
    let k = (alpha / 2.0).sin();
    let (kk, ee) = complete_agm((1.0 - k * k).sqrt());
    Ok((4.0 * kk * kk, 2.0 * ee / kk - 1.0))
}

/// A heavy rod hanging between two pins (physical frame, see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct HangingRod {
    /// γ, the base tangent's angle about y from the chord (+z): negative when sagging.
    pub base_angle: f64,
    /// The force the base pin applies to the rod.
    pub base_force: Vector3<f64>,
    /// The force the far pin applies to the rod.
    pub tip_force: Vector3<f64>,
    /// The centreline at `points + 1` equally spaced arc lengths, base first.
    pub centreline: Vec<Vector3<f64>>,
}

fn rot(gamma: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), gamma)
}

/// The clamp–pin rod in B at base angle γ: the clamp's internal force and moment
/// n(0), m(0) (B axes) and the distributed load in B.
fn clamp_pin(
    rod: &Rod,
    weight: f64,
    span: f64,
    gamma: f64,
    opts: &ShootOptions,
) -> RefResult<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let r = rot(gamma).inverse();
    let q = r * Vector3::new(-weight, 0.0, 0.0);
    let target = r * Vector3::new(0.0, 0.0, span);
    let (l, e) = (rod.length, rod.ei_ref());
    // the continuation turns the pin about the base from the straight rod's end to the
    // target's direction while drawing it in (a path on which the rod bends from the start)
    let polar = target.x.atan2(target.z);
    let path = move |lambda: f64| {
        let (s, c) = (lambda * polar).sin_cos();
        Vector3::new(s, 0.0, c) * (l + lambda * lambda * (span - l))
    };
    let residual = move |lambda: f64, end: &RodState| {
        let p = (end.position - path(lambda)) / l;
        let m = end.moment * (l / e);
        Vector6::new(p.x, p.y, p.z, m.x, m.y, m.z)
    };
    // linear guess per unit load: the pin carries half the weight
    let n0 = q * (0.5 * l);
    let m0 = Vector3::z().cross(&q) * (l * l / 8.0);
    let s = shoot(rod, &q, (n0, m0), &residual, opts)?;
    Ok((-s.base_force, -s.base_moment, q))
}

/// A rod `rod` (isotropic Kirchhoff; give it an axial stiffness with
/// [`Rod::with_strains`]: an inextensible rod pinned at nearly its length has no
/// determinate axial force, and the continuation from the straight rod starts there)
/// with weight `weight` \[N/m\] hanging between pins `span` apart (0 < span < L), on the
/// branch that sags: γ is bracketed in (−π/2, 0) by a scan and found by Brent to 1e-12 rad;
/// `points` is the centreline's resolution.
pub fn hanging_between_pins(
    rod: &Rod,
    weight: f64,
    span: f64,
    points: usize,
    opts: &ShootOptions,
) -> RefResult<HangingRod> {
    if !(span > 0.0 && span < rod.length && weight > 0.0) {
        return Err(ReferenceError::InvalidInput(
            "need 0 < span < L and weight > 0",
        ));
    }
    let moment = |gamma: f64| {
        clamp_pin(rod, weight, span, gamma, opts)
            .map(|(_, m, _)| m.y)
            .unwrap_or(f64::NAN)
    };
    // scan from the chord downwards for the first sign change of m_y(0)
    let mut a = -1e-3;
    let mut fa = moment(a);
    let mut bracket = None;
    for k in 1..=16 {
        let b = -1e-3 - k as f64 * (std::f64::consts::FRAC_PI_2 - 2e-3) / 16.0;
        let fb = moment(b);
        if fa.is_finite() && fb.is_finite() && (fa > 0.0) != (fb > 0.0) {
            bracket = Some((a, b));
            break;
        }
        (a, fa) = (b, fb);
    }
    let (a, b) = bracket.ok_or(ReferenceError::NoBracket("hanging rod's base angle"))?;
    let gamma = brent(moment, a, b, 1e-12, "hanging rod's base angle")?;
    let (n0, m0, q) = clamp_pin(rod, weight, span, gamma, opts)?;
    let r = rot(gamma);
    let shape = centreline(rod, &q, &n0, &m0, points, opts.steps / points.max(1) + 2);
    let total = Vector3::new(-weight * rod.length, 0.0, 0.0);
    let base_force = r * -n0;
    Ok(HangingRod {
        base_angle: gamma,
        base_force,
        tip_force: -total - base_force,
        centreline: shape.iter().map(|p| r * p).collect(),
    })
}

/// A heavy rod clamped at the origin with its tangent at angle γ about y from the chord
/// (`(sin γ, 0, cos γ)`) and pinned at `(0, 0, span)` (physical frame, gravity along −x;
/// see the module): the branch the continuation from the straight rod reaches.
#[derive(Debug, Clone, PartialEq)]
pub struct ClampedPinnedRod {
    /// The force the clamp applies to the rod.
    pub base_force: Vector3<f64>,
    /// The moment the clamp applies to the rod (about the base point).
    pub base_moment: Vector3<f64>,
    /// The force the pin applies to the rod.
    pub tip_force: Vector3<f64>,
    /// The centreline at `points + 1` equally spaced arc lengths, base first.
    pub centreline: Vec<Vector3<f64>>,
}

/// A rod `rod` (isotropic Kirchhoff, with an axial stiffness: [`Rod::with_strains`]) with
/// weight `weight` \[N/m\] between a clamp at base angle `gamma` and a pin `span` away
/// (0 < span < L): the multiple-shooting solve of [`hanging_between_pins`] at one γ, with
/// no root-finding on γ. `points` is the centreline's resolution.
pub fn clamped_and_pinned(
    rod: &Rod,
    weight: f64,
    span: f64,
    gamma: f64,
    points: usize,
    opts: &ShootOptions,
) -> RefResult<ClampedPinnedRod> {
    if !(span > 0.0 && span < rod.length && weight > 0.0 && gamma.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "need 0 < span < L, weight > 0 and a finite base angle",
        ));
    }
    let (n0, m0, q) = clamp_pin(rod, weight, span, gamma, opts)?;
    let r = rot(gamma);
    let shape = centreline(rod, &q, &n0, &m0, points, opts.steps / points.max(1) + 2);
    let total = Vector3::new(-weight * rod.length, 0.0, 0.0);
    let base_force = r * -n0;
    Ok(ClampedPinnedRod {
        base_force,
        base_moment: r * -m0,
        tip_force: -total - base_force,
        centreline: shape.iter().map(|p| r * p).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The elliptic pinned–pinned elastica against its small-α expansion
    /// P L²/EI = π²(1 + α²/8), d/L = 1 − α²/4 (Timoshenko & Gere §2.7).
    #[test]
    fn elastica_matches_its_small_angle_expansion() {
        let alpha: f64 = 0.05;
        let (p, d) = pinned_pinned_elastica(alpha).unwrap();
        let pi2 = std::f64::consts::PI.powi(2);
        assert!((p / (pi2 * (1.0 + alpha * alpha / 8.0)) - 1.0).abs() < 1e-6);
        assert!((d - (1.0 - alpha * alpha / 4.0)).abs() < 1e-6);
    }

    /// At the hanging rod's own base angle the clamp carries no moment, and the clamp–pin
    /// rod is the rod between pins (the same shooting at the root of m_y(0; γ) = 0).
    #[test]
    fn at_the_pins_base_angle_the_clamp_carries_no_moment() {
        let rod = Rod::isotropic(1.0, 1.0, 1.0)
            .unwrap()
            .with_strains(1e5, f64::INFINITY, f64::INFINITY)
            .unwrap();
        let opts = ShootOptions::default();
        let (w, span) = (20.0, 0.8);
        let pins = hanging_between_pins(&rod, w, span, 8, &opts).unwrap();
        let c = clamped_and_pinned(&rod, w, span, pins.base_angle, 8, &opts).unwrap();
        assert!(c.base_moment.norm() < 1e-8, "{:?}", c.base_moment);
        assert!((c.base_force - pins.base_force).norm() < 1e-8 * w);
        let end = c.centreline.last().unwrap();
        assert!((end - Vector3::new(0.0, 0.0, span)).norm() < 1e-9);
    }

    /// A light rod between pins (wL³/EI = 1e-3) is the weightless pinned–pinned elastica
    /// with the end rotation its base angle makes (to O(wL³/EI)); the pins carry half the
    /// weight each (statics, symmetry).
    #[test]
    fn light_hanging_rod_is_the_pinned_pinned_elastica() {
        let alpha = 0.8;
        let (p, d) = pinned_pinned_elastica(alpha).unwrap();
        let rod = Rod::isotropic(1.0, 1.0, 1.0)
            .unwrap()
            .with_strains(1e5, f64::INFINITY, f64::INFINITY)
            .unwrap();
        let w = 1e-3;
        let s = hanging_between_pins(&rod, w, d, 16, &ShootOptions::default()).unwrap();
        assert!((s.base_angle + alpha).abs() < 5e-3, "γ {}", s.base_angle);
        assert!(
            (s.base_force.z - p).abs() < 1e-2 * p,
            "{:?} vs {p}",
            s.base_force
        );
        assert!(
            (s.base_force.x - 0.5 * w).abs() < 1e-6,
            "{:?}",
            s.base_force
        );
        assert!((s.tip_force.x - 0.5 * w).abs() < 1e-6, "{:?}", s.tip_force);
        let end = s.centreline.last().unwrap();
        assert!((end - Vector3::new(0.0, 0.0, d)).norm() < 1e-9);
    }
}
