//! The elastic energy of one joint as a function of the orientations of the two bodies it
//! joins (`docs/solver.md` §2.2).
//!
//! A spherical joint between body a (proximal, orientation R_a) and body b (distal, R_b)
//! has rotation vector φ = log(R_aᵀR_b) and energy U = ½ φᵀKφ, K = diag(EI_x, EI_y, GJ)/δ.
//! Perturbing both bodies on the right, R_a exp(â), R_b exp(b̂):
//!
//! - exp(−â) Q₀ = Q₀ exp(ĉ) with c = −Q₀ᵀa (Q₀ = exp(φ̂), exactly), so the relative rotation
//!   is Q₀ exp(ĉ) exp(b̂) = Q₀ exp(w), w = c + b + ½ c × b + O(3) (Baker–Campbell–Hausdorff);
//! - V(w) = U(log(Q₀ exp(ŵ))) has gradient ν = J_r⁻ᵀ(φ) K φ and Hessian
//!   H_V = −½ ν̂ + J_r⁻ᵀ (K − D) J_r⁻¹, D = ∂(J_l(φ) ν)/∂φ at fixed ν (because
//!   ∇V(w) = J_r(w)ᵀ J_r(φ(w))⁻ᵀ K φ(w) and dφ/dw = J_r⁻¹(φ) at w = 0);
//! - hence, in (a, b): g_a = −Q₀ ν, g_b = ν, H_aa = Q₀ H_V Q₀ᵀ, H_bb = H_V,
//!   H_ab = −Q₀ (H_V − ½ ν̂), the −½ν̂ from the ½ c × b of the product.
//!
//! H_V is symmetric (it is a Hessian); the formula's antisymmetric parts cancel, so the
//! symmetric part is taken to drop their rounding.
//!
//! | symbol | identifier |
//! |---|---|
//! | J_r⁻¹(φ) = J_l⁻¹(−φ) | `right_inverse` |
//! | ν | [`JointTerms::gradient_b`] |
//! | H_aa, H_ab, H_bb | [`JointTerms::aa`], [`JointTerms::ab`], [`JointTerms::bb`] |

use nalgebra::{Matrix3, Vector3};

use crate::math::so3;

/// Gradient and Hessian blocks of one joint's elastic energy in the right perturbations
/// (a, b) of the two bodies it joins.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointTerms {
    /// ∂U/∂a.
    pub(crate) gradient_a: Vector3<f64>,
    /// ∂U/∂b = ν.
    pub(crate) gradient_b: Vector3<f64>,
    /// ∂²U/∂a².
    pub(crate) aa: Matrix3<f64>,
    /// ∂²U/∂a∂b (rows a, columns b).
    pub(crate) ab: Matrix3<f64>,
    /// ∂²U/∂b².
    pub(crate) bb: Matrix3<f64>,
}

/// The terms of a spherical joint with rotation vector φ and stiffnesses K = diag(k).
pub(crate) fn spherical(phi: &Vector3<f64>, k: &Vector3<f64>) -> JointTerms {
    rotation_terms(phi, &k.component_mul(phi), &Matrix3::from_diagonal(k))
}

/// The terms of any energy U(φ) of the relative rotation, given its gradient u = ∂U/∂φ and
/// Hessian U″ at φ: the same formulas with Kφ → u and K → U″ (ν = J_r⁻ᵀu,
/// H_V = −½ν̂ + J_r⁻ᵀ(U″ − D)J_r⁻¹).
pub(crate) fn rotation_terms(
    phi: &Vector3<f64>,
    u: &Vector3<f64>,
    hessian: &Matrix3<f64>,
) -> JointTerms {
    let right_inverse = so3::left_jacobian_inv(&-phi);
    let nu = right_inverse.transpose() * u;
    // D = ∂(J_l(φ)ν)/∂φ = −[∂(J_l(x)ᵀν)/∂x] at x = −φ, since J_l(φ) = J_l(−φ)ᵀ
    let d = -so3::left_jacobian_t_derivative(&-phi, &nu);
    let raw = right_inverse.transpose() * (hessian - d) * right_inverse;
    let hv = (raw + raw.transpose()) * 0.5;
    let q = so3::exp(phi).into_inner();
    JointTerms {
        gradient_a: -(q * nu),
        gradient_b: nu,
        aa: q * hv * q.transpose(),
        ab: -(q * (hv - so3::hat(&nu) * 0.5)),
        bb: hv,
    }
}
