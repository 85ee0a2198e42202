//! Carlson and Legendre elliptic integrals against published values, the AGM and quadrature.

use super::rel;
use crate::elliptic::{
    carlson_rd, carlson_rf, carlson_rf_minus_one, complete_agm, complete_carlson, ellip_e, ellip_f,
};
use std::f64::consts::{FRAC_PI_2, PI};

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
