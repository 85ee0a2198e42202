//! The way from the straight rod to an equilibrium (`docs/solver.md` §5).
//!
//! - A free tip under conservative loads: energy descent at the full load, straight from
//!   the unloaded rod (it ends at a local minimum, the natural stable equilibrium).
//! - A held tip (pose, pin, guide) under its weight: energy descent on the rod tied to its
//!   target by the continuation spring at decreasing compliance scales, then the exact
//!   constraint by the bordered Newton iteration, the spring's wrench as the first reaction.
//! - Otherwise (follower loads, couples on a spatial rod), and whenever the above fails:
//!   continuation in λ with the tangent predictor dx/dλ ([`System::tangent`]) and steps sized
//!   by how far each equilibrium lands from its prediction (the deviation grows as the
//!   square of the step), an equilibrium farther than
//!   [`SolveParams::max_continuation_jump`] refused as a possible jump to another branch.

use super::arclength;
use super::continuation::Stopped;
use super::descent::{self, equilibrium, minimize_penalised, minimize_spring, minimize_within};
use super::newton::{newton, Budget, Converged};
use super::params::SolveParams;
use super::report::Stability;
use super::report::State;
use super::stability::{assess, lowest_direction, seek_stable_branch, AMPLITUDES};
use super::stretch::{stretch, stretched_chord};
use super::system::{advance, Kind, System};
use super::turns::{self, turning_stages};

/// How far (in L and rad, `System::tip_error`) the spring may leave a heavy rod's tip for
/// the exact iteration to start there: measured on cables between a clamp and a pin
/// (wL³/EI = 3.9e3 and 1.6e4, n = 20–800), Newton converged from 0.13 and 0.056 in 3–13
/// iterations and failed from 0.38 at n = 20 and 100. At 0.1 instead, the pinned
/// catenaries of `examples/catenary_pinned` (wL³/EI = 39–3900) took 5–9 more iterations
/// for an extra stage their Newton iteration did not need.
const HEAVY_START: f64 = 0.3;

/// The compliance scales c of the spring stages of a held tip (1: the spring as stiff as
/// the rod; 1e-2: the tip within about 1 % of its target's reach).
const SPRING_SCALES: [f64; 2] = [0.2, 2e-2];

/// From the straight, unloaded rod (see the module docs). Returns the equilibrium, the
/// number of continuation steps and the λ of every turning point the path passed (pseudo-arclength continuation only).
pub(crate) fn from_straight(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize, Vec<f64>), Stopped> {
    // a spatial chain under an in-plane problem: its in-plane equilibrium through the planar
    // twin, lifted and polished (the stability assessment then judges it in 3-D)
    if let Some(twin) = system.planar_twin() {
        if let Ok((planar, steps, turning)) = from_straight(&twin, params, budget) {
            if let Some((_, lifted)) = twin.spatial_equivalent(&planar.state) {
                if let Ok(c) = equilibrium(system, 1.0, lifted, params, budget) {
                    return Ok((c, steps, turning));
                }
            }
        }
    }
    if descent::applies(system) {
        let in_plane = system.is_in_plane();
        let start = system.cold_start();
        if let Ok(c) = minimize_within(system, 1.0, in_plane, start, params, budget) {
            return Ok((c, 1, Vec::new()));
        }
    } else if !matches!(system.kind, Kind::Load) {
        if let Some((c, steps)) = penalised(system, params, budget) {
            return Ok((c, steps, Vec::new()));
        }
    }
    // continuation in λ; where it stops (a fold of the load path), pseudo-arclength
    // continuation from the last equilibrium it reached with what is left of the budget,
    // continuation in λ then having had at most `arclength::HANDOVER` iterations of it
    if !arclength::applies(system) {
        return follow_tangent(system, params, budget).map(|(c, steps)| (c, steps, Vec::new()));
    }
    let left = budget.limit.saturating_sub(budget.used);
    let mut first = Budget::new(left.min(arclength::HANDOVER));
    let tried = follow_tangent(system, params, &mut first);
    budget.used += first.used;
    match tried {
        Ok((c, steps)) => Ok((c, steps, Vec::new())),
        Err(stopped) if !budget.exhausted() => {
            // on from the last equilibrium continuation in λ reached (a point of the same
            // path), its steps counted
            let (start, before) = match stopped.last.map(|last| *last) {
                Some((x, steps)) => (Some((x, stopped.reached)), steps),
                None => (None, 0),
            };
            arclength::follow(system, start, params, budget)
                .map(|(c, steps, turning)| (c, steps + before, turning))
        }
        Err(stopped) => Err(stopped),
    }
}

/// The equilibrium reached from a perturbed `start` (the stable-branch search): energy
/// descent where the loads have a potential (a held tip tied by the stiff spring of the
/// last stage first, then the exact Newton iteration), the Newton iteration otherwise.
pub(crate) fn settle(
    system: &System,
    start: State,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<Converged> {
    if matches!(system.kind, Kind::Pose(_) | Kind::Pin(_)) {
        // 1. the spring shifted to carry the unstable equilibrium's reaction at the target,
        //    stiff enough that this force cannot pull the tip more than 1 % of L (or
        //    0.01 rad) away (the linear term −f₀·e is bounded by ½W|e|² beyond |e| = 2|f₀|/W):
        //    it keeps the constrained problem's stability where a plain spring would not;
        // 2. the plain stiff spring, for a reaction far from the stable branch's (a straight
        //    rod compressed by its held ends carries EA·ΔL/L, the buckled one about the
        //    Euler load)
        let shift = start.reaction;
        let c = shifted_spring_scale(system, &shift);
        // a stiff spring from a perturbed start: more iterations than one continuation step
        let patient = SolveParams {
            max_iterations: 3 * params.max_iterations,
            ..*params
        };
        let params = &patient;
        let shifted = minimize_spring(
            system,
            c,
            Some(&shift),
            None,
            false,
            start.clone(),
            params,
            budget,
        )
        .ok()
        .and_then(|found| newton(system, 1.0, found.state, params, budget).ok());
        if let Some(found) = &shifted {
            if matches!(
                assess(
                    system,
                    &found.state,
                    &SolveParams {
                        assess_stability: true,
                        ..*params
                    }
                )
                .stability,
                Stability::Stable { .. } | Stability::Neutral { .. }
            ) {
                return shifted;
            }
        }
        let plain = minimize_penalised(system, SPRING_SCALES[1], false, start, params, budget)
            .ok()
            .and_then(|found| newton(system, 1.0, found.state, params, budget).ok());
        return plain.or(shifted);
    }
    // energy descent from a perturbed start may take many more iterations than one
    // continuation step: a slender strip past lateral–torsional buckling (b/h = 30–100,
    // its stiff axis 900–10⁴ times the weak one) twists out of the plane in 24–201
    // (`tests/hard_cases/strips.rs`), where a step's 25 left it unstable in the plane; the
    // search's own budget bounds the whole
    if descent::applies(system) {
        let patient = SolveParams {
            max_iterations: params.max_iterations.max(PATIENT_DESCENT),
            ..*params
        };
        return equilibrium(system, 1.0, start, &patient, budget).ok();
    }
    equilibrium(system, 1.0, start, params, budget).ok()
}

/// The iterations one restart of the stable-branch search by energy descent may take.
const PATIENT_DESCENT: usize = 300;

/// The compliance scale of a spring shifted to carry the reaction `w` (spatial, about B's
/// origin): c ≤ 1e-2, and small enough that 2|f₀|/W_p ≤ 0.01·L and 2|μ₀|/W_r ≤ 0.01 rad
/// with W_p = 3EI/(cL³), W_r = EI/(cL) (`System::spring`).
fn shifted_spring_scale(system: &System, w: &nalgebra::Vector6<f64>) -> f64 {
    let (l, ei) = (
        system.rod.length,
        system
            .rod
            .bending_stiffness_x()
            .max(system.rod.bending_stiffness_y()),
    );
    let f = w.fixed_rows::<3>(3).norm();
    let tip = match system.kind {
        Kind::Pose(t) => t.position,
        Kind::Pin(p) => p,
        _ => nalgebra::Vector3::zeros(),
    };
    let m = (w.fixed_rows::<3>(0) - tip.cross(&w.fixed_rows::<3>(3))).norm();
    let by_force = 3.0 * ei * 0.01 / (2.0 * f * l * l).max(f64::MIN_POSITIVE);
    let by_moment = ei * 0.01 / (2.0 * m * l).max(f64::MIN_POSITIVE);
    SPRING_SCALES[1].min(by_force).min(by_moment)
}

/// The spring stages and the exact Newton iteration; `None` if any of them fails (the
/// budget, if spent, stops the fall-back too).
fn penalised(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<(Converged, usize)> {
    let in_plane = system.is_in_plane();
    // a spatial chain's target with its turns: turned about φ with the linking kept
    // (`solve::turns`); where no way keeps it, the stages below (the output's `twist`
    // then says what was found)
    if let Some(found) = turns::turn(system, in_plane, params, budget) {
        return Some(found);
    }
    let mut x = system.cold_start();
    let turning = turning_stages(system);
    // turned targets: every stage with the stiff spring, so that the tip follows within a
    // few per cent of each quarter turn (a soft one lets the rod's own torque unwind it
    // past the branch cut of the spring's log)
    for stage in &turning {
        x = minimize_penalised(stage, SPRING_SCALES[1], in_plane, x, params, budget)
            .ok()?
            .state;
    }
    let scales = if turning.is_empty() {
        &SPRING_SCALES[..]
    } else {
        &SPRING_SCALES[1..]
    };
    let mut errors = Vec::with_capacity(scales.len() + 1);
    errors.push(system.tip_error(&x));
    for &c in scales {
        x = minimize_penalised(system, c, in_plane, x, params, budget)
            .ok()?
            .state;
        errors.push(system.tip_error(&x));
    }
    // a spring too soft for the reaction the target needs (a rod shortened by ΔL buckles
    // only once W·ΔL passes its Euler load) leaves the tip where it was as the spring
    // stiffens: while the last stage did not halve the tip's distance from the target and it
    // is more than a tenth of the straight rod's (and 1 % of L, in L and rad), stiffen it
    // tenfold
    let mut c = scales[scales.len() - 1];
    let mut extra = 0;
    let allowed = (0.1 * errors[0]).min(0.01);
    // (a guide's length is free in the exact iteration: its clamp stage need not buckle)
    let guide = matches!(system.kind, Kind::Guide { .. });
    // a heavy rod (a cable, wL³/EI in the thousands) is pulled off its target by its
    // weight: the pin's share of it, at most wL, against the spring's W_p = 3EI/(cL³),
    // leaves the tip up to c·(wL³/EI)/3·L away, which falls tenfold at every stiffening
    // and may still leave the exact iteration too far to start from (a cable of
    // wL³/EI = 1.6e4 between a clamp and a pin: 0.38·L after three extra stages, from
    // which Newton fails at n = 20 and 100). While that bound exceeds `HEAVY_START`
    // (c > c_w = 3·HEAVY_START·EI/(wL³)) and so does the tip's distance, stiffen
    let heavy = {
        let rod = &system.rod;
        let w = system.loads.mass_per_length * system.loads.gravity.norm();
        let ei = rod.bending_stiffness_x().max(rod.bending_stiffness_y());
        3.0 * HEAVY_START * ei / (w * rod.length.powi(3)).max(f64::MIN_POSITIVE)
    };
    let stuck = |errors: &[f64], c: f64| {
        let n = errors.len();
        !guide
            && errors[n - 1] > allowed
            && (errors[n - 1] > 0.5 * errors[n - 2] || (c > heavy && errors[n - 1] > HEAVY_START))
    };
    while extra < 5 && stuck(&errors, c) {
        c *= 0.1;
        extra += 1;
        // a stiffer spring from the last stage's state: more iterations than one stage (as
        // in `settle`); one that still fails (the full model's shear under the stiffest
        // spring) ends the stiffening, and the exact iteration starts from the last state
        let patient = SolveParams {
            max_iterations: 3 * params.max_iterations,
            ..*params
        };
        let Ok(found) = minimize_penalised(system, c, in_plane, x.clone(), &patient, budget) else {
            break;
        };
        x = found.state;
        errors.push(system.tip_error(&x));
    }
    // a rod stretched between its held ends (a tensioned beam: an S-bend between offset
    // parallel clamps) is left by the springs above with its tip short along the chord and
    // nearly no tension: the stages of `stretch` carry it to the tension the target needs
    // (`solve::stretch`)
    if let Some(axis) = stretched_chord(system, &x) {
        if let Some((found, stages)) = stretch(system, &x, c, &axis, in_plane, params, budget) {
            x = found;
            extra += stages;
        }
    }
    let steps = turning.len() + scales.len() + extra + 1;
    match newton(system, 1.0, x.clone(), params, budget) {
        Ok(converged) => Some((converged, steps)),
        // the exact constraint fails from the spring's state (an inextensible rod straight
        // along its held axis is singular there): restart along the state's most unstable
        // direction, as after an unstable equilibrium
        Err(failure) if !failure.budget && params.seek_stable_branch => {
            let direction = lowest_direction(system, &x)?;
            let start = Converged {
                state: x,
                iterations: 0,
                history: Vec::new(),
                residual: failure.residual,
            };
            let restart =
                |s: &System, x: State, p: &SolveParams, b: &mut Budget| settle(s, x, p, b);
            seek_stable_branch(
                system,
                &start,
                &direction,
                &AMPLITUDES,
                params,
                budget,
                restart,
            )
            .map(|(c, _)| (c, steps + 1))
        }
        Err(_) => None,
    }
}

/// Continuation in λ from the straight rod with the tangent predictor.
fn follow_tangent(
    system: &System,
    params: &SolveParams,
    budget: &mut Budget,
) -> Result<(Converged, usize), Stopped> {
    let mut x: State = system.cold_start();
    let (mut lambda, mut steps) = (0.0_f64, 0usize);
    let mut tangent = system.tangent(&x, 0.0);
    // the first step: the linear response moved by half the allowed jump
    let mut step = match &tangent {
        Some(t) => {
            let linear = system.configuration_distance(&advance(&x, t, 1.0), &x);
            (0.5 * params.max_continuation_jump / linear.max(f64::MIN_POSITIVE)).min(1.0)
        }
        None => 0.125,
    };
    let mut last = None;
    // the tangent at the previous equilibrium and the step since: the predictor's curvature
    let mut previous: Option<(State, f64)> = None;
    while lambda < 1.0 {
        let target = (lambda + step).min(1.0);
        let h = target - lambda;
        let guess = match (&tangent, &previous) {
            // Hermite: x + h t + h²/(2 h₀) (t − t₀)
            (Some(t), Some((t0, h0))) => {
                let bend = advance(t, t0, -1.0);
                advance(&advance(&x, t, h), &bend, h * h / (2.0 * h0))
            }
            (Some(t), None) => advance(&x, t, h),
            _ => x.clone(),
        };
        let r = equilibrium(system, target, guess.clone(), params, budget);
        match r {
            Ok(c) => {
                let deviation = system.configuration_distance(&c.state, &guess);
                if deviation > params.max_continuation_jump && step > params.min_continuation_step {
                    // converged, but far from the prediction: perhaps on another branch
                    step *= (0.5 * (params.max_continuation_jump / deviation).sqrt()).max(0.1);
                    continue;
                }
                steps += 1;
                lambda = target;
                x = c.state.clone();
                previous = tangent.take().map(|t| (t, h));
                tangent = system.tangent(&x, lambda);
                // deviation ∝ step² at least: aim at half the allowed jump
                let grow = (0.5 * params.max_continuation_jump / deviation.max(1e-12)).sqrt();
                step *= grow.clamp(0.5, 3.0);
                last = Some(c);
            }
            Err(failure) => {
                step *= 0.25;
                if failure.budget || step < params.min_continuation_step {
                    return Err(Stopped {
                        failure,
                        reached: lambda,
                        last: (steps > 0).then(|| Box::new((x.clone(), steps))),
                    });
                }
            }
        }
    }
    last.map(|c| (c, steps)).ok_or_else(|| Stopped {
        failure: super::newton::Failure {
            residual: f64::MAX,
            reason: "no continuation step was taken".into(),
            budget: false,
        },
        reached: 0.0,
        last: None,
    })
}
