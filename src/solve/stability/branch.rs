//! The stable-branch search after an unstable equilibrium (`docs/solver.md` §3.3): restart
//! from the equilibrium turned along its most unstable direction, both ways and at growing
//! amplitudes, and keep the stable equilibrium of least energy. An imperfection that
//! favours one side is honoured that way: its branch has the lower energy.

use nalgebra::{DVector, Rotation3, Vector3};

use super::super::energy::retract_into;
use super::super::newton::{newton, Budget, Converged};
use super::super::params::SolveParams;
use super::super::report::State;
use super::super::system::{Kind, System};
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

/// The turns about B's z axis tried from an unstable equilibrium of a spatial chain with a
/// held tip (see [`turned`]).
const TURNS: [f64; 3] = [
    std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::PI,
];

/// A spatial state turned by γ about B's z axis (the straight rod's axis): every element's
/// frame R_e → R_z(γ) R_e R_z(γ)ᵀ. Each joint rotation log(R_{e−1}ᵀ R_e) then turns by
/// R_z(γ), so does a shear strain (x, y) in the element's frame, and the axial strain keeps;
/// the centreline turns about the axis while the end frames' axes along it keep, and the
/// reaction turns with it. For an isotropic section the energy is unchanged: when the held tip
/// lies on (or near) the axis, as for a rod shortened between coaxial clamps, this is (nearly)
/// a symmetry, and its flat direction is one a local search crosses only in hundreds of
/// steps; the turned state starts Newton next to the equilibrium a quarter or half turn away.
pub(crate) fn turned(system: &System, state: &State, gamma: f64) -> State {
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), gamma);
    let d = system.model.dofs();
    let mut out = state.clone();
    for e in 0..system.segments {
        let mut at = e * d;
        for block in system.model.blocks() {
            // a rotation vector or a full strain (x, y, axial) turns; a single coordinate
            // (the planar joint, the axial strain alone) keeps
            if block.dim() == 3 {
                let v = turn * state.q.fixed_rows::<3>(at);
                out.q.fixed_rows_mut::<3>(at).copy_from(&v);
            }
            at += block.dim();
        }
    }
    let moment = turn * state.reaction.fixed_rows::<3>(0);
    let force = turn * state.reaction.fixed_rows::<3>(3);
    out.reaction.fixed_rows_mut::<3>(0).copy_from(&moment);
    out.reaction.fixed_rows_mut::<3>(3).copy_from(&force);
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
    // the search is for a stable state: it judges each candidate even when the caller's
    // solve does not report stability (an engine's, or the cold path's fall-back after a
    // failed Newton iteration, which would otherwise accept nothing)
    let judge = SolveParams {
        assess_stability: true,
        ..*params
    };
    let scale = direction.amax().max(f64::MIN_POSITIVE);
    let mut q = converged.state.q.clone();
    if system.model.is_planar() && amplitudes == FLIP_AMPLITUDES {
        if let Some(c) = solve(system, mirrored(system, &converged.state), params, budget) {
            let a = assess(system, &c.state, &judge);
            if a.stability.is_stable_or_neutral() {
                return Some((c, a));
            }
        }
    }
    // a spatial chain with a held tip: the unstable equilibrium turned about the axis (a
    // near-symmetry of a round rod between coaxial clamps), solved by the exact iteration
    // from there (patiently: the turned state's tip is off its target along the flat
    // direction, which the damped iteration crosses in tens of steps); the stable one of
    // least energy
    if !system.model.is_planar() && matches!(system.kind, Kind::Pose(_) | Kind::Pin(_)) {
        let patient = SolveParams {
            max_iterations: 4 * params.max_iterations,
            ..*params
        };
        let mut best: Option<(f64, Converged, Assessment)> = None;
        for gamma in TURNS {
            if budget.exhausted() {
                break;
            }
            let start = turned(system, &converged.state, gamma);
            let Ok(c) = newton(system, 1.0, start, &patient, budget) else {
                continue;
            };
            let a = assess(system, &c.state, &judge);
            if !a.stability.is_stable_or_neutral() {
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
            let a = assess(system, &c.state, &judge);
            if !a.stability.is_stable_or_neutral() {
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
