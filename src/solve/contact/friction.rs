//! Coulomb friction at one contact: the Alart–Curnier equation of the tangential force and
//! its generalised Jacobian \[contact.md §2a\].
//!
//! | symbol | identifier |
//! |---|---|
//! | T = \[t₁ t₂\], an orthonormal basis of the plane ⟂ n | [`basis`] |
//! | s = Tᵀ(x_c − a_c), the slip since the anchor a_c | `eval::evaluate` |
//! | F_t = λ_t − proj_{‖·‖ ≤ μλ_n⁺}(λ_t − κ s̃), s̃ = s + ελ_t | [`coulomb`] |
//! | dF_t = A_s δs + A_t δλ_t + a_n δλ_n | [`Coulomb`] |
//!
//! F_t = 0 is Coulomb's law for the incremental slip s: inside the disc (stick) it reads
//! s̃ = 0; on its edge (slip) ‖λ_t‖ = μλ_n with λ_t along −s (λ_t − κs̃ and λ_t point the same
//! way only when s̃ is opposite to λ_t).

use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

/// An orthonormal basis T = \[t₁ t₂\] of the plane normal to the unit vector `n`, the same
/// for the same n: t₁ = normalize(a × n) with a the axis least aligned with n, t₂ = n × t₁.
pub(crate) fn basis(n: &Vector3<f64>) -> Matrix3x2<f64> {
    let a = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vector3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = a.cross(n).normalize();
    let t2 = n.cross(&t1);
    Matrix3x2::from_columns(&[t1, t2])
}

/// F_t and its generalised Jacobian at one contact.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Coulomb {
    /// F_t \[N\].
    pub(crate) residual: Vector2<f64>,
    /// A_s = ∂F_t/∂s \[N/m\].
    pub(crate) a_s: Matrix2<f64>,
    /// A_t = ∂F_t/∂λ_t.
    pub(crate) a_t: Matrix2<f64>,
    /// a_n = ∂F_t/∂λ_n.
    pub(crate) a_n: Vector2<f64>,
    /// Whether the contact sticks (‖y‖ ≤ μλ_n⁺).
    pub(crate) sticks: bool,
}

/// F_t = λ_t − proj_{‖·‖ ≤ r}(y), y = λ_t − κ s̃, s̃ = s + ελ_t, r = μ max(λ_n, 0), and an
/// element of its generalised Jacobian:
///
/// ```text
/// stick (‖y‖ ≤ r):  F_t = κ s̃,          dF_t = κ δs + κε δλ_t
/// slip  (‖y‖ > r):  F_t = λ_t − r ŷ,    dF_t = [I − ρ(1 − κε)P] δλ_t + ρκP δs − μŷ δλ_n,
///                   ŷ = y/‖y‖, ρ = r/‖y‖, P = I − ŷŷᵀ   (the μŷ term where λ_n ≥ 0)
/// ```
pub(crate) fn coulomb(
    lambda_n: f64,
    lambda_t: &Vector2<f64>,
    slip: &Vector2<f64>,
    mu: f64,
    kappa: f64,
    eps: f64,
) -> Coulomb {
    let s = slip + lambda_t * eps;
    let y = lambda_t - s * kappa;
    let r = mu * lambda_n.max(0.0);
    let norm = y.norm();
    if norm <= r {
        return Coulomb {
            residual: s * kappa,
            a_s: Matrix2::identity() * kappa,
            a_t: Matrix2::identity() * (kappa * eps),
            a_n: Vector2::zeros(),
            sticks: true,
        };
    }
    let yhat = y / norm;
    let rho = r / norm;
    let p = Matrix2::identity() - yhat * yhat.transpose();
    Coulomb {
        residual: lambda_t - yhat * r,
        a_s: p * (rho * kappa),
        a_t: Matrix2::identity() - p * (rho * (1.0 - kappa * eps)),
        a_n: if lambda_n >= 0.0 {
            -yhat * mu
        } else {
            Vector2::zeros()
        },
        sticks: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_basis_is_orthonormal_and_normal_to_n() {
        for n in [
            Vector3::x(),
            -Vector3::z(),
            Vector3::new(0.3, -0.5, 0.8).normalize(),
        ] {
            let t = basis(&n);
            assert!((t.transpose() * t - Matrix2::identity()).amax() < 1e-15);
            assert!((t.transpose() * n).amax() < 1e-15);
        }
    }

    #[test]
    fn the_jacobian_matches_central_differences_in_stick_and_slip() {
        // away from the disc's edge F_t is smooth: its Jacobian against central differences
        let (mu, kappa, eps) = (0.4, 50.0, 1e-3);
        let cases = [
            (2.0, Vector2::new(0.1, -0.2), Vector2::new(1e-3, 2e-3)), // stick
            (2.0, Vector2::new(0.3, 0.5), Vector2::new(-0.02, 0.01)), // slip
        ];
        let mut regimes = Vec::new();
        for (ln, lt, s) in cases {
            let c = coulomb(ln, &lt, &s, mu, kappa, eps);
            regimes.push(c.sticks);
            let h = 1e-7;
            for k in 0..2 {
                let e = Vector2::from_fn(|i, _| if i == k { h } else { 0.0 });
                let ds = (coulomb(ln, &lt, &(s + e), mu, kappa, eps).residual
                    - coulomb(ln, &lt, &(s - e), mu, kappa, eps).residual)
                    / (2.0 * h);
                let dt = (coulomb(ln, &(lt + e), &s, mu, kappa, eps).residual
                    - coulomb(ln, &(lt - e), &s, mu, kappa, eps).residual)
                    / (2.0 * h);
                assert!((ds - c.a_s.column(k)).amax() < 1e-6, "{ds} vs {}", c.a_s);
                assert!((dt - c.a_t.column(k)).amax() < 1e-6, "{dt} vs {}", c.a_t);
            }
            let dn = (coulomb(ln + 1e-7, &lt, &s, mu, kappa, eps).residual
                - coulomb(ln - 1e-7, &lt, &s, mu, kappa, eps).residual)
                / 2e-7;
            assert!((dn - c.a_n).amax() < 1e-6, "{dn} vs {}", c.a_n);
        }
        assert_eq!(regimes, vec![true, false]);
    }

    #[test]
    fn a_solution_is_coulombs_law() {
        // slip: λ_t on the disc's edge, opposite to the slip → F_t = 0
        let (mu, kappa) = (0.5, 10.0);
        let s = Vector2::new(0.03, -0.04);
        let lt = -s.normalize() * (mu * 2.0);
        assert!(coulomb(2.0, &lt, &s, mu, kappa, 0.0).residual.amax() < 1e-15);
        // the same force along the slip is no solution
        assert!(coulomb(2.0, &(-lt), &s, mu, kappa, 0.0).residual.norm() > 0.4);
        // stick: no slip, any force inside the disc
        let inside = Vector2::new(0.3, 0.2);
        assert!(
            coulomb(2.0, &inside, &Vector2::zeros(), mu, kappa, 0.0)
                .residual
                .amax()
                < 1e-15
        );
    }
}
