//! The elliptic-integral elastica against Kirchhoff shooting, series, tables and statics.

use super::{rel, EI, GJ, L};
use crate::elastica::cantilever_tip_force;
use crate::kirchhoff::{self, Rod};
use crate::{rot_y, rotation_distance};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI};

/// Kirchhoff shooting for a planar tip force `|F| = α EI/L²` at angle `β` from `+z`.
fn kirchhoff_planar(alpha: f64, beta: f64) -> kirchhoff::KirchhoffSolution {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let p = alpha * EI / (L * L);
    let f = Vector3::new(p * beta.sin(), 0.0, p * beta.cos());
    kirchhoff::solve_load(&rod, &f, &Vector3::zeros(), &Vector3::zeros()).unwrap()
}

fn check_elastica_vs_kirchhoff(alpha: f64) {
    for beta in [FRAC_PI_2, 0.75 * PI] {
        let p = alpha * EI / (L * L);
        let el = cantilever_tip_force(L, EI, p * beta.sin(), p * beta.cos()).unwrap();
        let ki = kirchhoff_planar(alpha, beta);
        let dp = (el.position - ki.tip_position).norm() / L;
        let dr = rotation_distance(&rot_y(el.angle), &ki.tip_rotation);
        println!(
            "alpha {alpha} beta {:.0} deg: tip {:?} angle {:.6} deg | |dp|/L {dp:.1e} dR {dr:.1e} \
             (Richardson est {:.1e}, residual {:.1e})",
            beta.to_degrees(),
            el.position.as_slice(),
            el.angle.to_degrees(),
            ki.error_estimate / L,
            ki.residual
        );
        assert!(dp < 1e-9, "position mismatch {dp:e}");
        assert!(dr < 1e-9, "rotation mismatch {dr:e}");
    }
}

#[test]
fn elastica_matches_kirchhoff_shooting_at_alpha_0_5() {
    check_elastica_vs_kirchhoff(0.5);
}

#[test]
fn elastica_matches_kirchhoff_shooting_at_alpha_2() {
    check_elastica_vs_kirchhoff(2.0);
}

#[test]
fn elastica_matches_kirchhoff_shooting_at_alpha_10() {
    check_elastica_vs_kirchhoff(10.0);
}

#[test]
fn elastica_matches_kirchhoff_shooting_at_alpha_50() {
    check_elastica_vs_kirchhoff(50.0);
}

#[test]
fn elastica_matches_kirchhoff_shooting_at_range_ends_alpha_0_01_and_100() {
    for alpha in [0.01, 100.0] {
        let p = alpha * EI / (L * L);
        let el = cantilever_tip_force(L, EI, p, 0.0).unwrap();
        let ki = kirchhoff_planar(alpha, FRAC_PI_2);
        let dp = (el.position - ki.tip_position).norm() / L;
        let dr = rotation_distance(&rot_y(el.angle), &ki.tip_rotation);
        println!("alpha {alpha} perpendicular: |dp|/L {dp:.1e} dR {dr:.1e}");
        assert!(dp < 1e-9 && dr < 1e-9);
    }
}

#[test]
fn elastica_small_load_matches_beam_theory_series() {
    // Perturbation series of EI θ'' = −P cos θ in α = PL²/EI (θ = αθ₁ + α³θ₃,
    // θ₁ = σ − σ²/2, θ₃'' = θ₁²/2, θ₃(0) = θ₃'(1) = 0, σ = s/L):
    //   x/L = α/3 − 4α³/105,   θ_L = α/2 − 11α³/240,   (L − z)/L = α²/15 + O(α⁴).
    // The leading terms are the linear-beam results δ = FL³/3EI, θ = FL²/2EI.
    // At α = 1e-4 the omitted terms are O(α⁵), i.e. 1e-16 relative, so x and
    // θ_L are checked to 1e-13 (round-off only; the small-load form of `a` in
    // the elastica module avoids the cancellation in L − 2√(EI/P)(E − E₀)).
    // Against the purely linear values the relative deviation must be the
    // O(α²) ≈ 1e-9 nonlinear correction, far inside the customary 1e-3.
    // The shortening is returned only through z, so L − z cancels ~9 digits
    // (≈ 7e-10 L remains): 1e-5 relative.
    for alpha in [1e-4_f64, 1e-6] {
        let p = alpha * EI / (L * L);
        let el = cantilever_tip_force(L, EI, p, 0.0).unwrap();
        let x_series = L * (alpha / 3.0 - 4.0 * alpha.powi(3) / 105.0);
        let th_series = alpha / 2.0 - 11.0 * alpha.powi(3) / 240.0;
        let (ex, et) = (rel(el.position.x, x_series), rel(el.angle, th_series));
        let x_lin = p * L.powi(3) / (3.0 * EI);
        let lin = rel(el.position.x, x_lin).max(rel(el.angle, 0.5 * alpha));
        println!(
            "alpha {alpha:e}: rel err vs series x {ex:.1e}, angle {et:.1e}; vs linear {lin:.1e}"
        );
        assert!(ex < 1e-13 && et < 1e-13);
        assert!(lin < 1e-3 && lin < 0.2 * alpha * alpha);
    }
    let alpha: f64 = 1e-4;
    let el = cantilever_tip_force(L, EI, alpha * EI / (L * L), 0.0).unwrap();
    let es = rel(L - el.position.z, alpha * alpha * L / 15.0);
    println!("alpha 1e-4: shortening rel err {es:.1e}");
    assert!(es < 1e-5);
}

#[test]
fn elastica_alpha_1_matches_tabulated_large_deflection_values() {
    // PL²/EI = 1, perpendicular load.  Tabulated large-deflection values
    // (Bisshopp & Drucker, Q. Appl. Math. 3 (1945) 272; five-digit tables in
    // Mattiasson, Int. J. Numer. Meth. Eng. 17 (1981) 145): tip deflection
    // δ/L = 0.30172, axial shortening u/L = 0.05643, tip angle 0.46135 rad.
    // (These were quoted from memory; a shortening of "0.0566" sometimes
    // quoted is not consistent with either method here.)  The Kirchhoff
    // shooting solve is checked at the same load so the test does not rest on
    // the table alone.
    let el = cantilever_tip_force(1.0, 1.0, 1.0, 0.0).unwrap();
    let (delta, shortening) = (el.position.x, 1.0 - el.position.z);
    println!(
        "alpha 1: x/L {delta:.6}, shortening {shortening:.6}, tip angle {:.6} rad",
        el.angle
    );
    assert!((delta - 0.30172).abs() < 5e-6);
    assert!((shortening - 0.05643).abs() < 5e-6);
    assert!((el.angle - 0.46135).abs() < 5e-6);
    let ki = kirchhoff_planar(1.0, FRAC_PI_2);
    let el_l = cantilever_tip_force(L, EI, EI / (L * L), 0.0).unwrap();
    assert!((ki.tip_position - el_l.position).norm() < 1e-12 * L);
    assert!(rel(el_l.position.x / L, delta) < 1e-13);
}

#[test]
fn elastica_solves_documented_ranges_with_monotone_tip_angle() {
    // Perpendicular α ∈ [0.01, 100] and 135° α ∈ [0.5, 50] (log-spaced), plus
    // other inclinations: the solve succeeds, the tip angle grows with the load
    // and stays below the force angle β (inflection-free branch), the rod end
    // stays within reach, and the base-moment identity of the first integral,
    // EI θ'(0) = √(2 P EI (cos χ₀ − cos χ_L)), agrees with statics
    // m_y(0) = z F_x − x F_z (an identity not used by the solver).
    for (beta_deg, lo, hi) in [
        (90.0_f64, 0.01_f64, 100.0_f64),
        (135.0, 0.5, 50.0),
        (30.0, 0.01, 100.0),
        (170.0, 0.5, 50.0),
    ] {
        let beta = beta_deg.to_radians();
        let mut last = 0.0;
        let mut worst: f64 = 0.0;
        for i in 0..=40 {
            let alpha = lo * (hi / lo).powf(i as f64 / 40.0);
            let p = alpha * EI / (L * L);
            let (fx, fz) = (p * beta.sin(), p * beta.cos());
            let el = cantilever_tip_force(L, EI, fx, fz).unwrap();
            assert!(el.angle > last && el.angle < beta);
            assert!(el.position.norm() <= L * (1.0 + 1e-15));
            last = el.angle;
            let chi0 = PI - beta;
            let chil = chi0 + el.angle;
            let m_first_integral = (2.0 * p * EI * (chi0.cos() - chil.cos())).sqrt();
            let m_statics = el.position.z * fx - el.position.x * fz;
            worst = worst.max((m_first_integral - m_statics).abs() / (p * L));
        }
        println!("beta {beta_deg} deg: final tip angle {:.4} deg, worst base-moment identity {worst:.1e}", last.to_degrees());
        assert!(worst < 1e-12);
    }
}

#[test]
fn elastica_tip_rotation_exceeds_right_angle_for_135_degree_load() {
    // β = 135°: the tip tangent turns past 90° (towards the force) while the
    // inflection-free branch keeps θ_L < β; cross-checked against Kirchhoff at
    // α = 10 (121.9°) and α = 50 (134.7°) above.
    let beta = 0.75 * PI;
    let angle = |alpha: f64| {
        let p = alpha * EI / (L * L);
        cantilever_tip_force(L, EI, p * beta.sin(), p * beta.cos())
            .unwrap()
            .angle
    };
    println!(
        "135 deg: tip angle at alpha 0.5 / 3 / 10 / 50: {:.3} / {:.3} / {:.3} / {:.3} deg",
        angle(0.5).to_degrees(),
        angle(3.0).to_degrees(),
        angle(10.0).to_degrees(),
        angle(50.0).to_degrees()
    );
    assert!(angle(0.5) < FRAC_PI_2);
    assert!(angle(10.0) > FRAC_PI_2 && angle(50.0) > FRAC_PI_2 && angle(50.0) < beta);
}

#[test]
fn elastica_special_cases_mirror_straight_and_euler_buckling() {
    let p = 3.0 * EI / (L * L);
    let a = cantilever_tip_force(L, EI, p, -0.5 * p).unwrap();
    let b = cantilever_tip_force(L, EI, -p, -0.5 * p).unwrap();
    assert_eq!(a.position.x, -b.position.x);
    assert_eq!(a.position.z, b.position.z);
    assert_eq!(a.angle, -b.angle);
    let straight = Vector3::new(0.0, 0.0, L);
    assert_eq!(
        cantilever_tip_force(L, EI, 0.0, 0.0).unwrap().position,
        straight
    );
    assert_eq!(
        cantilever_tip_force(L, EI, 0.0, p).unwrap().position,
        straight
    );
    // Below the Euler load π²EI/(4L²) the straight rod is the only equilibrium.
    assert_eq!(
        cantilever_tip_force(L, EI, 0.0, -2.0 * EI / (L * L))
            .unwrap()
            .position,
        straight
    );
    assert!(cantilever_tip_force(L, EI, 0.0, -2.5 * EI / (L * L)).is_err());
    assert!(cantilever_tip_force(-L, EI, p, 0.0).is_err());
    assert!(cantilever_tip_force(L, EI, f64::NAN, 0.0).is_err());
}
