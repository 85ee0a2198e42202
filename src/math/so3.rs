//! The rotation group SO(3): hat map, exponential, logarithm and left Jacobian.
//!
//! The coefficient functions of Rodrigues' formula lose accuracy to cancellation at small
//! angles, so each switches to its Taylor series below a stated threshold. Both sides of
//! every switch are tested.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Below this angle \[rad\] the coefficient functions use their Taylor series.
///
/// With ten series terms the truncation error at θ = 1 is below 1e-19 relative; above it
/// the closed forms lose at most ~4e-15 relative to cancellation (the derivative
/// coefficient (B − 3C)/θ² at θ = 1; A, B, C lose ~1e-15).
pub const SERIES_THRESHOLD: f64 = 1.0;

/// φ̂: the skew-symmetric matrix with φ̂ a = φ × a.
#[inline]
pub fn hat(phi: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(
        0.0, -phi.z, phi.y, //
        phi.z, 0.0, -phi.x, //
        -phi.y, phi.x, 0.0,
    )
}

/// The vector of a skew-symmetric matrix (inverse of [`hat`]); uses the skew part of `m`.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// Terms kept in the series (truncation below 1e-19 for θ < 1).
const TERMS: usize = 10;

/// 1/m! for m = 0..2·TERMS + 4, computed at compile time.
const fn inverse_factorials() -> [f64; 2 * TERMS + 5] {
    let mut out = [1.0; 2 * TERMS + 5];
    let mut m = 1;
    while m < out.len() {
        out[m] = out[m - 1] / m as f64;
        m += 1;
    }
    out
}

const INV_FACT: [f64; 2 * TERMS + 5] = inverse_factorials();

/// Coefficients of Σ_k (−1)^k θ^{2k}/(2k + offset)!, a polynomial in θ².
const fn rodrigues_series(offset: usize) -> [f64; TERMS] {
    let mut c = [0.0; TERMS];
    let mut k = 0;
    while k < TERMS {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k] = sign * INV_FACT[2 * k + offset];
        k += 1;
    }
    c
}

/// Coefficients of (A − 2B)/θ² (`offset` 1, `scale` 2) or (B − 3C)/θ² (2, 3) as
/// polynomials in θ²: Σ_{k≥1} (−1)^k θ^{2k−2} \[1/(2k+o)! − s/(2k+o+1)!\].
const fn derivative_series(offset: usize, scale: f64) -> [f64; TERMS] {
    let mut c = [0.0; TERMS];
    let mut k = 1;
    while k <= TERMS {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k - 1] = sign * (INV_FACT[2 * k + offset] - scale * INV_FACT[2 * k + offset + 1]);
        k += 1;
    }
    c
}

const SERIES_A: [f64; TERMS] = rodrigues_series(1);
const SERIES_B: [f64; TERMS] = rodrigues_series(2);
const SERIES_C: [f64; TERMS] = rodrigues_series(3);
const SERIES_DB: [f64; TERMS] = derivative_series(1, 2.0);
const SERIES_DC: [f64; TERMS] = derivative_series(2, 3.0);

/// Horner evaluation of Σ c_k x^k, x = θ², with only the terms θ needs: every series here
/// has |c_k| ≤ 1/(2k + 1)!, so after m terms the truncation is below θ^{2m}/(2m + 1)!, under
/// 1e-19 for θ < 0.01 with 4 terms (θ⁸/9! < 3e-22) and for θ < 0.1 with 5 (θ¹⁰/11! < 3e-18,
/// against values of order 1/12 or more: below 1e-16 relative). A chain of n = 50 turns by a
/// few hundredths of a radian per element: a third of the work of all ten terms.
#[inline]
fn horner(c: &[f64; TERMS], x: f64) -> f64 {
    let terms = if x < 1e-4 {
        4
    } else if x < 1e-2 {
        5
    } else {
        TERMS
    };
    c[..terms].iter().rev().fold(0.0, |acc, ck| acc * x + ck)
}

/// The Rodrigues coefficients (A, B, C) = (sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³).
#[inline]
pub fn rodrigues_coefficients(theta: f64) -> (f64, f64, f64) {
    if theta < SERIES_THRESHOLD {
        let t2 = theta * theta;
        (
            horner(&SERIES_A, t2),
            horner(&SERIES_B, t2),
            horner(&SERIES_C, t2),
        )
    } else {
        let (s, c) = theta.sin_cos();
        let t2 = theta * theta;
        (s / theta, (1.0 - c) / t2, (theta - s) / (t2 * theta))
    }
}

/// (B′(θ)/θ, C′(θ)/θ) = ((A − 2B)/θ², (B − 3C)/θ²), the radial derivatives of the
/// Rodrigues coefficients divided by θ (series below [`SERIES_THRESHOLD`]).
#[inline]
pub fn rodrigues_derivative_coefficients(theta: f64) -> (f64, f64) {
    if theta < SERIES_THRESHOLD {
        let t2 = theta * theta;
        (horner(&SERIES_DB, t2), horner(&SERIES_DC, t2))
    } else {
        let (a, b, c) = rodrigues_coefficients(theta);
        let t2 = theta * theta;
        ((a - 2.0 * b) / t2, (b - 3.0 * c) / t2)
    }
}

/// exp(φ̂) = I + A φ̂ + B φ̂² (Rodrigues), the rotation by |φ| about φ/|φ|.
pub fn exp(phi: &Vector3<f64>) -> Rotation3<f64> {
    let (a, b, _) = rodrigues_coefficients(phi.norm());
    let h = hat(phi);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + h * a + h * h * b)
}

/// log(R)∨: the rotation vector φ with |φ| ≤ π and exp(φ̂) = R.
///
/// Goes through the unit quaternion (Shepperd's method inside nalgebra), which stays
/// accurate near θ = π where the trace formula does not; at θ = π exactly either of the
/// two opposite vectors may be returned.
pub fn log(r: &Rotation3<f64>) -> Vector3<f64> {
    UnitQuaternion::from_rotation_matrix(r).scaled_axis()
}

/// The left Jacobian J_l(φ) = I + B φ̂ + C φ̂² of SO(3): (d/dt exp(φ̂)) exp(−φ̂) = (J_l φ̇)^.
pub fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let (_, b, c) = rodrigues_coefficients(phi.norm());
    let h = hat(phi);
    Matrix3::identity() + h * b + h * h * c
}

/// exp(φ̂) and J_l(φ) together, sharing the Rodrigues coefficients.
#[inline]
pub fn exp_and_left_jacobian(phi: &Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
    let t2 = phi.norm_squared();
    let (a, b, c) = rodrigues_coefficients(t2.sqrt());
    let h = hat(phi);
    // φ̂² = φφᵀ − θ²I, without the matrix product
    let h2 = phi * phi.transpose() - Matrix3::identity() * t2;
    (
        Matrix3::identity() + h * a + h2 * b,
        Matrix3::identity() + h * b + h2 * c,
    )
}

/// The inverse left Jacobian J_l⁻¹(φ) = I − ½ φ̂ + D φ̂², D = (1 − (θ/2) cot(θ/2))/θ².
///
/// Series for θ < 0.1 (five terms, truncation < 1e-19); singular at θ = 2π.
pub fn left_jacobian_inv(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let d = if theta < 0.1 {
        let t2 = theta * theta;
        1.0 / 12.0
            + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0 + t2 / 47900160.0)))
    } else {
        let half = 0.5 * theta;
        (1.0 - half / half.tan()) / (theta * theta)
    };
    let h = hat(phi);
    Matrix3::identity() - h * 0.5 + h * h * d
}

/// ∂(J_l(φ)ᵀ μ)/∂φ, the 3×3 derivative of the transposed left Jacobian applied to a fixed μ.
///
/// With J_lᵀ μ = μ − B φ×μ + C φ×(φ×μ):
/// ∂/∂φ = B μ̂ − (φ×μ)(B′/θ)φᵀ + C\[(φ·μ)I + φμᵀ − 2μφᵀ\] + (φ×(φ×μ))(C′/θ)φᵀ.
/// This is the diagonal block that a spherical joint in exponential coordinates adds to the
/// Newton matrix (design §3).
#[inline]
pub fn left_jacobian_t_derivative(phi: &Vector3<f64>, mu: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let (_, b, c) = rodrigues_coefficients(theta);
    let (db, dc) = rodrigues_derivative_coefficients(theta);
    let pxm = phi.cross(mu);
    let ppm = phi.cross(&pxm);
    // the three outer products with φᵀ as one: (C′/θ (φ×(φ×μ)) − B′/θ (φ×μ) − 2Cμ) φᵀ
    let mut m = hat(mu) * b
        + (ppm * dc - pxm * db - mu * (2.0 * c)) * phi.transpose()
        + phi * (mu.transpose() * c);
    let d = c * phi.dot(mu);
    for i in 0..3 {
        m[(i, i)] += d;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full ten-term series, accurate to 1e-19 for θ < 1.
    fn full(c: &[f64; TERMS], x: f64) -> f64 {
        c.iter().rev().fold(0.0, |acc, ck| acc * x + ck)
    }

    /// The shortened series agree with all ten terms to 1 ulp-ish (2ε relative) just below
    /// each switch (θ = 0.01 and 0.1, where their truncation is largest) and above it; a
    /// series cut one term shorter (θ⁸/9! = 2.8e-14 relative at θ = 0.1) would fail.
    #[test]
    fn shortened_series_match_the_full_series() {
        for theta in [0.01 - 1e-12, 0.01, 0.1 - 1e-12, 0.1, 0.05, 1e-3, 0.5] {
            let x = theta * theta;
            for c in [&SERIES_A, &SERIES_B, &SERIES_C, &SERIES_DB, &SERIES_DC] {
                let (short, long) = (horner(c, x), full(c, x));
                assert!(
                    (short - long).abs() <= 2.0 * f64::EPSILON * long.abs(),
                    "θ = {theta}: {short:e} against {long:e}"
                );
            }
        }
    }
}
