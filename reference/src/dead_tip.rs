//! A Kirchhoff rod clamped at the origin along e₃ under a dead tip force f and a dead tip
//! couple m (no distributed load), by single shooting with [`kirchhoff`]'s integrator.
//!
//! The internal force is f all along, so the base moment m(0) is the only unknown: Newton on
//! it (its Jacobian by central differences) from m(0) = m + p × f, p a guess of the tip (the
//! moment balance of the whole rod about the base when the tip is at p), until the
//! integrated tip moment is m to 1e-11·EI/L. Which equilibrium it finds is the one nearest
//! the guess: give it the tip of the state to be checked.

use nalgebra::{Matrix3, Vector3};

use crate::kirchhoff::{self, RodState};

/// The tip p(L) of the isotropic rod of unit length, bending stiffness `ei` and torsional
/// `gj`, under the tip force `f` and couple `m`, found from the guess `tip`; `None` when
/// Newton does not converge in 30 iterations.
pub fn clamped_tip(
    ei: f64,
    gj: f64,
    f: Vector3<f64>,
    m: Vector3<f64>,
    tip: Vector3<f64>,
) -> Option<Vector3<f64>> {
    let rod = kirchhoff::Rod::isotropic(1.0, ei, gj).ok()?;
    let end = |m0: &Vector3<f64>| {
        kirchhoff::integrate_segment_extrapolated(
            &rod,
            &Vector3::zeros(),
            &RodState::clamp(f, *m0),
            1.0,
            1024,
        )
        .0
    };
    let residual = |m0: &Vector3<f64>| (end(m0).moment - m) / ei;
    let mut m0 = m + tip.cross(&f);
    for _ in 0..30 {
        let r = residual(&m0);
        if r.norm() < 1e-11 {
            return Some(end(&m0).position);
        }
        let h = 1e-6 * ei;
        let mut j = Matrix3::zeros();
        for c in 0..3 {
            let mut d = Vector3::zeros();
            d[c] = h;
            j.set_column(
                c,
                &((residual(&(m0 + d)) - residual(&(m0 - d))) / (2.0 * h)),
            );
        }
        m0 -= j.lu().solve(&r)?;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against linear beam theory at a small load: the tip deflects F L³/3EI under a force
    /// and M L²/2EI under a couple (the elastica's correction is O(α²) relative, here 1e-8).
    #[test]
    fn a_small_load_deflects_as_the_linear_beam() {
        let (ei, gj) = (2.0, 1.5);
        let f = Vector3::new(1e-4 * ei, 0.0, 0.0);
        let tip = clamped_tip(ei, gj, f, Vector3::zeros(), Vector3::new(0.0, 0.0, 1.0))
            .expect("converges");
        assert!((tip.x - f.x / (3.0 * ei)).abs() < 1e-9, "{tip:?}");
        let m = Vector3::new(0.0, 1e-4 * ei, 0.0);
        let tip = clamped_tip(ei, gj, Vector3::zeros(), m, Vector3::new(0.0, 0.0, 1.0))
            .expect("converges");
        assert!((tip.x - m.y / (2.0 * ei)).abs() < 1e-9, "{tip:?}");
    }
}
