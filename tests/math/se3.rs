//! Rigid motions: exp and log on SE(3), the adjoint, twists and wrenches.

use crate::support::*;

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
