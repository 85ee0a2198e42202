//! The second variation of the clamped arc against closed forms: the straight rod's exact
//! discrete spectrum, and the critical angle of one full turn.

use crate::second_variation::{arc_out_of_plane_lowest, critical_arc_angle};
use std::f64::consts::PI;

/// At Θ = 0 the functional is ½∫EI a'² + GJ c'² with a, c clamped at both ends and
/// ∫a = 0. Linear elements of size h give (1/h)·tridiag(−1, 2, −1) per field, whose
/// eigenvalues are exactly (2/h)(1 − cos(jπ/N)) with eigenvectors sin(jπi/N). The constraint
/// removes the odd j of a (their sum is not zero) and keeps the even ones (the continuum's
/// constrained symmetric mode, tan(x/2) = x/2 at x = 8.99, lies above j = 2's 2π), so the
/// lowest is min(GJ (2/h)(1 − cos(π/N)), EI (2/h)(1 − cos(2π/N))): twist when GJ < 4EI,
/// otherwise the antisymmetric out-of-plane bend. Exact, so to rounding.
#[test]
fn straight_rod_spectrum_is_the_tridiagonal_closed_form() {
    let (length, ei) = (0.7, 3.2);
    for gj in [0.5 * ei, 10.0 * ei] {
        for elements in [8, 40] {
            let h = length / elements as f64;
            let twist = gj * (2.0 / h) * (1.0 - (PI / elements as f64).cos());
            let bend = ei * (2.0 / h) * (1.0 - (2.0 * PI / elements as f64).cos());
            let exact = twist.min(bend);
            let lowest = arc_out_of_plane_lowest(0.0, length, ei, gj, elements).unwrap();
            assert!(
                (lowest - exact).abs() < 1e-10 * exact,
                "GJ/EI {}, N {elements}: {lowest} against {exact}",
                gj / ei
            );
        }
    }
}

/// The clamped circular arc under its end moment loses out-of-plane stability at one full
/// turn, Θ_c = 2π, whatever GJ/EI: the closed ring can turn about its tangent at the clamp
/// at no cost to second order. The finite elements converge to it as 1/N², so the error at
/// 2N is a quarter of that at N (to 20 %), and at N = 60 below 2e-3 of a turn.
#[test]
fn clamped_arc_loses_stability_at_one_full_turn() {
    let (length, ei) = (0.7, 3.2);
    for ratio in [0.3, 0.768, 2.0] {
        let gj = ratio * ei;
        let error = |elements: usize| {
            critical_arc_angle(length, ei, gj, elements, PI, 3.0 * PI).unwrap() / (2.0 * PI) - 1.0
        };
        let (coarse, fine) = (error(30), error(60));
        println!("GJ/EI {ratio}: Θ_c/2π − 1 = {coarse:.3e} at N = 30, {fine:.3e} at N = 60");
        assert!(
            (coarse / fine - 4.0).abs() < 0.8,
            "GJ/EI {ratio}: errors {coarse:.2e} at N = 30 and {fine:.2e} at 60"
        );
        assert!(fine.abs() < 2e-3, "GJ/EI {ratio}: {fine:.2e}");
    }
}

#[test]
fn bad_inputs_and_a_missing_bracket_are_errors() {
    assert!(arc_out_of_plane_lowest(1.0, 1.0, 1.0, 1.0, 1).is_err());
    assert!(arc_out_of_plane_lowest(1.0, -1.0, 1.0, 1.0, 10).is_err());
    // stable on the whole interval: no sign change
    assert!(critical_arc_angle(1.0, 1.0, 1.0, 20, 0.5, 1.0).is_err());
}
