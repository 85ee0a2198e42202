//! The load path past its first arrival at the load (`docs/solver.md` §5.4): every
//! equilibrium at λ = 1 that the pseudo-arclength path from the straight rod passes, in
//! order, with the turning points before each and the sign of det K there. **Not API**
//! (`solve::oracle`): the tests use it to show where a closed-form equilibrium lies on the
//! path, and which of them the solve (the first arrival) is.
//!
//! The sign of det K (the Newton matrix ∂τ/∂θ in joint coordinates, by the dense LU of
//! `solve::dense`: O(N³), an oracle) tells what a fold and a branch point do to the path
//! and what the equilibrium is:
//! - along a regular path, with t_λ the λ-component of the unit tangent oriented along the
//!   path, sign(det K)·sign(t_λ) is constant: the determinant of the bordered matrix
//!   \[\[K, r_λ\], \[t_xᵀ, t_λ\]\] is det K·(t_λ + ⟨t_x, b⟩) = det K·(1 + n‖b‖²)/‖(b, 1)‖·sign(t_λ)
//!   (t = ±(b, 1)/‖(b, 1)‖, b = −K⁻¹r_λ), and it changes sign only at a simple branch point
//!   [K77]; so det K changing sign where t_λ does not is a branch point passed;
//! - det K < 0 at an equilibrium is an odd number of real negative eigenvalues of K, and
//!   then M q̈ + K q = 0 (M the positive definite mass matrix) has a real growing mode: the
//!   polynomial det(σ²M + K) is det K < 0 at σ = 0 and positive as σ → ∞, so it has a
//!   real root σ > 0 (divergence, whether or not the loads have a potential). det K > 0
//!   decides nothing for a load without a potential (flutter is not excluded).
//!
//! [K77]: H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//! problems", in *Applications of Bifurcation Theory*, Academic Press, 1977, pp. 359–384.

use nalgebra::Vector3;

use super::arclength::{at_load, walk, PathPoint};
use super::dense::dense_tangent;
use super::error::SolveError;
use super::newton::{newton, Budget};
use super::params::SolveParams;
use super::problem::Problem;
use super::roll::canonical;
use super::setup::system_of;
use super::system::System;

/// One equilibrium at the full load on the path from the straight rod.
#[derive(Clone, Debug)]
pub struct Crossing {
    /// Its tip position in the base frame B (W for a base at the origin).
    pub tip: Vector3<f64>,
    /// The sign of det K there (−1: divergence-unstable, see the module documentation).
    pub determinant_sign: f64,
    /// The λ of the path's turning points before it, in order.
    pub turning_points: Vec<f64>,
    /// The continuation steps from the straight rod to it.
    pub steps: usize,
    /// Whether det K changed sign between two points where t_λ did not (a branch point
    /// passed since the last crossing).
    pub branch_point_passed: bool,
}

/// The sign of det K at the equilibrium `x` of `system` at λ.
fn determinant_sign(system: &System, x: &super::report::State, lambda: f64) -> f64 {
    let ev = system.eval(x, lambda);
    let lu = dense_tangent(&ev.stiffness, &ev.kin, &ev.loads, &ev.load_state).lu();
    let u = lu.u();
    (0..u.nrows()).fold(lu.p().determinant::<f64>(), |s, i| s * u[(i, i)].signum())
}

/// The first `most` equilibria at λ = 1 on the pseudo-arclength path from the straight rod
/// (a tip load without a potential), walking at most to λ = `lambda_max` (< 2) within
/// `iterations` Newton iterations, with `params`' tolerances and jump bound; with
/// `branch_points`, det K at every point of the path (a dense LU each, O(N³)), otherwise
/// at the crossings only (`Crossing::branch_point_passed` then false). A round rod is
/// walked at its canonical roll, as the solve does (`solve::roll`).
pub fn load_crossings(
    problem: &Problem,
    params: &SolveParams,
    most: usize,
    lambda_max: f64,
    iterations: usize,
    branch_points: bool,
) -> Result<Vec<Crossing>, SolveError> {
    let given = system_of(problem, params)?;
    let rolled = canonical(&given);
    let system = rolled.as_ref().map_or(&given, |r| &r.system);
    let mut budget = Budget::new(iterations);
    let mut found: Vec<Crossing> = Vec::new();
    let mut steps = 0;
    // sign(det K)·sign(t_λ) at the last point (the doubled system at λ/2 is the system at λ)
    let mut product: Option<f64> = None;
    let mut branch = false;
    let mut visit = |here: &PathPoint, next: &PathPoint, turning: &[f64], budget: &mut Budget| {
        steps += 1;
        if branch_points {
            let now = determinant_sign(system, &next.x, next.lambda) * next.rate.signum();
            branch |= product.is_some_and(|p| p != now);
            product = Some(now);
        }
        if (next.lambda - 1.0) * (here.lambda - 1.0) < 0.0 {
            let c = newton(system, 1.0, at_load(here, next), params, budget)?;
            let state = rolled
                .as_ref()
                .map_or(c.state.clone(), |r| r.back(&c.state));
            let ev = given.eval(&state, 1.0);
            found.push(Crossing {
                tip: ev.kin.tip.position,
                determinant_sign: determinant_sign(&given, &state, 1.0),
                turning_points: turning.to_vec(),
                steps,
                branch_point_passed: std::mem::take(&mut branch),
            });
        }
        Ok((found.len() >= most || next.lambda > lambda_max).then_some(()))
    };
    match walk(system, None, params, &mut budget, &mut visit) {
        Ok(_) => Ok(found),
        Err(stopped) if !found.is_empty() => {
            let _ = stopped;
            Ok(found)
        }
        Err(stopped) => Err(SolveError::diverged(
            budget.used,
            stopped.failure.residual,
            stopped.reached,
            stopped.failure.reason,
        )),
    }
}
