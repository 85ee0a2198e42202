//! A held tip given with its turns (a rotation vector φ) on a spatial chain, from the
//! straight rod (`docs/solver.md` §5.5): the tip turned about φ progressively, each stage
//! within a quarter turn of the last so that SO(3)'s nearest representative of every
//! stage's rotation (the spring's log(R_tᵀR), the exact constraint's residual) is the one
//! the path means, and the linking (`solve::twist`) kept along the way.
//!
//! 1. Energy descent on the rod tied by the stiff continuation spring to each stage's
//!    target (it follows negative curvature, so past Greenhill's critical twist it ends
//!    buckled), then at the full target, then the exact Newton iteration.
//! 2. Every stage must keep the linking: |Lk − Lk_prev − Δφ·e_z| < π (a state that passed
//!    through itself is 4π off). The spring pulls the tip only a few per cent of L towards
//!    the base, but that is room for a buckled rod past the critical twist to coil and pass
//!    through itself (self-contact is not modelled). Where a stage does not keep it (or its
//!    descent fails), the rest of the way is continuation in φ with the exact constraint
//!    (the Newton iteration at each stage from the last, the end distance held, so the
//!    rod stays all but straight), steps halved down to 1/64 of a quarter turn.

use super::descent::minimize_spring;
use super::newton::{newton, Budget, Converged};
use super::params::SolveParams;
use super::report::State;
use super::stability::{assess, seek_stable_branch};
use super::system::{Kind, System, Target};

/// The stiff spring's compliance scale (`cold::SPRING_SCALES[1]`).
const STIFF: f64 = 2e-2;

/// The restarts' amplitudes off an unstable straight stage \[rad\]: past the critical
/// twist, with the end distance held, the buckled state is near the straight one.
const NEAR: [f64; 3] = [0.05, 0.2, 0.6];

/// The most iterations that search may take.
const SEARCH: usize = 150;

/// The stage of `system` (a turned pose) at fraction `l` of its rotation vector φ: the tip
/// turned by lφ, its point moved along the straight line from the straight rod's tip.
fn stage(system: &System, target: &Target, phi: &nalgebra::Vector3<f64>, l: f64) -> System {
    if l >= 1.0 {
        return system.clone();
    }
    let straight = nalgebra::Vector3::new(0.0, 0.0, system.rod.length);
    let turned = phi * l;
    System {
        kind: Kind::Pose(Target {
            rotation: crate::math::so3::exp(&turned).into_inner(),
            position: straight + (target.position - straight) * l,
            rotation_vector: Some(turned),
        }),
        ..system.clone()
    }
}

/// The intermediate stages of a spatial chain's turned target (K = ⌈|φ|/(π/2)⌉ quarter
/// turns at most; none for a target without turns, a planar chain or one kept in its plane,
/// whose spring counts the turns itself).
pub(crate) fn turning_stages(system: &System) -> Vec<System> {
    let Some((target, phi)) = turned(system) else {
        return Vec::new();
    };
    let k = stages(&phi);
    (1..k)
        .map(|i| stage(system, &target, &phi, i as f64 / k as f64))
        .collect()
}

fn turned(system: &System) -> Option<(Target, nalgebra::Vector3<f64>)> {
    let Kind::Pose(target) = system.kind else {
        return None;
    };
    let phi = target.rotation_vector?;
    if system.model.is_planar() || system.is_in_plane() {
        return None;
    }
    Some((target, phi))
}

fn stages(phi: &nalgebra::Vector3<f64>) -> usize {
    ((phi.norm() / std::f64::consts::FRAC_PI_2).ceil() as usize).max(1)
}

/// Whether the linking went from `before` to `after` as a turn of the tip by Δφ_z = `turn`
/// about the base axis allows (within π: a crossing is 4π).
fn continuous(before: f64, after: f64, turn: f64) -> bool {
    !(before.is_finite() && after.is_finite())
        || (after - before - turn).abs() < std::f64::consts::PI
}

/// The equilibrium of a spatial chain's turned target from the straight rod (see the
/// module docs), or `None` for any other problem or when no way kept the turns.
pub(crate) fn turn(
    system: &System,
    in_plane: bool,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<(Converged, usize)> {
    let (target, phi) = turned(system)?;
    // within half a turn the nearest representative is the one meant, and the stages of
    // `cold` keep it
    if phi.norm() < std::f64::consts::PI {
        return None;
    }
    let k = stages(&phi);
    let mut x = system.cold_start();
    let (mut linking, mut reached) = (0.0, 0.0_f64);
    let mut steps = 0;
    // 1. descent, stage by stage (the last one the full target), then the exact iteration
    for i in 1..=k {
        let l = i as f64 / k as f64;
        let s = stage(system, &target, &phi, l);
        let Ok(found) = minimize_spring(&s, STIFF, None, None, in_plane, x.clone(), params, budget)
        else {
            break;
        };
        let after = s.twisting(&found.state).linking;
        if !continuous(linking, after, phi.z * (l - reached)) {
            break;
        }
        (x, linking, reached, steps) = (found.state, after, l, steps + 1);
    }
    if reached >= 1.0 {
        if let Ok(c) = newton(system, 1.0, x.clone(), params, budget) {
            if continuous(linking, system.twisting(&c.state).linking, 0.0) {
                return Some((c, steps + 1));
            }
        }
    }
    if budget.exhausted() {
        return None;
    }
    // 2. continuation in φ with the exact constraint from the last state kept
    let judged = SolveParams {
        assess_stability: true,
        ..*params
    };
    // the stable-branch search is tried once, at the first unstable stage
    let mut sought = false;
    let full = 1.0 / k as f64;
    let mut h = full;
    let mut at = reached;
    // the last state kept is a spring's (off its stage's target): settle it there first
    let mut next = if reached > 0.0 {
        reached
    } else {
        (reached + h).min(1.0)
    };
    loop {
        let s = stage(system, &target, &phi, next);
        match newton(&s, 1.0, x.clone(), params, budget) {
            Ok(c) if continuous(linking, s.twisting(&c.state).linking, phi.z * (next - at)) => {
                // past the critical twist the straight branch is unstable: the buckled one
                // is near it, and the rest of the way follows that
                let c = if sought {
                    c
                } else {
                    let (c, tried) = onto_stable(&s, c, &judged, budget);
                    sought = tried;
                    c
                };
                linking = s.twisting(&c.state).linking;
                x.clone_from(&c.state);
                at = next;
                steps += 1;
                if at >= 1.0 {
                    return Some((c, steps));
                }
                h = (2.0 * h).min(full);
            }
            Ok(_) | Err(_) if budget.exhausted() => return None,
            _ => {
                h *= 0.5;
                if h < full / 64.0 {
                    return None;
                }
            }
        }
        next = (at + h).min(1.0);
        if next <= at {
            return None;
        }
    }
}

/// Descent on the rod tied to `system`'s target by the spring of scale c (shifted to carry
/// `shift`), made as stiff along the chord as the rod, EA/(cL) (as a stretch stage,
/// `solve::stretch`): the end distance then stays within c/(1 + c) of the rod's own
/// response, as the exact constraint holds it, and a rod buckled past the critical twist
/// stays near its clamps' axis instead of coiling through itself.
fn held(
    system: &System,
    c: f64,
    shift: Option<&nalgebra::Vector6<f64>>,
    in_plane: bool,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<Converged, super::newton::Failure> {
    let chord = match system.kind {
        Kind::Pose(t) => t.position,
        _ => nalgebra::Vector3::zeros(),
    };
    let (l, ea) = (system.rod.length, system.rod.axial_stiffness());
    let along = (chord.norm() > 0.1 * l).then(|| chord.normalize());
    let along = along.as_ref().map(|u| (u, ea / (c * l)));
    minimize_spring(system, c, shift, along, in_plane, start, params, budget)
}

/// The stable-branch search's restart for a turned target: descent from the perturbed
/// `start` with the spring of [`held`] shifted to carry `start`'s reaction, then the exact
/// iteration; `None` unless the result keeps `linking` (`solve::twist`).
pub(crate) fn settle_turned(
    system: &System,
    start: State,
    linking: f64,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<Converged> {
    // the buckled state of clamps that hold the end distance lies near the straight one:
    // the exact iteration from the perturbed start may land on it directly
    if let Ok(c) = newton(system, 1.0, start.clone(), params, budget) {
        let judged = SolveParams {
            assess_stability: true,
            ..*params
        };
        if system.keeps_linking(linking, &c.state)
            && assess(system, &c.state, &judged)
                .stability
                .is_stable_or_neutral()
        {
            return Some(c);
        }
    }
    let shift = start.reaction;
    let found = held(system, STIFF, Some(&shift), false, start, params, budget).ok()?;
    let c = newton(system, 1.0, found.state, params, budget).ok()?;
    system.keeps_linking(linking, &c.state).then_some(c)
}

/// `c` itself when it is stable (or neutral); otherwise the stable equilibrium of least
/// energy the exact iteration reaches from `c` turned along its most unstable direction
/// (`stability::seek_stable_branch`) with `c`'s linking, if there is one.
fn onto_stable(
    system: &System,
    c: Converged,
    judged: &SolveParams,
    budget: &mut Budget,
) -> (Converged, bool) {
    let assessment = assess(system, &c.state, judged);
    let Some(direction) = assessment.direction.filter(|_| {
        matches!(
            assessment.stability,
            super::report::Stability::Unstable { .. }
        )
    }) else {
        return (c, false);
    };
    let linking = system.twisting(&c.state).linking;
    let restart = |s: &System, start: State, p: &SolveParams, b: &mut Budget| {
        newton(s, 1.0, start, p, b)
            .ok()
            .filter(|found| s.keeps_linking(linking, &found.state))
    };
    // its own share of what is left, so that the way to the target can still be finished
    let left = budget.limit.saturating_sub(budget.used);
    let mut search = Budget::new(SEARCH.min(left / 2));
    let found = seek_stable_branch(system, &c, &direction, &NEAR, judged, &mut search, restart);
    budget.used += search.used;
    match found {
        Some((found, _)) => (found, true),
        None => (c, true),
    }
}
