//! Stability on a constraint manifold, dense: the second-order condition of an equilibrium
//! held by equality constraints (the contacts that carry a force, a held tip), for the
//! contact problem (`docs/contact.md` §2b).
//!
//! At a constrained equilibrium ∇E = Σ λ_c ∇c_c, the state is a strict local minimum of E
//! on {c = 0} when the Hessian of the Lagrangian L = E − Σ λ_c c_c is positive definite on
//! the constraints' tangent space null(A), A = ∂c/∂θ, and not one when it has a negative
//! eigenvalue there (Nocedal & Wright, *Numerical Optimization*, 2nd ed., Thms 12.5–12.6;
//! with strict complementarity, λ_c > 0 on every active contact, the inequality problem's
//! condition is this one). So: Z an orthonormal basis of null(A) (the eigenvectors of AᵀA
//! whose eigenvalues are below 10⁻¹² of its largest, i.e. A's singular values below 10⁻⁶
//! of its largest), and the inertia of ZᵀHZ by its symmetric eigen-decomposition.
//!
//! O(N³): the contact problem's ∇²L is not block tridiagonal (the contacts' curvature terms
//! J_xᵀ H_φ J_x couple every joint proximal to the contact), so this is the dense
//! counterpart of `reduced`'s O(N) count, for the tens to hundreds of coordinates of a
//! contact case.

use nalgebra::{DMatrix, DVector};

use super::super::report::Stability;

/// A verdict on a constraint manifold and, when unstable, the most unstable direction.
pub(crate) struct Constrained {
    pub(crate) stability: Stability,
    /// The lowest eigenvector of ZᵀHZ mapped back, Z v (unit length, in null(A)).
    pub(crate) direction: Option<DVector<f64>>,
}

/// An orthonormal basis of null(A) in ℝⁿ (the columns), from AᵀA's eigenvectors.
fn null_space(a: &DMatrix<f64>, n: usize) -> DMatrix<f64> {
    if a.nrows() == 0 {
        return DMatrix::identity(n, n);
    }
    let eig = (a.transpose() * a).symmetric_eigen();
    let top = eig.eigenvalues.amax();
    let keep: Vec<usize> = (0..n)
        .filter(|&i| eig.eigenvalues[i] <= 1e-12 * top)
        .collect();
    DMatrix::from_fn(n, keep.len(), |r, c| eig.eigenvectors[(r, keep[c])])
}

/// The verdict of the Hessian of the Lagrangian `h` (N × N; its symmetric part) on
/// null(`a`) (m × N): neutral when its lowest eigenvalue is within `threshold` of zero.
pub(crate) fn constrained_verdict(
    h: &DMatrix<f64>,
    a: &DMatrix<f64>,
    threshold: f64,
) -> Constrained {
    let n = h.nrows();
    let z = null_space(a, n);
    if z.ncols() == 0 {
        return Constrained {
            stability: Stability::NotAssessed(
                "with obstacles: the contacts and the tip hold every direction",
            ),
            direction: None,
        };
    }
    let sym = (h + h.transpose()) * 0.5;
    let reduced = z.transpose() * sym * &z;
    let eig = reduced.symmetric_eigen();
    let (lowest, min_eigenvalue) = eig
        .eigenvalues
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let negative = eig.eigenvalues.iter().filter(|v| **v < -threshold).count();
    let stability = if min_eigenvalue.abs() <= threshold {
        Stability::Neutral { min_eigenvalue }
    } else if negative == 0 {
        Stability::Stable { min_eigenvalue }
    } else {
        Stability::Unstable {
            min_eigenvalue,
            negative,
        }
    };
    let direction = (negative > 0).then(|| {
        let v = &z * eig.eigenvectors.column(lowest);
        let norm = v.norm();
        v / norm
    });
    Constrained {
        stability,
        direction,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saddle_held_along_its_falling_direction_is_stable() {
        // E = ½(x² − y²): unstable; held to y = 0 it is a minimum on the line
        let h = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let free = constrained_verdict(&h, &DMatrix::zeros(0, 2), 1e-12);
        assert!(matches!(
            free.stability,
            Stability::Unstable { negative: 1, .. }
        ));
        let dir = free.direction.expect("direction");
        assert!((dir[1].abs() - 1.0).abs() < 1e-12, "{dir}");
        let held = constrained_verdict(&h, &DMatrix::from_row_slice(1, 2, &[0.0, 1.0]), 1e-12);
        assert!(
            matches!(held.stability, Stability::Stable { min_eigenvalue } if (min_eigenvalue - 1.0).abs() < 1e-12)
        );
        // held along x + y = 0 instead: the reduced curvature along (1, −1)/√2 is 0: neutral
        let diagonal = constrained_verdict(&h, &DMatrix::from_row_slice(1, 2, &[1.0, 1.0]), 1e-12);
        assert!(matches!(diagonal.stability, Stability::Neutral { .. }));
    }
}
