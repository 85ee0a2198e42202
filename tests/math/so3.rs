//! hat, vee, exp and log on SO(3).

use crate::support::*;

proptest! {
    /// vee(hat(v)) is (v − (−v))/2 componentwise, which is exact in floating point.
    #[test]
    fn vee_of_hat_is_exactly_the_vector(v in any_vector(10.0)) {
        prop_assert_eq!(so3::vee(&so3::hat(&v)), v);
    }

    /// hat(a) b and a × b are the same two-product sums per component, so they agree to
    /// ulp-level in |a||b| ≤ 300; 1e-13 is far above that and far below any wrong-sign or
    /// wrong-index effect, which is O(|a||b|).
    #[test]
    fn hat_a_times_b_is_the_cross_product(a in any_vector(10.0), b in any_vector(10.0)) {
        prop_assert!((so3::hat(&a) * b - a.cross(&b)).amax() <= 1e-13);
    }

    /// exp(φ̂) = I + Aφ̂ + Bφ̂² sums three O(1) terms per entry (A|φ| = sin θ,
    /// B|φ|² = 1 − cos θ ≤ 2), so each entry is off by ≲ 4ε ≈ 1e-15 and RᵀR − I,
    /// det R − 1 by ≲ 6e-15 (measured: ≤ 2e-15); tolerance 1e-14. A wrong coefficient
    /// (e.g. B relatively off by 1e-13, or a series cut after 7 terms, 1/15! ≈ 8e-13 at
    /// θ = 1) breaks orthonormality by more than that.
    #[test]
    fn exp_is_orthonormal_with_unit_determinant(phi in prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, 10.0)
    ]) {
        let r = so3::exp(&phi).into_inner();
        prop_assert!((r.transpose() * r - Matrix3::identity()).amax() <= 1e-14);
        prop_assert!((r.determinant() - 1.0).abs() <= 1e-14);
    }

    /// nalgebra's Padé matrix exponential is an independent evaluation of exp(φ̂); both are
    /// ulp-level accurate for |φ| ≤ 10 (scaling and squaring loses a few more ulps), so they
    /// agree to ~1e-15·|φ| (measured: ≤ 2e-15); tolerance 1e-13. A Rodrigues coefficient
    /// error δ shows up as δ·|φ|ⁿ, e.g. a series cut after 7 terms gives ~8e-13 at θ = 1.
    #[test]
    fn exp_matches_the_pade_matrix_exponential(phi in prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, 10.0)
    ]) {
        let reference = so3::hat(&phi).exp();
        prop_assert!((so3::exp(&phi).into_inner() - reference).amax() <= 1e-13);
    }

    /// For |φ| < π − 1e-6 the quaternion logarithm recovers φ to a few ulps of π absolute
    /// (the angle 2·atan2(|v|, |w|) is well conditioned everywhere below π, see
    /// `log_of_exp_is_identity_near_pi`) and to a few ulps relative at small angles, where
    /// exp's off-diagonal entries carry φ with relative precision ε. Tolerance
    /// 1e-14·|φ| + 1e-14: above the ~1e-15 estimate, below e.g. the 1e-8 error of a trace
    /// (acos) formula near 0 or π.
    #[test]
    fn log_of_exp_is_identity_below_pi(phi in rotation_vector_below_pi()) {
        let back = so3::log(&so3::exp(&phi));
        prop_assert!((back - phi).amax() <= 1e-14 * phi.norm() + 1e-14,
            "phi = {phi:?}, log(exp(phi)) = {back:?}");
    }

    /// exp(log R) = R for rotations built by nalgebra with angles in [0, π]: log is accurate
    /// to ~1e-15 absolute and exp to ulp level, so the entries agree to ~1e-15; tol 1e-14.
    #[test]
    fn exp_of_log_is_identity(axis in unit_vector(), angle in 0.0..=PI) {
        let r = nalgebra_rotation(&axis, angle);
        let back = so3::exp(&so3::log(&r));
        prop_assert!((back.into_inner() - r.into_inner()).amax() <= 1e-14);
    }

    /// Near π (δ = π − θ from 1e-12 to 1e-6), with random axes: see the unit test below for
    /// the estimate; tolerance 1e-14.
    #[test]
    fn log_of_exp_is_identity_within_1e_6_of_pi(axis in unit_vector(), log_delta in -12.0..-6.0f64) {
        let phi = axis * (PI - 10f64.powf(log_delta));
        let back = so3::log(&so3::exp(&phi));
        prop_assert!((back - phi).amax() <= 1e-14, "phi = {phi:?}, back = {back:?}");
    }
}

/// Near θ = π the quaternion has w = cos(θ/2) ≈ δ/2 and is computed from an off-diagonal
/// difference (≈ 2 sin θ n ≈ 2δ n) with absolute error ~ε, divided by 4·(largest |q_i|)
/// ≥ 4/√3; the angle 2·atan2(|v|, w) then has absolute error ~ε, and the axis ~ε. So
/// log(exp(φ)) = φ to ~1e-15 absolute; tolerance 1e-14. The effect guarded against is large:
/// a trace-based log has ~√ε ≈ 1e-8 error here, and a sign flip of the axis gives ~2π.
#[test]
fn log_of_exp_is_identity_near_pi() {
    for axis in directions() {
        for delta in [1e-6, 3e-7, 1e-7, 1e-9, 1e-12] {
            let phi = axis * (PI - delta);
            let back = so3::log(&so3::exp(&phi));
            assert!(
                (back - phi).amax() <= 1e-14,
                "delta = {delta}, phi = {phi:?}, back = {back:?}"
            );
        }
    }
}

/// Same estimate as above; the rotations are built by nalgebra, including θ = π exactly,
/// where log may return either of ±π n but exp of either is R.
#[test]
fn exp_of_log_is_identity_near_and_at_pi() {
    for axis in directions() {
        for delta in [1e-6, 1e-9, 1e-12, 0.0] {
            let r = nalgebra_rotation(&axis, PI - delta);
            let phi = so3::log(&r);
            assert!((phi.norm() - (PI - delta)).abs() <= 1e-14);
            let back = so3::exp(&phi);
            assert!(
                (back.into_inner() - r.into_inner()).amax() <= 1e-14,
                "delta = {delta}, axis = {axis:?}"
            );
        }
    }
}

/// At θ ∈ {1e-9, 1e-5}, exp's off-diagonal entries are ±Aφ_i + O(θ²) with relative error
/// ~ε and the quaternion route halves them (q_v = (R₂₁ − R₁₂, …)/4 ≈ φ/2), so
/// log(exp(φ)) = φ to a few ε relative;
/// tolerance 1e-14 relative (a trace/acos log would be off by ~1e-8 absolute, i.e. 100 %
/// at 1e-9). At φ = 0 everything is exact.
#[test]
fn log_of_exp_is_identity_at_tiny_angles() {
    for axis in directions() {
        for theta in [1e-9, 1e-5] {
            let phi = axis * theta;
            let back = so3::log(&so3::exp(&phi));
            assert!(
                (back - phi).norm() <= 1e-14 * theta,
                "theta = {theta}, phi = {phi:?}, back = {back:?}"
            );
            let r = nalgebra_rotation(&axis, theta);
            let again = so3::exp(&so3::log(&r));
            assert!((again.into_inner() - r.into_inner()).amax() <= 1e-15);
        }
    }
    let zero = Vector3::zeros();
    assert_eq!(so3::exp(&zero).into_inner(), Matrix3::identity());
    assert_eq!(so3::log(&Rotation3::identity()), zero);
    assert_eq!(so3::log(&so3::exp(&zero)), zero);
}
