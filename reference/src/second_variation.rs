//! The out-of-plane stability of a circular arc clamped at both ends, from the second
//! variation of the inextensible Kirchhoff rod, discretised by finite elements (a conjugate
//! point test: the arc is stable while the second variation is positive definite).
//!
//! The arc of length L and curvature k (angle Θ = kL) is the equilibrium of a rod held at
//! its tip pose by a pure moment M = EI k and no force. Turn the director frame on the right,
//! R → R exp(ψ̂), ψ = (a, 0, c) out of the plane (a about the binormal-free axis x, c about
//! the tangent). With the Darboux vector κ = (0, k, 0) the curvature changes by
//! κ' − κ = (ψ' + κ × ψ) + (−½ ψ × ψ' + ½ ψ × (ψ × κ)) + O(ψ³) (from R_newᵀR_new'), so the
//! second variation of E = ∫ ½ κᵀKκ ds, K = diag(EI, EI, GJ), is
//!
//! E₂ = ∫ ½EI(a' + kc)² + ½GJ(c' − ka)² − ½EIk(c a' − a c') − ½EIk²(a² + c²) ds,
//!
//! on a(0) = c(0) = a(L) = c(L) = 0 (both ends clamped) and ∫ a ds = 0 (the tip's
//! out-of-plane displacement δp_y = −∫ a ds stays zero; the force, and so the constraint's
//! second-order term, is zero). In-plane variations (ψ_y) decouple and give ½∫EIψ_y'² ≥ 0.
//! The arc is stable out of the plane iff E₂ is positive definite there. Linear elements,
//! two-point Gauss quadrature (exact for the quadratic integrand), the constraint by
//! projection, a dense symmetric eigenvalue solve: second order in 1/N.
//!
//! Checked (`selfcheck::second_variation`) against the exact spectrum of the straight rod's
//! discrete operator and against the closed form's critical angle of one full turn.

use nalgebra::{DMatrix, DVector, SVector};

use crate::{RefResult, ReferenceError};

/// The smallest eigenvalue of E₂'s matrix on the admissible nodal values (interior a, c;
/// Euclidean metric), for an arc of angle `theta` \[rad\], length `length` \[m\], bending
/// and torsional stiffnesses `ei`, `gj` \[N·m²\] and `elements` linear elements (at least 2).
pub fn arc_out_of_plane_lowest(
    theta: f64,
    length: f64,
    ei: f64,
    gj: f64,
    elements: usize,
) -> RefResult<f64> {
    if elements < 2 || !(length > 0.0 && ei > 0.0 && gj > 0.0 && theta.is_finite()) {
        return Err(ReferenceError::InvalidInput(
            "second variation: elements ≥ 2, length, EI, GJ > 0, finite angle",
        ));
    }
    let k = theta / length;
    let h = length / elements as f64;
    let n = 2 * (elements - 1);
    let mut q = DMatrix::<f64>::zeros(n, n);
    let mut b = DVector::<f64>::zeros(n);
    // local vector u = (a_i, c_i, a_{i+1}, c_{i+1}); global index of node j's a is 2(j−1)
    let index =
        |node: usize, comp: usize| (node >= 1 && node < elements).then(|| 2 * (node - 1) + comp);
    let gauss = [0.5 - 0.5 / 3f64.sqrt(), 0.5 + 0.5 / 3f64.sqrt()];
    for e in 0..elements {
        let mut local = nalgebra::SMatrix::<f64, 4, 4>::zeros();
        for &xi in &gauss {
            let alpha = SVector::<f64, 4>::new(1.0 - xi, 0.0, xi, 0.0);
            let gamma = SVector::<f64, 4>::new(0.0, 1.0 - xi, 0.0, xi);
            let dalpha = SVector::<f64, 4>::new(-1.0 / h, 0.0, 1.0 / h, 0.0);
            let dgamma = SVector::<f64, 4>::new(0.0, -1.0 / h, 0.0, 1.0 / h);
            let v = dalpha + gamma * k;
            let w = dgamma - alpha * k;
            let sym =
                |x: &SVector<f64, 4>, y: &SVector<f64, 4>| x * y.transpose() + y * x.transpose();
            let m = v * v.transpose() * ei + w * w.transpose() * gj
                - sym(&gamma, &dalpha) * (0.5 * ei * k)
                + sym(&alpha, &dgamma) * (0.5 * ei * k)
                - (alpha * alpha.transpose() + gamma * gamma.transpose()) * (ei * k * k);
            local += m * (0.5 * h);
        }
        let globals = [index(e, 0), index(e, 1), index(e + 1, 0), index(e + 1, 1)];
        for (i, gi) in globals.iter().enumerate() {
            let Some(gi) = gi else { continue };
            for (j, gj_index) in globals.iter().enumerate() {
                if let Some(gj_index) = gj_index {
                    q[(*gi, *gj_index)] += local[(i, j)];
                }
            }
        }
        for node in [e, e + 1] {
            if let Some(i) = index(node, 0) {
                b[i] += 0.5 * h;
            }
        }
    }
    // P Q P + μ(I − P) with P = I − b bᵀ/|b|², μ far above Q's spectrum: the eigenvalues
    // are those of Q on b⊥ and μ
    let unit = &b / b.norm();
    let p = DMatrix::identity(n, n) - &unit * unit.transpose();
    let mu = 10.0 * q.amax() * n as f64;
    let reduced = &p * &q * &p + (DMatrix::identity(n, n) - &p) * mu;
    Ok(reduced
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min))
}

/// The first arc angle at which the clamped arc loses out-of-plane stability, by bisection
/// on the sign of the lowest eigenvalue in (`lo`, `hi`) \[rad\] to a relative 1e-5; the arc
/// must be stable at `lo` and unstable at `hi`.
pub fn critical_arc_angle(
    length: f64,
    ei: f64,
    gj: f64,
    elements: usize,
    lo: f64,
    hi: f64,
) -> RefResult<f64> {
    let stable = |theta: f64| -> RefResult<bool> {
        Ok(arc_out_of_plane_lowest(theta, length, ei, gj, elements)? > 0.0)
    };
    if !stable(lo)? || stable(hi)? {
        return Err(ReferenceError::NoBracket(
            "critical arc angle: stable at lo and unstable at hi",
        ));
    }
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > 1e-5 * hi {
        let mid = 0.5 * (lo + hi);
        if stable(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}
