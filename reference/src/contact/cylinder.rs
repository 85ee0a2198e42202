//! A cantilever pressed at mid-span against a rigid cylinder (or a sphere in the rod's
//! plane), point contact at an unknown arc length s*.
//!
//! The cylinder's axis is along y through (x_c, z_c), x_c > 0; the rod's centreline keeps the
//! distance ρ = R + r from the axis (R the cylinder's, r the rod's radius). A tip force P e_x
//! pushes the rod onto it. The contact force F n acts at s* along the unit normal
//! n = (cos φ, sin φ) (x, z components) out of the cylinder, so that
//!
//! ```text
//! n(s) = P e_x + F n   (s < s*),   n(s) = P e_x   (s > s*).
//! ```
//!
//! Unknowns (m(0), s*, F, φ); conditions: the contact point on the offset circle,
//! p(s*) = c + ρ n (two), the rod tangent to it, t(s*)·n = 0, and no tip moment, m(L) = 0.
//! Newton's method starts from [`linear`], the Euler–Bernoulli solution, which is the
//! independent check at small loads.

use super::{integrate, newton, steps_for, Planar};
use crate::{RefResult, ReferenceError};
use nalgebra::{DVector, Vector3};

/// A point contact.
#[derive(Debug, Clone, PartialEq)]
pub struct PointContact {
    /// s* (m): the contact's arc length.
    pub arc_length: f64,
    /// The obstacle's force on the rod (N), world components.
    pub force: Vector3<f64>,
    /// The contact point of the centreline (m).
    pub point: Vector3<f64>,
    /// The tip position (m) and angle (rad).
    pub tip: (Vector3<f64>, f64),
    /// The clamp's moment on the rod about +y (N·m): −m(0).
    pub base_moment: f64,
    /// The centreline at `samples` + 1 equally spaced arc lengths.
    pub shape: Vec<Vector3<f64>>,
}

/// The problem: a cantilever (`length`, `ei`), tip force `force_x` e_x, and the cylinder
/// (axis along y through (`center_x`, `center_z`)) at centreline clearance `rho` = R + r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// L (m).
    pub length: f64,
    /// EI (N·m²).
    pub ei: f64,
    /// P (N), along +x.
    pub force_x: f64,
    /// x_c (m), the axis.
    pub center_x: f64,
    /// z_c (m), the axis.
    pub center_z: f64,
    /// ρ = R + r (m).
    pub rho: f64,
}

/// The Euler–Bernoulli solution: w(s) = P s²(3L − s)/6EI − F g(s, a), with the point-load
/// influence g(s, a) = s²(3a − s)/6EI (s ≤ a), a²(3s − a)/6EI (s ≥ a), touching the circle
/// x = x_c − √(ρ² − (s − z_c)²) tangentially at s = a: two equations in (F, a).
/// Returns (a, F).
pub fn linear(setup: &Setup) -> RefResult<(f64, f64)> {
    let Setup {
        length: l,
        ei,
        force_x: p,
        center_x: xc,
        center_z: zc,
        rho,
    } = *setup;
    let w = |s: f64, f: f64, a: f64| {
        let g = if s <= a {
            s * s * (3.0 * a - s)
        } else {
            a * a * (3.0 * s - a)
        };
        (p * s * s * (3.0 * l - s) - f * g) / (6.0 * ei)
    };
    let dw = |s: f64, f: f64, a: f64| {
        let g = if s <= a {
            6.0 * a * s - 3.0 * s * s
        } else {
            3.0 * a * a
        };
        (p * (6.0 * l * s - 3.0 * s * s) - f * g) / (6.0 * ei)
    };
    let residual = |v: &DVector<f64>| {
        let (f, a) = (v[0], v[1]);
        let u = a - zc;
        let root = (rho * rho - u * u).sqrt();
        DVector::from_vec(vec![(w(a, f, a) - (xc - root)) / l, dw(a, f, a) - u / root])
    };
    let start = DVector::from_vec(vec![0.5 * p, zc]);
    let h = DVector::from_vec(vec![1e-7 * p.max(1e-300), 1e-7 * l]);
    let v = newton(residual, start, &h, 1e-14, "linear point contact")?;
    Ok((v[1], v[0]))
}

/// The state at s* and at the tip for the unknowns (m0, s*, F, φ), with the shape sampled
/// at `samples` + 1 arc lengths when asked.
fn shoot(setup: &Setup, v: &DVector<f64>, samples: usize) -> (Planar, Planar, Vec<Vector3<f64>>) {
    let (m0, s_star, f, phi) = (v[0], v[1], v[2], v[3]);
    let (l, ei, p) = (setup.length, setup.ei, setup.force_x);
    let (nx, nz) = (phi.cos(), phi.sin());
    let before = (p + f * nx, f * nz);
    let mut shape = Vec::new();
    if samples == 0 {
        let at = integrate(
            Planar::clamp(m0),
            ei,
            before,
            (0.0, 0.0),
            (0.0, s_star),
            steps_for(s_star, l),
            None,
        );
        let tip = integrate(
            at,
            ei,
            (p, 0.0),
            (0.0, 0.0),
            (s_star, l),
            steps_for(l - s_star, l),
            None,
        );
        return (at, tip, shape);
    }
    // sampled: one integration per sample interval, the contact inside its interval
    let mut y = Planar::clamp(m0);
    let mut at = y;
    shape.push(Vector3::new(0.0, 0.0, 0.0));
    for k in 0..samples {
        let (s0, s1) = (
            l * k as f64 / samples as f64,
            l * (k + 1) as f64 / samples as f64,
        );
        if s0 < s_star && s_star <= s1 {
            at = integrate(
                y,
                ei,
                before,
                (0.0, 0.0),
                (s0, s_star),
                steps_for(s_star - s0, l),
                None,
            );
            y = integrate(
                at,
                ei,
                (p, 0.0),
                (0.0, 0.0),
                (s_star, s1),
                steps_for(s1 - s_star, l),
                None,
            );
        } else {
            let n = if s1 <= s_star { before } else { (p, 0.0) };
            y = integrate(y, ei, n, (0.0, 0.0), (s0, s1), steps_for(s1 - s0, l), None);
        }
        shape.push(Vector3::new(y.x, 0.0, y.z));
    }
    (at, y, shape)
}

/// The point contact of `setup`, its shape sampled at `samples` + 1 points.
pub fn point_contact(setup: &Setup, samples: usize) -> RefResult<PointContact> {
    if !(setup.center_x > setup.rho && setup.rho > 0.0 && setup.force_x > 0.0) {
        return Err(ReferenceError::InvalidInput(
            "the cylinder must clear the straight rod (x_c > ρ > 0) and P > 0",
        ));
    }
    let (l, ei, p) = (setup.length, setup.ei, setup.force_x);
    let (a, f) = linear(setup)?;
    let residual = |v: &DVector<f64>| {
        let (at, tip, _) = shoot(setup, v, 0);
        let (nx, nz) = (v[3].cos(), v[3].sin());
        DVector::from_vec(vec![
            (at.x - (setup.center_x + setup.rho * nx)) / l,
            (at.z - (setup.center_z + setup.rho * nz)) / l,
            at.theta.sin() * nx + at.theta.cos() * nz,
            tip.m * l / ei,
        ])
    };
    // linear start: clamp moment P L − F a, normal −e_x
    let start = DVector::from_vec(vec![p * l - f * a, a, f, std::f64::consts::PI]);
    let h = DVector::from_vec(vec![1e-7 * ei / l, 1e-7 * l, 1e-7 * ei / (l * l), 1e-7]);
    let v = newton(residual, start, &h, 1e-13, "point contact")?;
    let (at, tip, shape) = shoot(setup, &v, samples);
    if v[2] < 0.0 {
        return Err(ReferenceError::InvalidInput(
            "the cylinder would have to pull the rod",
        ));
    }
    Ok(PointContact {
        arc_length: v[1],
        force: Vector3::new(v[2] * v[3].cos(), 0.0, v[2] * v[3].sin()),
        point: Vector3::new(at.x, 0.0, at.z),
        tip: (Vector3::new(tip.x, 0.0, tip.z), tip.theta),
        base_moment: -v[0],
        shape,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(p: f64) -> Setup {
        Setup {
            length: 1.0,
            ei: 1.0,
            force_x: p,
            center_x: 0.3,
            center_z: 0.5,
            rho: 0.25,
        }
    }

    #[test]
    fn small_loads_match_beam_theory() {
        // A cylinder 0.05 m from the straight rod; beam theory's error is O(w'²) ≈ 1e-2
        // relative in the force and the location.
        let s = Setup {
            center_x: 0.255,
            ..setup(0.6)
        };
        let (a, f) = linear(&s).expect("linear");
        let exact = point_contact(&s, 0).expect("shooting");
        assert!(
            (exact.arc_length - a).abs() < 2e-2 * a,
            "{} vs {a}",
            exact.arc_length
        );
        assert!(
            (exact.force.norm() - f).abs() < 2e-2 * f,
            "{} vs {f}",
            exact.force.norm()
        );
        let s_tiny = Setup {
            center_x: 0.2501,
            force_x: 2e-3,
            ..s
        };
        let (a, f) = linear(&s_tiny).expect("linear");
        let exact = point_contact(&s_tiny, 0).expect("shooting");
        assert!((exact.arc_length - a).abs() < 1e-4 * a);
        assert!((exact.force.norm() - f).abs() < 1e-4 * f);
    }

    #[test]
    fn the_solution_balances_and_stays_outside_the_cylinder() {
        let s = setup(4.0);
        let c = point_contact(&s, 200).expect("shooting");
        // moments about the clamp: M_base + z_tip P + (p* × F)_y = 0
        let (tip, _) = c.tip;
        let cross = c.point.z * c.force.x - c.point.x * c.force.z;
        let residual = c.base_moment + tip.z * s.force_x + cross;
        assert!(residual.abs() < 1e-9, "moment balance off by {residual}");
        assert!(
            c.force.x < 0.0 && c.arc_length > 0.2 && c.arc_length < 0.8,
            "{c:?}"
        );
        for p in &c.shape {
            let d = ((p.x - s.center_x).powi(2) + (p.z - s.center_z).powi(2)).sqrt();
            assert!(d >= s.rho - 1e-9, "penetrates at {p:?}");
        }
    }
}
