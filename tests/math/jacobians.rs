//! The left Jacobian of SO(3), its inverse and its derivative.

use crate::support::*;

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
