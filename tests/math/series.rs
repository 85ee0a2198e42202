//! The small-angle switches of the SO(3) series coefficients.

use crate::support::*;

/// The series limits at θ = 0: (A, B, C) = (1, 1/2, 1/6) and
/// ((A − 2B)/θ², (B − 3C)/θ²) = (−1/12, −1/60). Only the first term is nonzero, so these
/// are correctly rounded; tolerance 1 ulp-ish (2ε).
#[test]
fn coefficients_at_zero_are_their_limits() {
    let (a, b, c) = so3::rodrigues_coefficients(0.0);
    assert_eq!((a, b), (1.0, 0.5));
    assert!((c - 1.0 / 6.0).abs() <= 2.0 * EPS / 6.0);
    let (db, dc) = so3::rodrigues_derivative_coefficients(0.0);
    assert!((db + 1.0 / 12.0).abs() <= 2.0 * EPS / 12.0);
    assert!((dc + 1.0 / 60.0).abs() <= 2.0 * EPS / 60.0);
}

/// Continuity across θ* = 1. The functions themselves change by |f′|·2e-9 ≲ 6e-10 between
/// θ₋ and θ₊, so the jump is measured against the independent reference:
/// [f(θ₊) − f(θ₋)] − [ref(θ₊) − ref(θ₋)]. Each of the four evaluations is ulp-level in
/// O(1) numbers: the series sums terms ≤ 1/2 to ~1e-16; the closed forms at θ = 1 have
/// errors ~1e-16 (θ − sin θ = 0.16 is formed exactly by Sterbenz, with sin's ½ ulp;
/// (A − 2B) and (B − 3C) are differences of O(1) numbers, so ~4e-16 absolute). Tolerance
/// 2e-15 (measured: ≤ 1.2e-16). This resolves, e.g., a series cut after 8 terms (error
/// 1/17! ≈ 2.8e-15 at θ = 1); the crate's 12-term truncation (1/25! ≈ 6e-26) is far below
/// f64 resolution, so nothing finer is observable.
#[test]
fn rodrigues_coefficients_are_continuous_at_series_threshold() {
    let (lo, hi) = threshold_pair(SERIES_THRESHOLD);
    let (fl, fh) = (
        so3::rodrigues_coefficients(lo),
        so3::rodrigues_coefficients(hi),
    );
    let (rl, rh) = (reference_abc(lo), reference_abc(hi));
    let jump = [
        (fh.0 - fl.0) - (rh.0 - rl.0),
        (fh.1 - fl.1) - (rh.1 - rl.1),
        (fh.2 - fl.2) - (rh.2 - rl.2),
    ];
    for (name, j) in ["A", "B", "C"].iter().zip(jump) {
        assert!(j.abs() <= 2e-15, "jump of {name} at the threshold: {j:e}");
    }
    // And the plain difference is just the smooth change ~|f′|·2e-9 (|f′| ≤ 0.31 at θ = 1).
    assert!((fh.0 - fl.0).abs() <= 1e-9 && (fh.2 - fl.2).abs() <= 1e-9);
}

/// Same argument as above for ((A − 2B)/θ², (B − 3C)/θ²); tolerance 2e-15.
#[test]
fn rodrigues_derivative_coefficients_are_continuous_at_series_threshold() {
    let (lo, hi) = threshold_pair(SERIES_THRESHOLD);
    let (fl, fh) = (
        so3::rodrigues_derivative_coefficients(lo),
        so3::rodrigues_derivative_coefficients(hi),
    );
    let (rl, rh) = (
        reference_derivative_coefficients(lo),
        reference_derivative_coefficients(hi),
    );
    let jump = [(fh.0 - fl.0) - (rh.0 - rl.0), (fh.1 - fl.1) - (rh.1 - rl.1)];
    for (name, j) in ["B'/θ", "C'/θ"].iter().zip(jump) {
        assert!(j.abs() <= 2e-15, "jump of {name} at the threshold: {j:e}");
    }
}

/// left_jacobian_inv switches from series to closed form at θ = 0.1. The closed form's
/// D = (1 − (θ/2)cot(θ/2))/θ² suffers cancellation (1 − 0.99917): its absolute error is
/// ~2e-16/θ² = 2e-14, but D enters J_l⁻¹ multiplied by φ̂² (entries ≤ θ² = 0.01), so each
/// matrix entry has error ~2e-16 + ulp of O(1) entries. Both sides are compared with the
/// matrix I − ½φ̂ + D_ref φ̂² built from the Bernoulli reference at the same φ, tolerance
/// 2e-15. That resolves a jump in D of 2e-13 and e.g. a wrong θ⁴ series coefficient
/// (θ⁴/30240 · θ² = 3e-11 in the matrix).
#[test]
fn left_jacobian_inv_is_continuous_at_its_series_threshold() {
    let (lo, hi) = threshold_pair(0.1);
    for axis in directions() {
        let mut sides = Vec::new();
        for theta in [lo, hi] {
            let phi = axis * theta;
            let h = so3::hat(&phi);
            let reference = Matrix3::identity() - h * 0.5 + h * h * reference_d(phi.norm());
            let got = so3::left_jacobian_inv(&phi);
            let err = (got - reference).amax();
            assert!(err <= 2e-15, "theta = {theta}, axis = {axis:?}: {err:e}");
            sides.push(got);
        }
        // The matrices themselves differ by the smooth change ~½|Δφ| = 1e-10, no more.
        assert!((sides[1] - sides[0]).amax() <= 2e-10);
    }
    // D itself, read off along e_z: J_l⁻¹(θ e_z)₀₀ = 1 − Dθ², so D = (1 − J₀₀)/θ². The
    // subtraction is exact (Sterbenz); J₀₀ carries ≲ 1.1e-16 (the rounding of 1 − Dθ²), i.e.
    // 1.1e-14 in D, and the closed form's own cancellation error is ~2e-14 (see above).
    // Tolerance 1e-13 (measured: 1e-14 above, 1e-15 below the switch). D ≈ 1/12; a wrong θ⁴
    // series coefficient would shift it by ~3e-9, a 20 % error in the θ⁶ one by ~2e-13.
    for theta in [lo, hi] {
        let j = so3::left_jacobian_inv(&(Vector3::z() * theta));
        let d = (1.0 - j[(0, 0)]) / (theta * theta);
        let err = d - reference_d(theta);
        assert!(err.abs() <= 1e-13, "D({theta}) off by {err:e}");
    }
}

/// At φ = 0 the Jacobians and the derivative take their exact limits: J_l = J_l⁻¹ = I and
/// ∂(J_lᵀμ)/∂φ = ½ μ̂ (B(0) = ½ exactly, every other term has a factor φ). Exact
/// comparisons: the series branches must not divide by θ = 0 (a closed form would give NaN).
#[test]
fn jacobians_at_zero_are_their_exact_limits() {
    let zero = Vector3::zeros();
    assert_eq!(so3::left_jacobian(&zero), Matrix3::identity());
    assert_eq!(so3::left_jacobian_inv(&zero), Matrix3::identity());
    let mu = Vector3::new(0.7, -1.3, 0.4);
    assert_eq!(
        so3::left_jacobian_t_derivative(&zero, &mu),
        so3::hat(&mu) * 0.5
    );
    let identity = Isometry3::identity();
    assert_eq!(se3::log(&identity), Twist::default());
    assert_eq!(hom(&se3::exp(&Twist::default())), Matrix4::identity());
}

proptest! {
    /// Both branches of rodrigues_coefficients against the independent Taylor reference on
    /// θ ∈ [0, 3]. The reference is ulp-level in Σ|terms| ≤ 3.4, i.e. ≲ 1e-15; the closed
    /// forms above θ* = 1 are ulp-level in O(1) numerators divided by θⁿ ≥ 1. Tolerance
    /// 4e-15 (measured: ≤ 1.5ε = 3.3e-16). A series cut after 7 terms (8e-13 at θ = 1) or
    /// a wrong closed form is far above this; finer truncations are left to the 2e-15
    /// continuity test.
    #[test]
    fn rodrigues_coefficients_match_an_independent_taylor_evaluation(theta in prop_oneof![
        0.0..3.0f64,
        (-9.0..0.0f64).prop_map(|l| 10f64.powf(l))
    ]) {
        let (a, b, c) = so3::rodrigues_coefficients(theta);
        let (ra, rb, rc) = reference_abc(theta);
        prop_assert!((a - ra).abs() <= 4e-15, "A({theta}): {a} vs {ra}");
        prop_assert!((b - rb).abs() <= 4e-15, "B({theta}): {b} vs {rb}");
        prop_assert!((c - rc).abs() <= 4e-15, "C({theta}): {c} vs {rc}");
    }

    /// The series branch (θ < 1) against the closed forms evaluated in f64 at moderate
    /// angles θ ∈ [0.3, 1). The closed forms lose accuracy to cancellation: 1 − cos θ and
    /// θ − sin θ are exact (Sterbenz) but inherit the ½-ulp error (≤ ε/2) of cos and sin, so
    /// the errors are ≲ ε for A, ε/(2θ²) for B and ε/(2θ³) for C (≤ 1e-14 at θ = 0.3);
    /// the series is ulp-level. Tolerance 8ε/θ³ (measured worst: 1.5ε/θ³), still far below
    /// a wrong series coefficient (the θ⁴ term alone is ≥ 1e-5 here).
    #[test]
    fn rodrigues_series_branch_matches_the_closed_form_at_moderate_angles(theta in 0.3..1.0f64) {
        let (a, b, c) = so3::rodrigues_coefficients(theta);
        let (s, co) = theta.sin_cos();
        let t2 = theta * theta;
        let tol = 8.0 * EPS / (t2 * theta);
        prop_assert!((a - s / theta).abs() <= tol);
        prop_assert!((b - (1.0 - co) / t2).abs() <= tol);
        prop_assert!((c - (theta - s) / (t2 * theta)).abs() <= tol);
    }

    /// Both branches of rodrigues_derivative_coefficients against the rearranged Taylor
    /// reference on θ ∈ [0, 3]. The closed forms (A − 2B)/θ², (B − 3C)/θ² at θ ∈ [1, 3]
    /// cancel O(1) numbers to O(0.1), an absolute error ≲ 4ε/θ² ≤ 1e-15; the reference is
    /// ≲ 1e-15. Tolerance 4e-15 (measured: ≤ 1.5ε).
    #[test]
    fn rodrigues_derivative_coefficients_match_an_independent_taylor_evaluation(theta in prop_oneof![
        0.0..3.0f64,
        (-9.0..0.0f64).prop_map(|l| 10f64.powf(l))
    ]) {
        let (db, dc) = so3::rodrigues_derivative_coefficients(theta);
        let (rdb, rdc) = reference_derivative_coefficients(theta);
        prop_assert!((db - rdb).abs() <= 4e-15, "B'/θ({theta}): {db} vs {rdb}");
        prop_assert!((dc - rdc).abs() <= 4e-15, "C'/θ({theta}): {dc} vs {rdc}");
    }

    /// (B′/θ, C′/θ) are the radial derivatives of B, C divided by θ: compared with the
    /// 4th-order stencil (h = 1e-3) of θ ↦ B, C from rodrigues_coefficients. |B⁽⁵⁾|, |C⁽⁵⁾| ≤ 1
    /// on [0, 3] (their series are dominated by cosh), so truncation ≤ 1e-12/30 = 3e-14;
    /// rounding 1.5·2e-16/1e-3 = 3e-13; dividing by θ gives ≤ 3.3e-13/θ. Tolerance
    /// 2e-12/θ (≤ 2e-11 at θ = 0.1). The coefficients themselves are ≈ −1/12 and −1/60
    /// near 0 and O(0.1) up to θ = 3, so e.g. a missing 1/θ factor is an O(0.1) error.
    #[test]
    fn rodrigues_derivative_coefficients_are_the_radial_derivatives_over_theta(theta in 0.1..3.0f64) {
        let h = 1e-3;
        let (db, dc) = so3::rodrigues_derivative_coefficients(theta);
        let fd_b = d_dt_scalar(|t| so3::rodrigues_coefficients(theta + t).1, h) / theta;
        let fd_c = d_dt_scalar(|t| so3::rodrigues_coefficients(theta + t).2, h) / theta;
        prop_assert!((db - fd_b).abs() <= 2e-12 / theta, "{db} vs {fd_b}");
        prop_assert!((dc - fd_c).abs() <= 2e-12 / theta, "{dc} vs {fd_c}");
    }

    /// left_jacobian_inv against the Bernoulli reference on θ ∈ [0, 0.5] (both branches).
    /// As in `left_jacobian_inv_is_continuous_at_its_series_threshold`, the closed form's
    /// cancellation error in D is ~2e-16/θ², so D φ̂² is off by ~2e-16 at any θ; the other
    /// entries are ulp-level in O(1). Tolerance 2e-15 (measured: ≤ 4e-16).
    #[test]
    fn left_jacobian_inv_matches_the_bernoulli_series(phi in prop_oneof![
        vector_with_norm(0.0, 0.5),
        vector_with_log_norm(-9.0, -1.0)
    ]) {
        let h = so3::hat(&phi);
        let reference = Matrix3::identity() - h * 0.5 + h * h * reference_d(phi.norm());
        prop_assert!((so3::left_jacobian_inv(&phi) - reference).amax() <= 2e-15);
    }
}
