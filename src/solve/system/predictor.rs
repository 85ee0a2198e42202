//! The tangent of the continuation path, dx/dλ = −(∂r/∂x)⁻¹ ∂r/∂λ, from the same Newton
//! matrix as a step (`docs/solver.md` §5.1): the predictor of the cold continuation.
//!
//! r(x, λ) scales the loads and weight by λ and ties a held tip by the spring of compliance
//! C_s(λ) = c(λ) C₀, c = (1 − λ)/λ (`System::spring`), so
//! - ∂τ/∂λ = −ξ′ᵀF₁: the joint torques of the loads at unit scale (only the weight for a
//!   held tip, whose reaction is an unknown);
//! - ∂(e + C_s F)/∂λ = c′(λ) C₀ F = −C_s F / (λ(1 − λ)) on a held tip's rows;
//! - the guide's force row does not depend on λ.

use nalgebra::DVector;

use super::super::loads::{LoadState, Loads};
use super::super::report::State;
use super::{active_components, Kind, System};

impl System {
    /// dx/dλ at the equilibrium x of the problem at λ (0 ≤ λ < 1); `None` where the Newton
    /// matrix is singular, or at λ = 0 for a held tip (its spring is infinitely soft there).
    pub(crate) fn tangent(&self, x: &State, lambda: f64) -> Option<State> {
        let held = !matches!(self.kind, Kind::Load);
        if held && lambda <= 0.0 || lambda >= 1.0 {
            return None;
        }
        let mut ev = self.eval(x, lambda);
        let unit = if held {
            Loads {
                gravity: self.loads.gravity,
                mass_per_length: self.loads.mass_per_length,
                ..Loads::default()
            }
        } else {
            self.loads
        };
        let load_state = LoadState::new(&unit, &ev.kin, ev.chain.segment_length());
        let zero = DVector::zeros(x.q.len());
        ev.tau = super::super::tangent::joint_residual(&zero, &zero, &ev.kin, &load_state);
        if held {
            let spring = self.spring(lambda);
            let rate = -1.0 / (lambda * (1.0 - lambda));
            match self.kind {
                Kind::Pose(_) | Kind::Guide { .. } => {
                    for &i in active_components(self.model) {
                        ev.constraint[i] = rate * spring[i] * x.reaction[i];
                    }
                    if let Kind::Guide { .. } = self.kind {
                        ev.constraint[6] = 0.0;
                    }
                }
                Kind::Pin(_) => {
                    for i in 0..3 {
                        ev.constraint[i] = rate * spring[3 + i] * x.reaction[3 + i];
                    }
                }
                Kind::Load => {}
            }
        }
        let t = self.step(x, &ev, lambda).ok()?;
        (t.q.iter().all(|v| v.is_finite()) && t.reaction.iter().all(|v| v.is_finite())).then_some(t)
    }
}
