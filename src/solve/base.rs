//! What holds the base: a clamp (the default), a pin (ball joint), a guide (a carriage
//! sliding along an axis of the base frame under a dead load and a spring), or nothing.
//!
//! A base other than a clamp is solved as the clamped problem with the base frame's free
//! motion as outer unknowns u: the base turned by φ (pin, free) and moved by v (free) or by
//! s along the guide's axis a. With E*(u) the energy of the clamped equilibrium at base u
//! (elastic energy plus the potential of the dead loads and weight), the moment M and force
//! f the support applies to the rod at the base are its derivatives (virtual work):
//!
//!   ∂E*/∂φ = M,   ∂E*/∂v = f   (base axes, M about the base point),
//!
//! so the base condition is ∂E*/∂u = 0: M = 0 (pin), \[M; f\] = 0 (free),
//! aᵀf − P + k s = 0 (guide: the carriage's dead load P and spring k along a). Its Jacobian
//! H = ∂²E*/∂u² is the Schur complement of the clamped rod's Hessian in the Hessian of the
//! whole system, so by Haynsworth's inertia additivity the equilibrium is stable when the
//! clamped one is and H is positive definite (`docs/solver.md` §8).

use nalgebra::{DMatrix, Vector3};

use super::error::SolveError;
use super::problem::{LoadFrame, Problem, TipCondition};
use super::report::Stability;

/// The condition at the rod's base, in the base frame B of
/// [`Problem::world_from_base`](super::Problem::world_from_base).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum BaseCondition {
    /// The base frame is clamped at `world_from_base` (the default).
    #[default]
    Clamp,
    /// A ball joint: the base point is held at `world_from_base`'s origin, the rod is free
    /// to turn there (zero base moment). `world_from_base`'s rotation is the starting guess;
    /// where the rotation is not determined (a rod pinned at both ends with no load off the
    /// line between the pins: the turn about that line) the one nearest it is kept.
    Pin,
    /// A carriage sliding without friction along `axis` (base frame) with the base frame's
    /// rotation held: the force along the axis the rod puts on the carriage balances the dead
    /// load `force` along it and the spring −k s, s the carriage's travel from
    /// `world_from_base` \[m\].
    Guide {
        /// The sliding axis in B (normalised; any nonzero vector).
        axis: Vector3<f64>,
        /// P \[N\], the dead load on the carriage along `axis`.
        force: f64,
        /// k \[N/m\] ≥ 0, a spring (or position motor) holding the carriage at its start.
        stiffness: f64,
    },
    /// Nothing holds the base (zero base wrench): only a held tip (pose, guide) or a pin
    /// with gravity determines the rod's place. `world_from_base` is the starting guess.
    Free,
}

impl BaseCondition {
    /// The condition's name, as the case format spells it.
    pub fn name(&self) -> &'static str {
        match self {
            BaseCondition::Clamp => "clamp",
            BaseCondition::Pin => "pin",
            BaseCondition::Guide { .. } => "guide",
            BaseCondition::Free => "free",
        }
    }

    /// Whether the base applies no moment to the rod (pin, free).
    pub fn frees_rotation(&self) -> bool {
        matches!(self, BaseCondition::Pin | BaseCondition::Free)
    }
}

/// Refuses base conditions that cannot have an equilibrium or are ill-formed, naming the
/// field: a free base with a loaded tip (nothing holds the rod: a mechanism with six zero
/// stiffness directions), a guide's axis, load or spring out of range.
pub(crate) fn check(problem: &Problem) -> Result<(), SolveError> {
    let invalid = |field: &'static str, message: String| SolveError::Invalid { field, message };
    match problem.base {
        BaseCondition::Clamp | BaseCondition::Pin => Ok(()),
        BaseCondition::Free => match problem.tip {
            TipCondition::Load { .. } => Err(invalid(
                "base.hold",
                "a free base with a loaded tip is not held anywhere: the rod is a mechanism (it can move as a rigid body without any force); hold the base (clamp, pin, guide) or the tip (pose, pin, guide)".into(),
            )),
            TipCondition::Pin(_) if problem.gravity.norm() == 0.0 => Err(invalid(
                "base.hold",
                "a free base with a pinned tip and no gravity is a mechanism (the rod turns freely about the pin); add gravity, pin or clamp the base, or clamp the tip".into(),
            )),
            _ => Ok(()),
        },
        BaseCondition::Guide {
            axis,
            force,
            stiffness,
        } => {
            if !(axis.iter().all(|a| a.is_finite()) && axis.norm() > 0.0) {
                return Err(invalid(
                    "base.guide.axis",
                    format!("must be 3 finite numbers, not all zero, got {axis:?}"),
                ));
            }
            if !force.is_finite() {
                return Err(invalid(
                    "base.guide.force",
                    format!("must be a finite number, got {force}"),
                ));
            }
            if !(stiffness.is_finite() && stiffness >= 0.0) {
                return Err(invalid(
                    "base.guide.stiffness",
                    format!("must be a non-negative finite number, got {stiffness}"),
                ));
            }
            Ok(())
        }
    }
}

/// Whether the energy argument (∂E*/∂u the base wrench, H symmetric) holds: no follower
/// load.
pub(crate) fn conservative(problem: &Problem) -> bool {
    !matches!(
        problem.tip,
        TipCondition::Load {
            frame: LoadFrame::Tip,
            ..
        }
    )
}

/// |λ| of H below this (scaled by EI/L), plus 1e-9·max|λ| for the rounding of the stiffest
/// direction, is zero within the central differences' error (≈ 1e-6, see `base_outer::STEP`): a
/// neutral direction of the base (the turn about the line between two pins with nothing off
/// it).
pub(super) const NEUTRAL: f64 = 1e-5;

/// The neutral band of H's eigenvalues (see [`NEUTRAL`]).
fn band(values: &[f64]) -> f64 {
    NEUTRAL + 1e-9 * values.iter().fold(0.0f64, |a, l| a.max(l.abs()))
}

/// The stability of the whole system from the clamped rod's verdict and H's eigenvalues
/// (Haynsworth: In(H_total) = In(H_clamped) + In(H)); H's are scaled back to N·m/rad².
pub(super) fn combined(inner: &Stability, h: &[f64], scale: f64) -> Stability {
    let band = band(h);
    let negative = h.iter().filter(|l| **l < -band).count();
    let least = h.iter().copied().fold(f64::INFINITY, f64::min) * scale;
    match *inner {
        Stability::Unstable {
            min_eigenvalue,
            negative: n,
        } => Stability::Unstable {
            min_eigenvalue: min_eigenvalue.min(least),
            negative: n + negative,
        },
        Stability::NotAssessed(why) => Stability::NotAssessed(why),
        Stability::Stable { min_eigenvalue } | Stability::Neutral { min_eigenvalue } => {
            if negative > 0 {
                Stability::Unstable {
                    min_eigenvalue: least,
                    negative,
                }
            } else if h.iter().any(|l| l.abs() <= band)
                || matches!(inner, Stability::Neutral { .. })
            {
                Stability::Neutral {
                    min_eigenvalue: min_eigenvalue.min(least),
                }
            } else {
                Stability::Stable {
                    min_eigenvalue: min_eigenvalue.min(least),
                }
            }
        }
    }
}

/// What the base's freedom takes off the clamped rod's tip stiffness K_c: with W = ∂E/∂x
/// (x the tip's motion) and r·EI/L = ∂E/∂u, the base follows a tip motion δx by
/// H δu = −Bᵀδx/(EI/L) (B = ∂W/∂u; the mixed derivatives are symmetric, x and u moving
/// different ends), so K = K_c − B H⁺ Bᵀ/(EI/L), H⁺ the pseudo-inverse over H's non-neutral
/// directions (a neutral turn carries no load).
pub(super) fn reduction(
    eig: &nalgebra::SymmetricEigen<f64, nalgebra::Dyn>,
    b: &DMatrix<f64>,
    scale: f64,
) -> nalgebra::Matrix6<f64> {
    let band = band(eig.eigenvalues.as_slice());
    let mut k = nalgebra::Matrix6::zeros();
    for (i, lambda) in eig.eigenvalues.iter().enumerate() {
        if lambda.abs() > band {
            let bv =
                nalgebra::Vector6::from_iterator((b * eig.eigenvectors.column(i)).iter().copied());
            k += bv * bv.transpose() / (lambda * scale);
        }
    }
    k
}
