//! The rotation group SO(3): hat map, exponential, logarithm and left Jacobian.
//!
//! The coefficient functions of Rodrigues' formula lose accuracy to cancellation at small
//! angles, so each switches to its Taylor series below a stated threshold. Both sides of
//! every switch are tested.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Below this angle [rad] the coefficient functions use their Taylor series.
///
/// With 12 series terms the truncation error at θ = 1 is below 1e-25; above it the closed
/// forms lose at most ~1e-15 relative to cancellation.
pub const SERIES_THRESHOLD: f64 = 1.0;

/// φ̂: the skew-symmetric matrix with φ̂ a = φ × a.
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

/// Sums Σ_k (−1)^k θ^{2k} / (2k + offset)! for k = 0..12.
fn alternating_series(theta_sq: f64, offset: u32) -> f64 {
    let mut term = 1.0 / (1..=offset).map(f64::from).product::<f64>();
    let mut sum = term;
    for k in 1..12u32 {
        let a = f64::from(2 * k + offset - 1);
        let b = f64::from(2 * k + offset);
        term *= -theta_sq / (a * b);
        sum += term;
    }
    sum
}

/// The Rodrigues coefficients (A, B, C) = (sin θ/θ, (1 − cos θ)/θ², (θ − sin θ)/θ³).
pub fn rodrigues_coefficients(theta: f64) -> (f64, f64, f64) {
    if theta < SERIES_THRESHOLD {
        let t2 = theta * theta;
        (
            alternating_series(t2, 1),
            alternating_series(t2, 2),
            alternating_series(t2, 3),
        )
    } else {
        let (s, c) = theta.sin_cos();
        let t2 = theta * theta;
        (s / theta, (1.0 - c) / t2, (theta - s) / (t2 * theta))
    }
}

/// (B′(θ)/θ, C′(θ)/θ) = ((A − 2B)/θ², (B − 3C)/θ²), the radial derivatives of the
/// Rodrigues coefficients divided by θ (series below [`SERIES_THRESHOLD`]).
pub fn rodrigues_derivative_coefficients(theta: f64) -> (f64, f64) {
    if theta < SERIES_THRESHOLD {
        // (A − 2B)/θ² = Σ_{k≥1} (−1)^k θ^{2k−2} [1/(2k+1)! − 2/(2k+2)!], likewise (B − 3C)/θ².
        let t2 = theta * theta;
        let (mut db, mut dc) = (0.0, 0.0);
        let mut pow = 1.0; // θ^{2k−2}
        let mut sign = -1.0;
        let mut fact = 1.0; // (2k+1)! running, starting at 3! for k = 1
        for k in 1..13u32 {
            let f1 = {
                fact *= f64::from(2 * k) * f64::from(2 * k + 1);
                fact
            }; // (2k+1)!
            let f2 = f1 * f64::from(2 * k + 2);
            let f3 = f2 * f64::from(2 * k + 3);
            db += sign * pow * (1.0 / f1 - 2.0 / f2);
            dc += sign * pow * (1.0 / f2 - 3.0 / f3);
            pow *= t2;
            sign = -sign;
        }
        (db, dc)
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
/// ∂/∂φ = B μ̂ − (φ×μ)(B′/θ)φᵀ + C[(φ·μ)I + φμᵀ − 2μφᵀ] + (φ×(φ×μ))(C′/θ)φᵀ.
/// This is the diagonal block that a spherical joint in exponential coordinates adds to the
/// Newton matrix (design §3).
pub fn left_jacobian_t_derivative(phi: &Vector3<f64>, mu: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let (_, b, c) = rodrigues_coefficients(theta);
    let (db, dc) = rodrigues_derivative_coefficients(theta);
    let pxm = phi.cross(mu);
    let ppm = phi.cross(&pxm);
    hat(mu) * b - pxm * phi.transpose() * db
        + (Matrix3::identity() * phi.dot(mu) + phi * mu.transpose() - mu * phi.transpose() * 2.0)
            * c
        + ppm * phi.transpose() * dc
}
