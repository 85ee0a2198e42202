//! What a solve returns: the state to warm-start from, the results in W, and a report.

use nalgebra::{DVector, Isometry3, Matrix6, Point3, Vector6};

use super::boundary::Boundary;
use crate::math::Wrench;
use crate::rod::Chain;

/// The unknowns of a solve, enough to warm-start the next one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct State {
    /// θ, the joint coordinates (rotations \[rad\], strains).
    pub q: DVector<f64>,
    /// The constraint reaction on the tip as a spatial wrench in B about B's origin (pose,
    /// guide), or \[0; f\] with f the pin force in B; zero for a load problem.
    pub reaction: Vector6<f64>,
    /// l \[m\], the effective length.
    pub length: f64,
    /// The boundary (tip condition, loads, gravity in B) this state is an equilibrium of, so
    /// that a warm start can follow the way from it to the next problem's.
    pub(crate) boundary: Option<Boundary>,
}

/// Whether the equilibrium is stable: the signs of the eigenvalues of the energy Hessian in
/// body coordinates (each body's rotation ψ \[rad\] and strains ε), reduced to a held tip's
/// constraints (`docs/solver.md` §3). The signs are those of the joint-coordinate Hessian
/// at an equilibrium (Sylvester); the eigenvalues themselves depend on the coordinates.
/// A planar chain is judged in 3-D (its out-of-plane bending and torsion counted too).
#[derive(Clone, Debug, PartialEq)]
pub enum Stability {
    /// The (reduced) energy Hessian is positive definite.
    Stable {
        /// Its smallest eigenvalue \[N·m per rad², or N per unit strain²\].
        min_eigenvalue: f64,
    },
    /// The (reduced) energy Hessian's smallest eigenvalue is zero within the rounding of the
    /// Hessian itself, |λ_min| ≤ 16·D·ε·h (D the model's coordinates per element, h the
    /// largest entry of a diagonal block), judged at the equilibrium polished to its
    /// rounding floor, and no eigenvalue is below that: the energy has a neutral direction
    /// (a round column's buckled shape turned about its load axis) and the second variation
    /// cannot say whether it is stable (`docs/solver.md` §3.4).
    Neutral {
        /// Its smallest eigenvalue (within rounding of zero, of either sign).
        min_eigenvalue: f64,
    },
    /// The (reduced) energy Hessian has negative eigenvalues.
    Unstable {
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
        /// How many eigenvalues are negative.
        negative: usize,
    },
    /// Not assessed, and why.
    NotAssessed(&'static str),
}

impl Stability {
    /// Whether the verdict was reached (anything but [`Stability::NotAssessed`]).
    pub fn is_assessed(&self) -> bool {
        !matches!(self, Stability::NotAssessed(_))
    }

    /// Whether no eigenvalue is below the rounding of zero: stable, or neutral.
    pub fn is_stable_or_neutral(&self) -> bool {
        matches!(self, Stability::Stable { .. } | Stability::Neutral { .. })
    }

    /// The smallest eigenvalue, when assessed.
    pub fn min_eigenvalue(&self) -> Option<f64> {
        match *self {
            Stability::Stable { min_eigenvalue }
            | Stability::Neutral { min_eigenvalue }
            | Stability::Unstable { min_eigenvalue, .. } => Some(min_eigenvalue),
            Stability::NotAssessed(_) => None,
        }
    }
}

/// How the solve went.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Newton iterations in all (over all continuation steps).
    pub iterations: usize,
    /// Continuation steps taken (1 when the target was reached directly).
    pub continuation_steps: usize,
    /// The final scaled residual (∞-norm).
    pub residual: f64,
    /// The scaled residual at every iteration of the last continuation step.
    pub residual_history: Vec<f64>,
    /// Stability of the equilibrium.
    pub stability: Stability,
    /// Whether the result came from a perturbed start after the first equilibrium was unstable.
    pub stable_branch_search: bool,
    /// Whether a warm start was given and could not be followed, so that the equilibrium
    /// came from the straight rod instead: between two nearby problems that is where the
    /// warm state's branch ended (a limit point, where a displacement-driven arch snaps
    /// through), and the result may lie on another branch.
    pub warm_start_lost: bool,
    /// The load fractions λ (0 < λ, in the order passed) of the turning points of the load
    /// path from the straight rod: where pseudo-arclength continuation passed a fold of the
    /// proportional load path (`docs/solver.md` §5.4); empty when the path had none or was
    /// not followed that way.
    pub turning_points: Vec<f64>,
}

/// A converged equilibrium.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The unknowns (for warm starts).
    pub state: State,
    /// The chain that was solved (model, n, effective length).
    pub chain: Chain,
    /// The base frame in W (world_from_base): the problem's for a clamped base, the one
    /// found for a pinned, guided or free base.
    pub base: Isometry3<f64>,
    /// The tip frame in W (world_from_tip).
    pub tip: Isometry3<f64>,
    /// The wrench the outside applies to the rod at the tip: components in W, moment about the tip point.
    pub tip_wrench: Wrench,
    /// The wrench the support applies to the rod at the base: components in W, moment about the base point.
    pub base_wrench: Wrench,
    /// The rod's total weight as a wrench in W about the base point (zero without gravity).
    pub weight: Wrench,
    /// The centreline at the element boundaries in W, base first, tip last (n + 1 points).
    pub shape: Vec<Point3<f64>>,
    /// For a guide: the free end beyond it, the guide frame moved by L₀ − l along its z.
    pub end: Option<Isometry3<f64>>,
    /// The tangent stiffness of a held tip (when `SolveParams::tip_stiffness` is set):
    /// δW = K δx, with δx = [δθ; δp] a small rotation and displacement of the tip frame's
    /// target (W axes, at the tip point) and δW = [δm; δf] the change of the wrench the
    /// outside applies to the rod (W axes, moment about the tip point). Symmetric positive
    /// semidefinite at a stable equilibrium; zero along directions the tip is free in.
    pub tip_stiffness: Option<Matrix6<f64>>,
    /// How the solve went.
    pub report: Report,
}
