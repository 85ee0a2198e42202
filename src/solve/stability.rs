//! Stability of an equilibrium under conservative loads \[design §7\]: the energy Hessian,
//! reduced to the constraints' tangent space, must be positive definite.
//!
//! For a dead tip force and weight, K = ∂τ/∂θ is the Hessian of the potential energy. For
//! a clamped tip, the Hessian of the Lagrangian at the solution is sym(K) (the second
//! derivative of log(g g_t⁻¹) at e = 0 contributes −½ ad, which symmetrises K_J), reduced
//! to null(J); for a pin, null(J_p). The reduction uses the projector P = I − Aᵀ(AAᵀ)⁻¹A:
//! the eigenvalues of P H P + μ(I − P) with μ above H's spectrum are those of Zᵀ H Z plus μ.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::loads::point_velocity_map;
use super::params::SolveParams;
use super::report::{Stability, State};
use super::system::{active_components, Kind, System};
use super::tangent::Tangent;

/// A stability verdict and, when unstable, the most unstable direction in θ.
pub(crate) struct Assessment {
    pub(crate) stability: Stability,
    pub(crate) direction: Option<DVector<f64>>,
}

fn not_assessed(reason: &'static str) -> Assessment {
    Assessment {
        stability: Stability::NotAssessed(reason),
        direction: None,
    }
}

/// Assesses the equilibrium x of `system` (dense, O(N³); limited by `max_stability_size`).
pub(crate) fn assess(system: &System, x: &State, params: &SolveParams) -> Assessment {
    if !params.assess_stability {
        return not_assessed("stability assessment is switched off");
    }
    if x.q.len() > params.max_stability_size {
        return not_assessed("too many coordinates for the dense stability check");
    }
    let constraint = match system.kind {
        Kind::Load => {
            if !system.loads.is_conservative(system.model.is_planar()) {
                return not_assessed(
                    "the load is not conservative (a follower load, or a couple on a spatial rod)",
                );
            }
            None
        }
        Kind::Guide(..) => {
            return not_assessed(
                "not assessed for a sliding guide (the free length enters the Hessian)",
            )
        }
        Kind::Pose(_) | Kind::Pin(_) => Some(()),
    };
    let ev = system.eval(x, 1.0);
    let k = Tangent::new(&ev.stiffness, &ev.kin, &ev.load_state).to_dense();
    let h = (&k + k.transpose()) * 0.5;
    let n = h.nrows();
    // A positive definite H is positive definite on every subspace: Cholesky (N³/3) settles
    // the common case; the smallest eigenvalue then comes from inverse iteration on H (for a
    // held tip a lower bound of the reduced one).
    if let Some(chol) = h.clone().cholesky() {
        let mut v = DVector::from_element(n, 1.0 / (n as f64).sqrt());
        let mut estimate = 0.0;
        for _ in 0..30 {
            let w = chol.solve(&v);
            let norm = w.norm();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            estimate = 1.0 / norm;
            v = w / norm;
        }
        return Assessment {
            stability: Stability::Stable {
                min_eigenvalue: estimate,
            },
            direction: None,
        };
    }
    let m = match (constraint, system.kind) {
        (Some(()), Kind::Pin(_)) => {
            let lam = point_velocity_map(&ev.kin.tip.position);
            let rows: &[usize] = if system.model.is_planar() {
                &[0, 2]
            } else {
                &[0, 1, 2]
            };
            let a = DMatrix::from_fn(rows.len(), n, |i, j| (lam * ev.kin.columns[j])[rows[i]]);
            reduce(&h, &a)
        }
        (Some(()), _) => {
            let rows = active_components(system.model);
            let a = DMatrix::from_fn(rows.len(), n, |i, j| ev.kin.columns[j][rows[i]]);
            reduce(&h, &a)
        }
        _ => Some(h),
    };
    let Some(m) = m else {
        return not_assessed("the constraint Jacobian is rank deficient");
    };
    let eig = SymmetricEigen::new(m);
    let scale = eig.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let (imin, &min_eigenvalue) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &0.0));
    let negative = eig
        .eigenvalues
        .iter()
        .filter(|&&v| v < -1e-10 * scale)
        .count();
    if negative == 0 {
        Assessment {
            stability: Stability::Stable { min_eigenvalue },
            direction: None,
        }
    } else {
        Assessment {
            stability: Stability::Unstable {
                min_eigenvalue,
                negative,
            },
            direction: Some(eig.eigenvectors.column(imin).into_owned()),
        }
    }
}

/// P H P + μ(I − P), P = I − Aᵀ(AAᵀ)⁻¹A, μ = 2·(1 + max|H|·N).
fn reduce(h: &DMatrix<f64>, a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = h.nrows();
    let aat = a * a.transpose();
    let inv = aat.try_inverse()?;
    let proj = DMatrix::identity(n, n) - a.transpose() * inv * a;
    let mu = 2.0 * (1.0 + h.amax() * n as f64);
    let range = DMatrix::identity(n, n) - &proj;
    Some(&proj * h * &proj + range * mu)
}
