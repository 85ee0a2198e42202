//! Self-check of the independent reference solutions in `tests/reference/`.
//!
//! Every reference is checked against at least one *different* method:
//! elliptic integrals against published values, the AGM and quadrature; the
//! elliptic-integral elastica, the helix and the circle against the numerical
//! Kirchhoff shooting solver; the fixed–guided closed form against a Kirchhoff
//! solve with guided end conditions; and everything against textbook limits.
//! Measured agreements are printed with `--nocapture`.

#[path = "reference/mod.rs"]
mod reference;

use nalgebra::{Rotation3, Vector3};
use reference::elastica::{cantilever_tip_force, pure_moment_circle};
use reference::elliptic::{
    carlson_rd, carlson_rf, carlson_rf_minus_one, complete_agm, complete_carlson, ellip_e, ellip_f,
};
use reference::guided::{fixed_guided, fixed_guided_through};
use reference::helix::{one_and_a_half_turn_moment, pure_couple};
use reference::kirchhoff::{self, Rod, ShootOptions};
use reference::{rot_y, rotation_distance};
use std::f64::consts::{FRAC_PI_2, PI};

const L: f64 = 0.7;
const EI: f64 = 3.2;
const GJ: f64 = 2.4;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Composite Gauss–Legendre quadrature (20 nodes per panel); nodes by Newton
/// iteration on the Legendre recurrence.
fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const N: usize = 20;
    let mut nodes = [(0.0, 0.0); N];
    for (i, node) in nodes.iter_mut().enumerate() {
        let mut x = (PI * (i as f64 + 0.75) / (N as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for n in 2..=N {
                let p2 = ((2 * n - 1) as f64 * x * p1 - (n - 1) as f64 * p0) / n as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = N as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        *node = (x, 2.0 / ((1.0 - x * x) * dp * dp));
    }
    let h = (b - a) / panels as f64;
    (0..panels)
        .map(|p| {
            let mid = a + (p as f64 + 0.5) * h;
            nodes
                .iter()
                .map(|(x, w)| w * f(mid + 0.5 * h * x))
                .sum::<f64>()
                * 0.5
                * h
        })
        .sum()
}

#[test]
fn carlson_integrals_match_carlson_1995_test_values() {
    // Carlson (1995), Numer. Algorithms 10, table of test values (14 digits);
    // R_F(0,1,2) is half the lemniscate constant ϖ = 2.622 057 554 292 119 810 46.
    let cases = [
        (carlson_rf(1.0, 2.0, 0.0), 1.311_028_777_146_059_9),
        (carlson_rf(2.0, 3.0, 4.0), 0.584_082_841_677_15),
        (carlson_rd(0.0, 2.0, 1.0), 1.797_210_352_103_4),
        (carlson_rd(2.0, 3.0, 4.0), 0.165_105_272_942_61),
    ];
    for (got, want) in cases {
        println!(
            "carlson: got {got:.16} want {want} rel {:.1e}",
            rel(got, want)
        );
        assert!(rel(got, want) < 1e-13);
    }
}

#[test]
fn complete_elliptic_integrals_agree_between_carlson_and_agm() {
    // K(m=1/2), E(m=1/2) (Abramowitz & Stegun table 17.1).
    let (k, e) = complete_carlson(0.5f64.sqrt());
    assert!(rel(k, 1.854_074_677_301_372) < 1e-15 && rel(e, 1.350_643_881_047_675_5) < 1e-15);
    let mut worst: f64 = 0.0;
    for &kp in &[1.0f64, 0.9, 0.5, 0.1, 1e-3, 1e-6] {
        let (kc, ec) = complete_carlson(kp);
        let (ka, ea) = complete_agm(kp);
        worst = worst.max(rel(kc, ka)).max(rel(ec, ea));
    }
    println!("complete K, E: Carlson vs AGM worst rel {worst:.1e}");
    assert!(worst < 1e-14);
}

#[test]
fn carlson_rf_minus_one_matches_closed_forms_near_one() {
    // R_F(1, 1−u, 1−u) = R_C(1, 1−u) = atanh(√u)/√u and
    // R_F(1−u, 1, 1) = R_C(1−u, 1) = asin(√u)/√u, minus one, by their series
    // u/3 + u²/5 + u³/7 + … and u/6 + 3u²/40 + 5u³/112 + … .
    let mut worst: f64 = 0.0;
    for u in [1e-12_f64, 1e-8, 1e-5, 9e-4] {
        let atanh_series: f64 = (1..12).map(|n| u.powi(n) / (2 * n + 1) as f64).sum();
        // asin(x)/x = Σ a_n x^{2n}, a_n/a_{n−1} = (2n−1)²/(2n(2n+1)).
        let (mut a_n, mut asin_series) = (1.0, 0.0);
        for n in 1..12 {
            a_n *= ((2 * n - 1) * (2 * n - 1)) as f64 / ((2 * n) * (2 * n + 1)) as f64;
            asin_series += a_n * u.powi(n);
        }
        worst = worst
            .max(rel(carlson_rf_minus_one(u, u), atanh_series))
            .max(rel(carlson_rf_minus_one(u, 0.0), asin_series));
    }
    // Continuity with the direct evaluation at the switch-over point.
    let (u, v) = (1e-3, 0.4e-3);
    let jump = rel(
        carlson_rf_minus_one(u * (1.0 - 1e-12), v),
        carlson_rf(1.0 - u, 1.0 - v, 1.0) - 1.0,
    );
    println!("R_F - 1 near one: worst rel {worst:.1e}, switch-over {jump:.1e}");
    assert!(worst < 1e-14 && jump < 1e-11);
}

#[test]
fn incomplete_elliptic_integrals_match_quadrature() {
    let mut worst: f64 = 0.0;
    for &k in &[0.0, 0.3, 0.75, 0.95, 0.999] {
        for &phi in &[0.1, 0.7, 1.2, 1.5, FRAC_PI_2] {
            let delta = |t: f64| (1.0 - k * k * t.sin().powi(2)).sqrt();
            let fq = gauss_legendre(|t| 1.0 / delta(t), 0.0, phi, 64);
            let eq = gauss_legendre(delta, 0.0, phi, 64);
            worst = worst
                .max(rel(ellip_f(phi, k), fq))
                .max(rel(ellip_e(phi, k), eq));
        }
    }
    println!("incomplete F, E vs Gauss-Legendre worst rel {worst:.1e}");
    assert!(worst < 1e-14);
}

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

#[test]
fn circle_closed_form_matches_kirchhoff_and_helix_for_half_and_full_turn() {
    // Pure moment M_y: half circle (φ = π → tip (2ρ, 0, 0), angle π) and full
    // circle (φ = 2π → tip back at the clamp, frame = identity).
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    for phi in [PI, 2.0 * PI] {
        let m = phi * EI / L;
        let c = pure_moment_circle(L, EI, m).unwrap();
        let rho = EI / m;
        let textbook = Vector3::new(rho * (1.0 - phi.cos()), 0.0, rho * phi.sin());
        let ki = kirchhoff::solve_load(
            &rod,
            &Vector3::zeros(),
            &Vector3::new(0.0, m, 0.0),
            &Vector3::zeros(),
        )
        .unwrap();
        let hx = pure_couple(L, EI, GJ, Vector3::new(0.0, m, 0.0)).unwrap();
        let dk = (c.position - ki.tip_position).norm() / L;
        let dr = rotation_distance(&rot_y(c.angle), &ki.tip_rotation);
        let dh = (c.position - hx.position).norm() / L;
        println!("circle phi {phi:.4}: tip {:?}; vs textbook {:.1e}, Kirchhoff |dp|/L {dk:.1e} dR {dr:.1e}, helix {dh:.1e}",
            c.position.as_slice(), (c.position - textbook).norm() / L);
        assert!((c.position - textbook).norm() < 1e-15 * L);
        assert!(dk < 1e-9 && dr < 1e-9 && dh < 1e-14);
        assert!(rotation_distance(&rot_y(c.angle), &hx.rotation) < 1e-14);
    }
    // M → 0 (Taylor branch) is continuous with the closed form.
    let tiny = pure_moment_circle(L, EI, 1e-7).unwrap();
    let phi = 1e-7 * L / EI;
    assert!(rel(tiny.position.x, L * phi / 2.0) < 1e-12 && tiny.position.z < L);
    assert_eq!(
        pure_moment_circle(L, EI, 0.0).unwrap().position,
        Vector3::new(0.0, 0.0, L)
    );
}

#[test]
fn helix_one_and_a_half_turns_matches_kirchhoff_shooting() {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let m = one_and_a_half_turn_moment(L, EI, GJ);
    let hx = pure_couple(L, EI, GJ, m).unwrap();
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &m, &Vector3::zeros()).unwrap();
    let dp = (hx.position - ki.tip_position).norm() / L;
    let dr = rotation_distance(&hx.rotation, &ki.tip_rotation);
    // Geometry: after 1.5 turns the tip sits diametrically opposite the start
    // on the helix cylinder (2r along +x) and L cos ϑ = L/2 up the axis.
    let geometric = hx.axis * (0.5 * L) + Vector3::x() * (2.0 * hx.radius);
    println!("1.5-turn helix: tip {:?}, radius {:.5}, pitch {:.5}; Kirchhoff |dp|/L {dp:.1e} dR {dr:.1e} (est {:.1e}); geometry {:.1e}",
        hx.position.as_slice(), hx.radius, hx.pitch, ki.error_estimate / L, (hx.position - geometric).norm() / L);
    assert!(dp < 1e-9 && dr < 1e-9);
    assert!((hx.position - geometric).norm() < 1e-14 * L);
    assert!(rel(hx.pitch, L / 3.0) < 1e-14 && m.z > 0.0);
}

#[test]
fn helix_general_couple_matches_kirchhoff_shooting() {
    // Arbitrary 3D couple and GJ ≠ EI: twist enters only the tip frame's roll.
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let m = Vector3::new(0.9, -2.3, 1.7) * (EI / L);
    let hx = pure_couple(L, EI, GJ, m).unwrap();
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &m, &Vector3::zeros()).unwrap();
    let dp = (hx.position - ki.tip_position).norm() / L;
    let dr = rotation_distance(&hx.rotation, &ki.tip_rotation);
    println!("general couple: Kirchhoff |dp|/L {dp:.1e} dR {dr:.1e}");
    assert!(dp < 1e-9 && dr < 1e-9);
    // Changing GJ leaves the centreline unchanged but rolls the tip frame.
    let hx2 = pure_couple(L, EI, 0.5 * GJ, m).unwrap();
    assert!((hx2.position - hx.position).norm() < 1e-15 * L);
    assert!(rotation_distance(&hx2.rotation, &hx.rotation) > 0.1);
}

#[test]
fn fixed_guided_closed_form_matches_kirchhoff_guided_shooting() {
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    for ratio in [0.05, 0.3, 0.6, -0.45] {
        let d = ratio * L;
        let g = fixed_guided(L, EI, d).unwrap();
        let ki = kirchhoff::solve_fixed_guided(&rod, d, &ShootOptions::default()).unwrap();
        let fs = EI / (L * L);
        let ms = EI / L;
        let errs = [
            (g.lateral_force - ki.tip_force.x).abs() / fs,
            (g.moment - ki.tip_moment.y).abs() / ms,
            (g.moment - ki.base_moment.y).abs() / ms,
            (g.z_end - ki.tip_position.z).abs() / L,
            (d - ki.tip_position.x).abs() / L,
            ki.tip_force.z.abs() / fs,
            rotation_distance(&ki.tip_rotation, &Rotation3::identity()),
        ];
        let worst = errs.iter().cloned().fold(0.0, f64::max);
        println!("guided d/L {ratio}: P L²/EI {:.6}, M L/EI {:.6}, z_end/L {:.6}; worst mismatch {worst:.1e}",
            g.lateral_force / fs, g.moment / ms, g.z_end / L);
        assert!(worst < 1e-9, "{errs:?}");
    }
}

#[test]
fn fixed_guided_small_offset_matches_linear_theory() {
    // d = 1e-4 L: P = 12 EI d/L³, M = −6 EI d/L², shortening O(d²/L).
    // Nonlinear corrections are relatively O((d/L)²) = 1e-8.
    let d = 1e-4 * L;
    let g = fixed_guided(L, EI, d).unwrap();
    let (ep, em) = (
        rel(g.lateral_force, 12.0 * EI * d / L.powi(3)),
        rel(g.moment, -6.0 * EI * d / (L * L)),
    );
    println!("guided linear limit: rel err P {ep:.1e}, M {em:.1e}");
    assert!(ep < 1e-6 && em < 1e-6 && g.z_end < L);
    // Tiny offsets stay accurate (perpendicular small-load path).
    let d = 1e-9 * L;
    let g = fixed_guided(L, EI, d).unwrap();
    assert!(rel(g.lateral_force, 12.0 * EI * d / L.powi(3)) < 1e-12);
    let t = fixed_guided_through(EI, d, g.z_end).unwrap();
    assert!(rel(t.effective_length, L) < 1e-13);
    assert_eq!(fixed_guided(L, EI, 0.0).unwrap().lateral_force, 0.0);
    assert!(fixed_guided(L, EI, 1.2 * L).is_err());
}

#[test]
fn fixed_guided_through_recovers_effective_length() {
    for ratio in [1e-3, 0.2, 0.5, 0.8, -0.3] {
        let d = ratio * L;
        let g = fixed_guided(L, EI, d).unwrap();
        let t = fixed_guided_through(EI, d, g.z_end).unwrap();
        let (el, ep) = (
            rel(t.effective_length, L),
            rel(t.lateral_force, g.lateral_force),
        );
        println!(
            "guided-through d/L {ratio}: z_g/L {:.6}, rel err length {el:.1e}, force {ep:.1e}",
            g.z_end / L
        );
        assert!(el < 1e-11 && ep < 1e-10 && rel(t.moment, g.moment) < 1e-10);
    }
    assert!(fixed_guided_through(EI, 0.1, -0.2).is_err());
}

#[test]
fn kirchhoff_base_reaction_balances_applied_loads() {
    // Anisotropic rod, 3D tip force and moment, gravity-like distributed force:
    // Σ F = −n(0) + f + qL = 0 and Σ M_0 = −m(0) + p_L × f + M + (∫p ds) × q = 0.
    let rod = Rod::new(L, 2.1, EI, GJ).unwrap();
    let f = Vector3::new(1.5, -2.0, 0.7) * (EI / (L * L));
    let m = Vector3::new(0.3, -0.5, 0.8) * (EI / L);
    let q = Vector3::new(0.0, 0.4, -1.2) * (EI / L.powi(3));
    let ki = kirchhoff::solve_load(&rod, &f, &m, &q).unwrap();
    let sum_f = ki.base_force + f + q * L;
    let sum_m = ki.base_moment + ki.tip_position.cross(&f) + m + ki.first_moment.cross(&q);
    println!(
        "statics: |ΣF| L²/EI {:.1e}, |ΣM| L/EI {:.1e}, tip {:?}",
        sum_f.norm() * L * L / EI,
        sum_m.norm() * L / EI,
        ki.tip_position.as_slice()
    );
    assert!(sum_f.norm() < 1e-12 * EI / (L * L));
    assert!(sum_m.norm() < 1e-11 * EI / L);
    assert!((ki.tip_force - f).norm() < 1e-12 * EI / (L * L));
    assert!((ki.tip_moment - m).norm() < 1e-12 * EI / L);
}

#[test]
fn kirchhoff_small_loads_match_linear_beam_theory_and_axis_convention() {
    // EI_xx governs bending in y (rotation about body x), EI_yy bending in x.
    // Uniform load: w = q L⁴/(8 EI); tip force: w = F L³/(3 EI); torque:
    // twist = T L/GJ.  Load level 1e-5 → nonlinear corrections ~1e-10.
    let (eixx, eiyy) = (1.3, 4.1);
    let rod = Rod::new(L, eixx, eiyy, GJ).unwrap();
    let eps = 1e-5;
    let q = Vector3::new(eps * eiyy / L.powi(3), eps * eixx / L.powi(3), 0.0);
    let ki = kirchhoff::solve_load(&rod, &Vector3::zeros(), &Vector3::zeros(), &q).unwrap();
    let (ex, ey) = (
        rel(ki.tip_position.x, eps * L / 8.0),
        rel(ki.tip_position.y, eps * L / 8.0),
    );
    let f = Vector3::new(0.0, eps * eixx / (L * L), 0.0);
    let kf = kirchhoff::solve_load(&rod, &f, &Vector3::zeros(), &Vector3::zeros()).unwrap();
    let ef = rel(kf.tip_position.y, eps * L / 3.0);
    let t = Vector3::new(0.0, 0.0, 0.3 * GJ / L);
    let kt = kirchhoff::solve_load(&rod, &Vector3::zeros(), &t, &Vector3::zeros()).unwrap();
    let et = (kt.tip_rotation.matrix()
        - Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3).matrix())
    .abs()
    .max();
    println!(
        "linear Kirchhoff: rel err q_x {ex:.1e}, q_y {ey:.1e}, F_y {ef:.1e}; torsion {et:.1e}"
    );
    assert!(ex < 1e-8 && ey < 1e-8 && ef < 1e-8 && et < 1e-12);
}

#[test]
fn kirchhoff_solution_is_resolution_independent() {
    // Same large inclined load at two resolutions and with simple vs multiple
    // shooting: agreement bounds the discretisation error of the reference.
    let rod = Rod::isotropic(L, EI, GJ).unwrap();
    let p = 30.0 * EI / (L * L);
    let beta: f64 = 2.2;
    let f = Vector3::new(p * beta.sin(), 0.3 * p, p * beta.cos());
    let m = Vector3::new(0.2, 0.1, -0.4) * (EI / L);
    let a = kirchhoff::solve_load(&rod, &f, &m, &Vector3::zeros()).unwrap();
    let fine = ShootOptions {
        steps: 8192,
        segments: 16,
        ..Default::default()
    };
    let b = kirchhoff::solve_load_with(&rod, &f, &m, &Vector3::zeros(), &fine).unwrap();
    let dp = (a.tip_position - b.tip_position).norm() / L;
    let dr = rotation_distance(&a.tip_rotation, &b.tip_rotation);
    println!(
        "resolution: |dp|/L {dp:.1e}, dR {dr:.1e}, estimates {:.1e} / {:.1e}",
        a.error_estimate / L,
        b.error_estimate / L
    );
    assert!(dp < 1e-12 && dr < 1e-12);
}
