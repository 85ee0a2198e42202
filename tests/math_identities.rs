//! Identities of the screw algebra in `rodchain::math` (SO(3) and SE(3)).
//!
//! Every test is named as the claim it checks. Every tolerance carries an error estimate:
//! ε = 2.2e-16 is the f64 machine epsilon, "ulp-level" means a few ε times the size of the
//! quantities involved. A tolerance is always chosen well above the estimated rounding /
//! truncation error and well below the smallest effect it is meant to detect.
//!
//! Finite differences use the fourth-order central stencil
//! f′(0) ≈ [f(−2h) − 8f(−h) + 8f(h) − f(2h)] / (12h), whose error is
//! h⁴|f⁽⁵⁾|/30 (truncation) + 1.5·δf/h (rounding, δf the absolute error of one f evaluation).

use std::f64::consts::PI;

use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Rotation3, SMatrix, Translation3, Unit, UnitQuaternion,
    Vector3, Vector6,
};
use proptest::prelude::*;
use rodchain::math::se3::{self, Twist, Wrench};
use rodchain::math::so3::{self, SERIES_THRESHOLD};

const EPS: f64 = f64::EPSILON;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// f′(0) by the fourth-order central stencil (error: see the module comment).
fn d_dt<const R: usize, const C: usize>(
    f: impl Fn(f64) -> SMatrix<f64, R, C>,
    h: f64,
) -> SMatrix<f64, R, C> {
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) / (12.0 * h)
}

/// Scalar version of [`d_dt`].
fn d_dt_scalar(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) / (12.0 * h)
}

fn factorial(n: u32) -> f64 {
    (1..=n).map(f64::from).product()
}

/// Σ_{k=k0}^{29} (−1)^k θ^{2k−2·k0} w(k) / (2k + offset)!, summed smallest term first.
///
/// An evaluation independent of the crate's recurrences: each term is formed from its own
/// power and factorial. Factorials up to 22! are exact in f64; the terms with larger ones
/// are ≤ 3^22/23! ≈ 1.2e-12 (θ ≤ 3), so their few-ε relative errors are ~1e-27 absolute.
/// The first omitted term is ≤ 3^60/61! < 1e-55. The rounding error is ulp-level in
/// Σ|terms| ≤ sinh(θ)/θ ≤ 3.4 (θ ≤ 3).
fn taylor(theta: f64, k0: u32, offset: u32, w: impl Fn(u32) -> f64) -> f64 {
    (k0..30).rev().fold(0.0, |acc, k| {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        acc + sign * w(k) * theta.powi((2 * (k - k0)) as i32) / factorial(2 * k + offset)
    })
}

/// Reference (A, B, C) = (sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³) by independent Taylor sums.
fn reference_abc(theta: f64) -> (f64, f64, f64) {
    (
        taylor(theta, 0, 1, |_| 1.0),
        taylor(theta, 0, 2, |_| 1.0),
        taylor(theta, 0, 3, |_| 1.0),
    )
}

/// Reference ((A − 2B)/θ², (B − 3C)/θ²) = (Σ_{k≥1} (−1)^k 2k θ^{2k−2}/(2k+2)!,
/// Σ_{k≥1} (−1)^k 2k θ^{2k−2}/(2k+3)!): a different rearrangement from the crate's
/// [1/(2k+1)! − 2/(2k+2)!] form, since 1/(2k+1)! − 2/(2k+2)! = 2k/(2k+2)! etc.
fn reference_derivative_coefficients(theta: f64) -> (f64, f64) {
    (
        taylor(theta, 1, 2, |k| f64::from(2 * k)),
        taylor(theta, 1, 3, |k| f64::from(2 * k)),
    )
}

/// Reference D(θ) = (1 − (θ/2)cot(θ/2))/θ² = Σ_{n≥1} |B_{2n}| θ^{2n−2}/(2n)! (Bernoulli
/// numbers), seven terms. The first omitted term is |B_16|/16! θ^14 = 3.4e-13·θ^14 ≤ 2.1e-17
/// for θ ≤ 0.5; the rounding error is ulp-level in D ≈ 1/12.
fn reference_d(theta: f64) -> f64 {
    const BERNOULLI_ABS: [f64; 7] = [
        1.0 / 6.0,
        1.0 / 30.0,
        1.0 / 42.0,
        1.0 / 30.0,
        5.0 / 66.0,
        691.0 / 2730.0,
        7.0 / 6.0,
    ];
    let t2 = theta * theta;
    BERNOULLI_ABS
        .iter()
        .enumerate()
        .rev()
        .fold(0.0, |acc, (i, b)| {
            let n = i as u32 + 1;
            acc + b * t2.powi(i as i32) / factorial(2 * n)
        })
}

/// The 4×4 matrix ξ̂ = [[ω̂, v], [0, 0]] of a twist.
fn twist_matrix(xi: &Twist) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&so3::hat(&xi.angular));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&xi.linear);
    m
}

fn hom(g: &Isometry3<f64>) -> Matrix4<f64> {
    g.to_homogeneous()
}

fn isometry(rotation_vector: Vector3<f64>, translation: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(translation),
        UnitQuaternion::from_scaled_axis(rotation_vector),
    )
}

/// A rotation matrix built by nalgebra (independently of `so3::exp`).
fn nalgebra_rotation(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), angle)
}

/// Fixed, non-special unit directions for the unit tests.
fn directions() -> Vec<Vector3<f64>> {
    [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(-0.3, 0.9, -0.1),
        Vector3::new(1.0, -1.0, 1.0e-3),
    ]
    .iter()
    .map(|v| v.normalize())
    .collect()
}

// ---------------------------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------------------------

/// A uniformly distributed unit direction (rejection sampling in the cube).
fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
        .prop_filter("inside the unit ball, away from 0", |v| {
            (0.1..=1.0).contains(&v.norm())
        })
        .prop_map(|v| v.normalize())
}

/// A vector whose norm is uniform in [lo, hi).
fn vector_with_norm(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), lo..hi).prop_map(|(u, n)| u * n)
}

/// A vector whose norm is log-uniform in [10^lo, 10^hi).
fn vector_with_log_norm(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), lo..hi).prop_map(|(u, l)| u * 10f64.powf(l))
}

/// A vector with components uniform in [−s, s).
fn any_vector(s: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-s..s, -s..s, -s..s).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Rotation vectors with |φ| < π − 1e-6: half tiny-to-moderate (log-uniform), half uniform.
fn rotation_vector_below_pi() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, PI - 1e-6)
    ]
}

/// Rotation vectors with |φ| ∈ [1e-6, 3], log-uniform, as asked for the Jacobian tests.
fn rotation_vector_1e_6_to_3() -> impl Strategy<Value = Vector3<f64>> {
    vector_with_log_norm(-6.0, 3f64.log10())
}

/// Rigid motions with rotation angle < π − 1e-3 and translation in [−2, 2]³, built by
/// nalgebra (not by `se3::exp`).
fn any_isometry() -> impl Strategy<Value = Isometry3<f64>> {
    (vector_with_norm(0.0, PI - 1e-3), any_vector(2.0)).prop_map(|(w, p)| isometry(w, p))
}

/// Twists with components in [−1, 1].
fn any_twist() -> impl Strategy<Value = Twist> {
    (any_vector(1.0), any_vector(1.0)).prop_map(|(w, v)| Twist::new(w, v))
}

fn any_six(s: f64) -> impl Strategy<Value = Vector6<f64>> {
    (any_vector(s), any_vector(s)).prop_map(|(a, b)| se3::stack(&a, &b))
}

// ---------------------------------------------------------------------------------------------
// SO(3): hat, vee, exp, log
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// SO(3): the small-angle switches
// ---------------------------------------------------------------------------------------------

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

/// The two sides of the switch at θ* = SERIES_THRESHOLD, θ± = θ*(1 ± 1e-9).
fn threshold_pair(threshold: f64) -> (f64, f64) {
    let below = threshold * (1.0 - 1e-9);
    let above = threshold * (1.0 + 1e-9);
    assert!(below < threshold && above >= threshold);
    (below, above)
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

// ---------------------------------------------------------------------------------------------
// SO(3): the left Jacobian and its derivative
// ---------------------------------------------------------------------------------------------

proptest! {
    /// J_l J_l⁻¹ = I and J_l⁻¹ J_l = I for |φ| ≤ 3 (J_l⁻¹ is singular only at 2π). The
    /// entries of J_l, J_l⁻¹ are ≤ ~1 + θ²·|D| ≤ 4 at θ = 3 (D(3) ≈ 0.1), products of
    /// ulp-level matrices give ~1e-15; tolerance 1e-14. A wrong D (e.g. cot instead of
    /// (θ/2)cot(θ/2)) or a left/right mix-up (J_r⁻¹ = J_l⁻¹ᵀ; J_l J_r⁻¹ − I ~ θ) is O(θ²) or
    /// O(θ), detectable for θ ≳ 1e-7.
    #[test]
    fn left_jacobian_times_its_inverse_is_identity(phi in prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, 3.0)
    ]) {
        let j = so3::left_jacobian(&phi);
        let ji = so3::left_jacobian_inv(&phi);
        prop_assert!((j * ji - Matrix3::identity()).amax() <= 1e-14);
        prop_assert!((ji * j - Matrix3::identity()).amax() <= 1e-14);
    }

    /// J_l(φ) φ = φ and J_l⁻¹(φ) φ = φ (φ̂φ = 0), to ulp level in |φ|(1 + θ²): tolerance
    /// 1e-14·|φ|(1 + |φ|²) ≤ 3e-13 for θ ≤ 3. This holds for any coefficients B, C, D, so it
    /// guards only the structure (identity term present, the other terms polynomials in φ̂,
    /// values finite); an error there is O(|φ|). The coefficients are checked elsewhere.
    #[test]
    fn left_jacobian_fixes_its_argument(phi in prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, 3.0)
    ]) {
        let scale = phi.norm() * (1.0 + phi.norm_squared());
        prop_assert!((so3::left_jacobian(&phi) * phi - phi).amax() <= 1e-14 * scale);
        prop_assert!((so3::left_jacobian_inv(&phi) * phi - phi).amax() <= 1e-14 * scale);
    }

    /// (d/dε exp(φ + εa)) exp(φ)ᵀ = (J_l(φ) a)^, by the 4th-order stencil with h = 1e-3 and
    /// |a| ≤ 1. exp along a line has |f⁽⁵⁾| ≤ e^{|φ|+2h} ≤ 21, so truncation ≤ 1e-12·21/30 =
    /// 7e-13; rounding 1.5·(few ε)/h ≈ 1.5e-12; multiplying by the orthogonal exp(φ)ᵀ does
    /// not amplify. Tolerance 2e-11. The smallest effect guarded against is the difference
    /// between the left and the right Jacobian, 2Bφ̂a ~ |φ||a| ≥ 1e-6·|a| here, and the
    /// C φ̂² a term, ~|φ|²|a|/6, detectable for |φ| ≳ 1e-5.
    #[test]
    fn left_jacobian_is_the_left_trivialised_derivative_of_exp(
        phi in rotation_vector_1e_6_to_3(),
        a in any_vector(1.0 / 3f64.sqrt()),
    ) {
        let h = 1e-3;
        let r_t = so3::exp(&phi).into_inner().transpose();
        let fd = d_dt(|t| so3::exp(&(phi + a * t)).into_inner(), h) * r_t;
        let expected = so3::hat(&(so3::left_jacobian(&phi) * a));
        prop_assert!((fd - expected).amax() <= 2e-11, "|fd − expected| = {:e}", (fd - expected).amax());
    }

    /// left_jacobian_t_derivative(φ, μ) = ∂(J_l(φ)ᵀ μ)/∂φ, column by column with the
    /// 4th-order stencil, h = 1e-3. J_l(φ + t e) = Σ (φ̂ + tê)ᵏ/(k+1)! has |f⁽⁵⁾| ≤
    /// e^{|φ|+2h}/6·|μ| ≤ 3.4|μ| (θ ≤ 3), truncation ≤ 1.2e-13|μ|; rounding: |J_l| ≤
    /// 1 + Bθ + Cθ² ≤ 2.6, so δf ≲ 4ε·2.6|μ| and 1.5·δf/h ≲ 3.5e-12|μ|. Tolerance
    /// 1e-11·|μ| (measured: ≤ 5e-13|μ|). The derivative is ½μ̂ + O(θ|μ|): its C-term
    /// C[(φ·μ)I + φμᵀ − 2μφᵀ] (~θ|μ|/6 ≥ 1.7e-7|μ|) is always resolved, the B′/θ and C′/θ
    /// terms (~θ²|μ|/12) for θ ≳ 1e-5 — most of the sampled log-uniform range.
    #[test]
    fn left_jacobian_t_derivative_matches_finite_differences(
        phi in rotation_vector_1e_6_to_3(),
        mu in any_vector(2.0),
    ) {
        let h = 1e-3;
        let analytic = so3::left_jacobian_t_derivative(&phi, &mu);
        let mut fd = Matrix3::zeros();
        for i in 0..3 {
            let e = Vector3::ith(i, 1.0);
            fd.set_column(i, &d_dt(|t| so3::left_jacobian(&(phi + e * t)).transpose() * mu, h));
        }
        let err = (analytic - fd).amax();
        prop_assert!(err <= 1e-11 * mu.norm().max(1e-3), "θ = {}: {err:e}", phi.norm());
    }
}

/// The same check at θ = SERIES_THRESHOLD·(1 ∓ 1e-9), where the coefficient functions
/// switch branches, plus θ = 0.1·(1 ∓ 1e-9) and φ = 0 (tolerance as in the property test,
/// |μ| ≤ 2.5). Here the B′/θ, C′/θ terms are ~|μ|/12, |μ|/60 ≫ 1e-11|μ|, so a branch-
/// specific error in rodrigues_derivative_coefficients would show. The stencil straddles the
/// switch, which costs at most the (2e-15) jump times 1.5/h = 3e-12.
#[test]
fn left_jacobian_t_derivative_matches_finite_differences_across_the_series_threshold() {
    let h = 1e-3;
    let (lo, hi) = threshold_pair(SERIES_THRESHOLD);
    let (lo2, hi2) = threshold_pair(0.1);
    let mus = [
        Vector3::new(0.7, -1.3, 0.4),
        Vector3::new(-2.0, 0.1, 1.5),
        Vector3::new(0.0, 0.0, 1.0),
    ];
    for axis in directions() {
        for theta in [lo, hi, lo2, hi2, 0.0] {
            for mu in &mus {
                let phi = axis * theta;
                let analytic = so3::left_jacobian_t_derivative(&phi, mu);
                let mut fd = Matrix3::zeros();
                for i in 0..3 {
                    let e = Vector3::ith(i, 1.0);
                    fd.set_column(
                        i,
                        &d_dt(|t| so3::left_jacobian(&(phi + e * t)).transpose() * mu, h),
                    );
                }
                let err = (analytic - fd).amax();
                assert!(
                    err <= 1e-11 * mu.norm(),
                    "theta = {theta}, axis = {axis:?}, mu = {mu:?}: {err:e}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// SE(3)
// ---------------------------------------------------------------------------------------------

proptest! {
    /// exp(log g) = g for rotation angle < π − 1e-3 and |p| ≤ 2√3: log's rotation part is
    /// ~1e-15 accurate, its J_l⁻¹ p part ulp-level in |p|·|J_l⁻¹| ≤ 3.5·4; exp's J_l v is
    /// likewise ulp-level, so the homogeneous matrices agree to ~1e-14; tolerance 1e-13.
    #[test]
    fn se3_exp_of_log_is_identity(g in any_isometry()) {
        let back = se3::exp(&se3::log(&g));
        prop_assert!((hom(&back) - hom(&g)).amax() <= 1e-13);
    }

    /// log(exp ξ) = ξ for |ω| < π − 1e-6 and |v| ≤ 2√3. The rotation part: see
    /// `log_of_exp_is_identity_below_pi` (≲ 1e-14·|ω| + 1e-14). The linear part
    /// J_l⁻¹(ω̃)(J_l(ω) v) with ω̃ = ω + O(1e-15): |∂J_l⁻¹/∂ω| grows like 1/(2π − θ)² but is
    /// O(1) for θ < π, so the error is ~1e-14·|v|; tolerance 1e-13.
    #[test]
    fn se3_log_of_exp_is_identity_below_pi(w in rotation_vector_below_pi(), v in any_vector(2.0)) {
        let xi = Twist::new(w, v);
        let back = se3::log(&se3::exp(&xi));
        prop_assert!((back.angular - w).amax() <= 1e-14 * w.norm() + 1e-14);
        prop_assert!((back.linear - v).amax() <= 1e-13, "{:?} vs {v:?}", back.linear);
    }

    /// se3::exp against nalgebra's Padé exponential of the 4×4 matrix ξ̂ (independent).
    /// Both are ulp-level in entries ≤ 1 + |v||J_l| ≤ 1 + 3.5·2.6 ≈ 10 (|J_l| ≤ 1 + Bθ + Cθ²
    /// ≤ 2.6 for θ ≤ 3), ≲ 1e-14; tolerance 1e-13 (measured: ≤ 2e-15). A wrong linear part
    /// (e.g. J_r v, or v without J_l) is O(|ω||v|).
    #[test]
    fn se3_exp_matches_the_pade_matrix_exponential(
        w in prop_oneof![vector_with_log_norm(-9.0, 0.0), vector_with_norm(0.0, 3.0)],
        v in any_vector(2.0),
    ) {
        let xi = Twist::new(w, v);
        prop_assert!((hom(&se3::exp(&xi)) - twist_matrix(&xi).exp()).amax() <= 1e-13);
    }

    /// A twist (ω, q × ω) is a pure rotation about the line through q, so exp of it fixes q.
    /// Error: ulp-level in |q|(1 + |J_l||ω|) ≤ 3.5·(1 + 2.6·3) ≈ 31, ≲ 1e-14;
    /// tolerance 1e-13 (measured: ≤ 5e-15). This pins the
    /// "v is the velocity of the point at the origin" convention: with v = ω × q instead,
    /// q would move by O(|q||ω|).
    #[test]
    fn se3_exp_of_a_rotation_about_q_fixes_q(w in vector_with_norm(0.0, 3.0), q in any_vector(2.0)) {
        let g = se3::exp(&Twist::new(w, q.cross(&w)));
        prop_assert!((g.transform_point(&q.into()).coords - q).amax() <= 1e-13);
    }

    /// Ad is defined by conjugation: (Ad_g ξ)^ = g ξ̂ g⁻¹. The 4×4 factors have norms
    /// ≤ 1 + |p| ≈ 4.5 and ≤ |ω| + |v| ≤ 2√3, so the triple product is ulp-level in
    /// 4.5²·3.5 ≈ 70, ≲ 8ε·70 ≈ 1.2e-14 per entry; tolerance 1e-13 (measured: ≤ 5e-15).
    #[test]
    fn adjoint_acts_on_twists_by_conjugation(g in any_isometry(), xi in any_twist()) {
        let lhs = twist_matrix(&Twist::from_vector(&(se3::adjoint(&g) * xi.as_vector())));
        let rhs = hom(&g) * twist_matrix(&xi) * hom(&g.inverse());
        prop_assert!((lhs - rhs).amax() <= 1e-13);
    }

    /// Ad_{gh} = Ad_g Ad_h. With |p_g|, |p_h| ≤ 2√3 ≈ 3.5, the rows/columns of Ad have norm
    /// ≤ (1 + |p|²)^½ ≈ 3.6, so each 6-term entry of Ad_g Ad_h is off by ≲ 6ε·3.6² ≈ 2e-14,
    /// and p̂R for gh (|p_gh| ≤ 7) by ≲ 5e-15; tolerance 1e-13 (measured: ≤ 5e-15). A wrong
    /// block (e.g. Rp̂ for p̂R) is an O(|p|) error.
    #[test]
    fn adjoint_is_a_group_homomorphism(g in any_isometry(), h in any_isometry()) {
        let lhs = se3::adjoint(&(g * h));
        let rhs = se3::adjoint(&g) * se3::adjoint(&h);
        prop_assert!((lhs - rhs).amax() <= 1e-13);
    }

    /// Ad_{g⁻¹} = Ad_g⁻¹, checked as Ad_{g⁻¹} Ad_g = I = Ad_g Ad_{g⁻¹} (no numerical
    /// inverse): same estimate as the homomorphism; tolerance 1e-13.
    #[test]
    fn adjoint_of_the_inverse_is_the_inverse_adjoint(g in any_isometry()) {
        let a = se3::adjoint(&g);
        let ai = se3::adjoint(&g.inverse());
        prop_assert!((ai * a - Matrix6::identity()).amax() <= 1e-13);
        prop_assert!((a * ai - Matrix6::identity()).amax() <= 1e-13);
    }

    /// coadjoint_inv_t(g) = Ad_g⁻ᵀ: compared with the LU inverse of Ad_g, transposed
    /// (condition number ≤ (1 + |p|)² ≈ 20, so that inverse is accurate to ~20·ε·|Ad⁻¹|
    /// ≈ 2e-14; tolerance 1e-13) and with Ad_{g⁻¹}ᵀ, whose block hat(−Rᵀp)Rᵀ is formed by
    /// two 3-term products of size ≤ |p| ≤ 3.5, error ≲ 6ε·3.5 ≈ 5e-15; tolerance 2e-14
    /// (measured: 2.7e-15 for both). A misplaced block is an O(|p|) error.
    #[test]
    fn coadjoint_inv_t_is_the_inverse_transpose_of_the_adjoint(g in any_isometry()) {
        let co = se3::coadjoint_inv_t(&g);
        let lu = se3::adjoint(&g).try_inverse().unwrap().transpose();
        prop_assert!((co - lu).amax() <= 1e-13);
        prop_assert!((co - se3::adjoint(&g.inverse()).transpose()).amax() <= 2e-14);
    }

    /// (Ad_g ξ)ᵀ(Ad_g⁻ᵀ F) = ξᵀF: power is frame-independent. The left side sums 6 products
    /// of entries ≤ (1 + |p|)|ξ| and (1 + |p|)|F|, i.e. ≤ 20|ξ||F|, with ulp-level error
    /// ≲ 6·ε·20|ξ||F| ≈ 3e-14|ξ||F|; tolerance 1e-13·(1 + |ξ||F|). A wrong block in either
    /// map changes the power by O(|p||ξ||F|).
    #[test]
    fn adjoint_and_coadjoint_preserve_the_twist_wrench_pairing(
        g in any_isometry(), xi in any_six(1.0), f in any_six(3.0),
    ) {
        let lhs = (se3::adjoint(&g) * xi).dot(&(se3::coadjoint_inv_t(&g) * f));
        let rhs = xi.dot(&f);
        prop_assert!((lhs - rhs).abs() <= 1e-13 * (1.0 + xi.norm() * f.norm()));
    }

    /// Ad_g ad_ξ Ad_g⁻¹ = ad_{Ad_g ξ}. Ad_g, Ad_g⁻¹ have row/column norms ≤ 3.6 and ad_ξ
    /// norm ≤ |ω| + |v| ≤ 2√3, so the triple product is ulp-level in 3.6²·3.5 ≈ 45: worst
    /// case ≲ 12ε·45 ≈ 1.2e-13, typically far less; tolerance 2e-13 (measured: ≤ 5e-15).
    #[test]
    fn ad_is_equivariant_under_the_adjoint(g in any_isometry(), xi in any_six(1.0)) {
        let a = se3::adjoint(&g);
        let lhs = a * se3::ad(&xi) * se3::adjoint(&g.inverse());
        let rhs = se3::ad(&(a * xi));
        prop_assert!((lhs - rhs).amax() <= 2e-13);
    }

    /// ad_mul(ξ, η) = ad(ξ) η = −ad(η) ξ: cross products and 6×6 products of the same
    /// terms, ulp-level in |ξ||η| ≤ √6·2√6 = 12, ≲ 6ε·12 ≈ 1.6e-14; tolerance 1e-13. A
    /// sign or block error is O(|ξ||η|).
    #[test]
    fn ad_mul_is_the_ad_matrix_product_and_is_antisymmetric(xi in any_six(1.0), eta in any_six(2.0)) {
        let m = se3::ad_mul(&xi, &eta);
        prop_assert!((m - se3::ad(&xi) * eta).amax() <= 1e-13);
        prop_assert!((m + se3::ad(&eta) * xi).amax() <= 1e-13);
        prop_assert!((m + se3::ad_mul(&eta, &xi)).amax() <= 1e-13);
    }

    /// ad_t_mul(ξ, F) = ad(ξ)ᵀ F, ulp-level in |ξ||F| ≤ √6·3√6 = 18, ≲ 6ε·18 ≈ 2.4e-14;
    /// tolerance 1e-13. A sign or block error is O(|ξ||F|).
    #[test]
    fn ad_t_mul_is_the_transposed_ad_matrix_product(xi in any_six(1.0), f in any_six(3.0)) {
        prop_assert!((se3::ad_t_mul(&xi, &f) - se3::ad(&xi).transpose() * f).amax() <= 1e-13);
    }

    /// Jacobi identity [ξ,[η,ζ]] + [η,[ζ,ξ]] + [ζ,[ξ,η]] = 0 and its matrix form
    /// ad_{[ξ,η]} = ad_ξ ad_η − ad_η ad_ξ. With |ξ|, |η|, |ζ| ≤ √6 and |[ξ, η]| ≤ √2|ξ||η|,
    /// the double brackets are ≤ 2·6^{3/2} ≈ 30 and each is off by ≲ 4ε·30 ≈ 3e-14, the sum
    /// of three by ≲ 1e-13 in the worst case; tolerance 2e-13 (measured: ≤ 1e-14).
    #[test]
    fn ad_satisfies_the_jacobi_identity(xi in any_six(1.0), eta in any_six(1.0), zeta in any_six(1.0)) {
        let br = se3::ad_mul;
        let sum = br(&xi, &br(&eta, &zeta)) + br(&eta, &br(&zeta, &xi)) + br(&zeta, &br(&xi, &eta));
        prop_assert!(sum.amax() <= 2e-13);
        let (a, b) = (se3::ad(&xi), se3::ad(&eta));
        prop_assert!((se3::ad(&br(&xi, &eta)) - (a * b - b * a)).amax() <= 2e-13);
    }

    /// d/dt [exp(tξ̂) g] at t = 0 equals ξ̂ g, by the 4th-order stencil, h = 1e-3. Here
    /// f⁽⁵⁾ = ξ̂⁵ exp(tξ̂) g with |ξ̂| ≤ (|ω|² + |v|²)^½ ≤ √6 and |exp(tξ̂) g| ≤ 1 + |p| ≤ 4.5,
    /// so |f⁽⁵⁾| ≤ 88·4.5 ≈ 400 and truncation ≤ 1e-12·400/30 ≈ 1.3e-11 (worst case);
    /// rounding 1.5·(4ε·4.5)/h ≈ 6e-12. Tolerance 5e-11 (measured: ≤ 2e-12), far below
    /// |ξ̂ g| = O(|ξ|), and below a wrong-order product g ξ̂ (O(|ξ||p|)).
    #[test]
    fn derivative_of_exp_t_xi_times_g_at_zero_is_xi_hat_times_g(xi in any_twist(), g in any_isometry()) {
        let h = 1e-3;
        let gm = hom(&g);
        let fd = d_dt(|t| {
            hom(&se3::exp(&Twist::new(xi.angular * t, xi.linear * t))) * gm
        }, h);
        prop_assert!((fd - twist_matrix(&xi) * gm).amax() <= 5e-11);
    }

    /// Wrench::at_point(f, c, p) has moment c + p × f about the origin, so its moment about
    /// p is the couple c, and about any q it is c + (p − q) × f — the same as moving the
    /// frame to q with Ad⁻ᵀ of the translation by q. Also, its power with the velocity field
    /// of a twist ξ equals c·ω + f·(velocity of p) = c·ω + f·(v + ω × p). With |f|, |c| ≤
    /// 3√3 ≈ 5.2, |p|, |q| ≤ 3.5, |ω|, |v| ≤ √3, the moments are ≲ 25 and the power sums
    /// terms ≲ 50, all with a few ε relative error: ≲ 3e-14; tolerance 1e-13. A sign error in
    /// either function is O(|p||f|).
    #[test]
    fn wrench_at_point_and_moment_about_are_consistent(
        f in any_vector(3.0), c in any_vector(3.0), p in any_vector(2.0), q in any_vector(2.0),
        xi in any_twist(),
    ) {
        let w = Wrench::at_point(f, c, &p);
        prop_assert_eq!(w.force, f);
        prop_assert!((w.moment_about(&p) - c).amax() <= 1e-13);
        prop_assert!((w.moment_about(&q) - Wrench::at_point(f, c, &(p - q)).moment).amax() <= 1e-13);
        // The same wrench expressed in a frame at q (axes parallel), mapped back by Ad⁻ᵀ.
        let at_q = Wrench::new(w.moment_about(&q), f);
        let shift = isometry(Vector3::zeros(), q);
        let back = Wrench::from_vector(&(se3::coadjoint_inv_t(&shift) * at_q.as_vector()));
        prop_assert!((back.as_vector() - w.as_vector()).amax() <= 1e-13);
        // Power: ξᵀF = c·ω + f·(v + ω × p).
        let power = xi.as_vector().dot(&w.as_vector());
        let expected = c.dot(&xi.angular) + f.dot(&(xi.linear + xi.angular.cross(&p)));
        prop_assert!((power - expected).abs() <= 1e-13);
    }

    /// as_vector/from_vector and stack/split are exact inverses (pure copies).
    #[test]
    fn twist_and_wrench_vectors_round_trip_exactly(a in any_vector(5.0), b in any_vector(5.0)) {
        let x = se3::stack(&a, &b);
        prop_assert_eq!(se3::split(&x), (a, b));
        prop_assert_eq!(Twist::from_vector(&x), Twist::new(a, b));
        prop_assert_eq!(Twist::new(a, b).as_vector(), x);
        prop_assert_eq!(Wrench::from_vector(&x), Wrench::new(a, b));
        prop_assert_eq!(Wrench::new(a, b).as_vector(), x);
    }
}
