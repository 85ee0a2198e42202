//! Helpers shared by the math tests: finite differences, independent series references
//! and proptest strategies.

pub use std::f64::consts::PI;

pub use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Rotation3, SMatrix, Translation3, Unit, UnitQuaternion,
    Vector3, Vector6,
};
pub use proptest::prelude::*;
pub use rodchain::math::se3::{self, Twist, Wrench};
pub use rodchain::math::so3::{self, SERIES_THRESHOLD};

pub const EPS: f64 = f64::EPSILON;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// f′(0) by the fourth-order central stencil (error: see the module comment).
pub fn d_dt<const R: usize, const C: usize>(
    f: impl Fn(f64) -> SMatrix<f64, R, C>,
    h: f64,
) -> SMatrix<f64, R, C> {
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) / (12.0 * h)
}

/// Scalar version of [`d_dt`].
pub fn d_dt_scalar(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) / (12.0 * h)
}

pub fn factorial(n: u32) -> f64 {
    (1..=n).map(f64::from).product()
}

/// Σ_{k=k0}^{29} (−1)^k θ^{2k−2·k0} w(k) / (2k + offset)!, summed smallest term first.
///
/// An evaluation independent of the crate's recurrences: each term is formed from its own
/// power and factorial. Factorials up to 22! are exact in f64; the terms with larger ones
/// are ≤ 3^22/23! ≈ 1.2e-12 (θ ≤ 3), so their few-ε relative errors are ~1e-27 absolute.
/// The first omitted term is ≤ 3^60/61! < 1e-55. The rounding error is ulp-level in
/// Σ|terms| ≤ sinh(θ)/θ ≤ 3.4 (θ ≤ 3).
pub fn taylor(theta: f64, k0: u32, offset: u32, w: impl Fn(u32) -> f64) -> f64 {
    (k0..30).rev().fold(0.0, |acc, k| {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        acc + sign * w(k) * theta.powi((2 * (k - k0)) as i32) / factorial(2 * k + offset)
    })
}

/// Reference (A, B, C) = (sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³) by independent Taylor sums.
pub fn reference_abc(theta: f64) -> (f64, f64, f64) {
    (
        taylor(theta, 0, 1, |_| 1.0),
        taylor(theta, 0, 2, |_| 1.0),
        taylor(theta, 0, 3, |_| 1.0),
    )
}

/// Reference ((A − 2B)/θ², (B − 3C)/θ²) = (Σ_{k≥1} (−1)^k 2k θ^{2k−2}/(2k+2)!,
/// Σ_{k≥1} (−1)^k 2k θ^{2k−2}/(2k+3)!): a different rearrangement from the crate's
/// [1/(2k+1)! − 2/(2k+2)!] form, since 1/(2k+1)! − 2/(2k+2)! = 2k/(2k+2)! etc.
pub fn reference_derivative_coefficients(theta: f64) -> (f64, f64) {
    (
        taylor(theta, 1, 2, |k| f64::from(2 * k)),
        taylor(theta, 1, 3, |k| f64::from(2 * k)),
    )
}

/// Reference D(θ) = (1 − (θ/2)cot(θ/2))/θ² = Σ_{n≥1} |B_{2n}| θ^{2n−2}/(2n)! (Bernoulli
/// numbers), seven terms. The first omitted term is |B_16|/16! θ^14 = 3.4e-13·θ^14 ≤ 2.1e-17
/// for θ ≤ 0.5; the rounding error is ulp-level in D ≈ 1/12.
pub fn reference_d(theta: f64) -> f64 {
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
pub fn twist_matrix(xi: &Twist) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&so3::hat(&xi.angular));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&xi.linear);
    m
}

pub fn hom(g: &Isometry3<f64>) -> Matrix4<f64> {
    g.to_homogeneous()
}

pub fn isometry(rotation_vector: Vector3<f64>, translation: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(translation),
        UnitQuaternion::from_scaled_axis(rotation_vector),
    )
}

/// A rotation matrix built by nalgebra (independently of `so3::exp`).
pub fn nalgebra_rotation(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), angle)
}

/// Fixed, non-special unit directions for the unit tests.
pub fn directions() -> Vec<Vector3<f64>> {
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
pub fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
        .prop_filter("inside the unit ball, away from 0", |v| {
            (0.1..=1.0).contains(&v.norm())
        })
        .prop_map(|v| v.normalize())
}

/// A vector whose norm is uniform in [lo, hi).
pub fn vector_with_norm(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), lo..hi).prop_map(|(u, n)| u * n)
}

/// A vector whose norm is log-uniform in [10^lo, 10^hi).
pub fn vector_with_log_norm(lo: f64, hi: f64) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), lo..hi).prop_map(|(u, l)| u * 10f64.powf(l))
}

/// A vector with components uniform in [−s, s).
pub fn any_vector(s: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-s..s, -s..s, -s..s).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Rotation vectors with |φ| < π − 1e-6: half tiny-to-moderate (log-uniform), half uniform.
pub fn rotation_vector_below_pi() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        vector_with_log_norm(-9.0, 0.0),
        vector_with_norm(0.0, PI - 1e-6)
    ]
}

/// Rotation vectors with |φ| ∈ [1e-6, 3], log-uniform, as asked for the Jacobian tests.
pub fn rotation_vector_1e_6_to_3() -> impl Strategy<Value = Vector3<f64>> {
    vector_with_log_norm(-6.0, 3f64.log10())
}

/// Rigid motions with rotation angle < π − 1e-3 and translation in [−2, 2]³, built by
/// nalgebra (not by `se3::exp`).
pub fn any_isometry() -> impl Strategy<Value = Isometry3<f64>> {
    (vector_with_norm(0.0, PI - 1e-3), any_vector(2.0)).prop_map(|(w, p)| isometry(w, p))
}

/// Twists with components in [−1, 1].
pub fn any_twist() -> impl Strategy<Value = Twist> {
    (any_vector(1.0), any_vector(1.0)).prop_map(|(w, v)| Twist::new(w, v))
}

pub fn any_six(s: f64) -> impl Strategy<Value = Vector6<f64>> {
    (any_vector(s), any_vector(s)).prop_map(|(a, b)| se3::stack(&a, &b))
}

/// The two sides of the switch at θ* = SERIES_THRESHOLD, θ± = θ*(1 ± 1e-9).
pub fn threshold_pair(threshold: f64) -> (f64, f64) {
    let below = threshold * (1.0 - 1e-9);
    let above = threshold * (1.0 + 1e-9);
    assert!(below < threshold && above >= threshold);
    (below, above)
}
