//! The stable-branch search after an unstable equilibrium (`docs/solver.md` §3.3): restart
//! from the equilibrium turned along its most unstable direction, both ways and at growing
//! amplitudes, and keep the stable equilibrium of least energy. An imperfection that
//! favours one side is honoured that way: its branch has the lower energy.

use nalgebra::DVector;

use super::super::energy::retract_into;
use super::super::newton::{Budget, Converged};
use super::super::params::SolveParams;
use super::super::report::{Stability, State};
use super::super::system::System;
use super::{assess, Assessment};

/// The largest body rotation of the restarts \[rad\] along an unstable direction: the first
/// amplitude that yields a stable equilibrium on either side ends the search.
pub(crate) const AMPLITUDES: [f64; 3] = [0.05, 0.2, 0.6];

/// The amplitudes along a stable in-plane direction, when the instability is out of the
/// plane (small moves would fall back): large enough to reach the other in-plane branch.
pub(crate) const FLIP_AMPLITUDES: [f64; 2] = [0.6, 1.2];

/// A planar state mirrored in B's y–z plane (θ → −θ, strains kept, the reaction's m_y and
/// f_x negated): the start of the other in-plane branch (an arch bulging the other way),
/// which is what a planar chain unstable only out of its plane can try.
pub(crate) fn mirrored(system: &System, state: &State) -> State {
    let d = system.model.dofs();
    let mut out = state.clone();
    for e in 0..system.segments {
        out.q[e * d] = -state.q[e * d];
    }
    out.reaction[1] = -state.reaction[1];
    out.reaction[3] = -state.reaction[3];
    out
}

/// Looks for a stable equilibrium near the unstable `converged` along `direction` (body
/// coordinates); `solve` runs the equilibrium iteration from a start. Returns the stable
/// equilibrium of least energy found at the first amplitude that gives one.
pub(crate) fn seek_stable_branch(
    system: &System,
    converged: &Converged,
    direction: &DVector<f64>,
    amplitudes: &[f64],
    params: &SolveParams,
    budget: &mut Budget,
    solve: impl Fn(&System, super::super::report::State, &SolveParams, &mut Budget) -> Option<Converged>,
) -> Option<(Converged, Assessment)> {
    let scale = direction.amax().max(f64::MIN_POSITIVE);
    let mut q = converged.state.q.clone();
    if system.model.is_planar() && amplitudes == FLIP_AMPLITUDES {
        if let Some(c) = solve(system, mirrored(system, &converged.state), params, budget) {
            let a = assess(system, &c.state, params);
            if matches!(a.stability, Stability::Stable { .. }) {
                return Some((c, a));
            }
        }
    }
    for &amplitude in amplitudes {
        let mut best: Option<(f64, Converged, Assessment)> = None;
        for sign in [1.0, -1.0] {
            if budget.exhausted() {
                return best.map(|(_, c, a)| (c, a));
            }
            let step = direction * (sign * amplitude / scale);
            retract_into(system.model, &converged.state.q, &step, &mut q);
            let mut start = converged.state.clone();
            start.q.copy_from(&q);
            let Some(c) = solve(system, start, params, budget) else {
                continue;
            };
            let a = assess(system, &c.state, params);
            if !matches!(a.stability, Stability::Stable { .. }) {
                continue;
            }
            let energy = system.energy(&c.state);
            if best.as_ref().is_none_or(|(e, _, _)| energy < *e) {
                best = Some((energy, c, a));
            }
        }
        if let Some((_, c, a)) = best {
            return Some((c, a));
        }
    }
    None
}
