//! A rod stretched between its held ends: the way to its equilibrium by energy descent in
//! body coordinates, from the straight rod's spring state (`cold`) and from a warm start
//! (`continuation`) (`docs/solver.md` §5.2).
//!
//! Held ends farther apart than bending can span (an S-bend between parallel clamps offset
//! sideways) make the rod a tensioned beam: bending is a boundary layer of width √(EI/T) at
//! each end, and the rod is stiffer along its chord (EA/L) than sideways (3EI/L³ untensioned,
//! ~T/L tensioned) by orders of magnitude. Two things fail there:
//! - the continuation spring of the bending scale (`System::spring`) is ~EA·L²/3EI times too
//!   soft along the chord, so its stages leave the tip short with almost no tension, and the
//!   Newton iteration from there must raise the tension by ~EA·Δ/L while the shape changes
//!   from a cubic S to the boundary layers: its line search takes steps of 1/16 to 1/32;
//! - the bordered Newton iteration in joint coordinates loses its accuracy near a scaled
//!   residual of 1e-6 once the rod is tensioned (measured on the carriages' S-bend, n = 50
//!   and 100: the line search finds no decrease there; the dense LU converges only linearly):
//!   the geometric stiffness T·δ couples every joint to every later one through lever arms
//!   that the joint coordinates accumulate, where the body-coordinate Hessian of energy
//!   descent is block tridiagonal and well scaled.
//!
//! So the spring is made as stiff along the chord as the rod is (over c), and the exact
//! constraint is then reached by the method of multipliers on that spring (an augmented
//! Lagrangian, §4.4), all by energy descent.

use nalgebra::Vector3;

use super::descent::minimize_spring;
use super::newton::{newton_in, Budget, Converged, Workspace};
use super::params::SolveParams;
use super::report::State;
use super::system::{Eval, Kind, System};

/// The compliance scale of the augmented-Lagrangian stages of [`stretch`].
const STRETCH_SCALE: f64 = 2e-4;

/// The residual the multipliers can attain: the stiff chord spring's force carries the
/// rounding of the tip position times EA/(c′L) (~1e-7 N at the carriages' 600 N), which a
/// descent stage cannot resolve below a scaled residual of ~1e-10 to 5e-10 (measured: below
/// that a stage may wander for its 25 iterations). Like a Newton step below rounding
/// (`docs/solver.md` §6), a state within it is accepted, if within
/// [`SolveParams::stall_tolerance`] too.
const STRETCH_FLOOR: f64 = 1e-9;

/// The most augmented-Lagrangian stages [`stretch`] takes.
const STRETCH_STAGES: usize = 12;

/// The way to a stretched rod's equilibrium from the spring state `start` of the stages of
/// scale c (`docs/solver.md` §5.2):
/// 1. energy descent with the spring of scale c made as stiff along the chord u as the rod
///    (over c), EA/(cL): the tension rises to within c/(1 + c) of what the target needs;
/// 2. [`approach`]: a few bordered Newton iterations, then the method of multipliers.
///
/// Returns the state and the number of continuation steps taken (2).
pub(crate) fn stretch(
    system: &System,
    start: &State,
    c: f64,
    axis: &Vector3<f64>,
    in_plane: bool,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<(State, usize)> {
    let (l, ea) = (system.rod.length, system.rod.axial_stiffness());
    let mut x = minimize_spring(
        system,
        c,
        None,
        Some((axis, ea / (c * l))),
        in_plane,
        start.clone(),
        params,
        budget,
    )
    .ok()?
    .state;
    x = approach(system, x, axis, in_plane, params, budget)?.state;
    Some((x, 2))
}

/// The most Newton iterations [`approach`] takes before the multipliers: from a tensioned
/// state it reaches its floor near 1e-6 in 3 to 7.
const NEWTON_FIRST: usize = 8;

/// From a state near a stretched rod's equilibrium: the bordered Newton iteration (at most
/// [`NEWTON_FIRST`] iterations), which converges fast until its steps lose their accuracy,
/// then, from where it stopped, the method of multipliers ([`multipliers`]). `None` if
/// neither converges (or the budget ran out).
fn approach(
    system: &System,
    start: State,
    axis: &Vector3<f64>,
    in_plane: bool,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<Converged> {
    let used = budget.used;
    let mut x = start;
    let mut ws = Workspace::default();
    let quick = SolveParams {
        max_iterations: NEWTON_FIRST.min(params.max_iterations),
        ..*params
    };
    match newton_in(system, 1.0, &mut x, &quick, budget, &mut ws, false) {
        Ok(iterations) => {
            return Some(Converged {
                state: x,
                iterations,
                residual: ws.ev.norm,
                history: std::mem::take(&mut ws.history),
            })
        }
        Err(failure) if failure.budget => return None,
        // x is where the iteration stopped: every accepted step lowered the residual
        Err(_) => {}
    }
    let x = multipliers(system, x, axis, in_plane, params, budget)?;
    accepted(system, x, params, budget.used - used)
}

/// The method of multipliers on the stiff chord spring: energy descent with the spring at
/// scale c′ = [`STRETCH_SCALE`] (EA/(c′L) along u), shifted to carry the last stage's
/// reaction at the target (an augmented Lagrangian, §4.4), until the exact problem's
/// residual test passes (at most [`STRETCH_STAGES`] stages). Each stage cuts the tip's error
/// by the ratio of the rod's stiffness to the spring's in each direction (so the spring's
/// bending scale is shrunk by the tension: sideways a tensioned rod is stiffer than 3EI/L³
/// by ~T·L²/3EI), and is solved only to 1e-3 of the residual it starts from.
fn multipliers(
    system: &System,
    mut x: State,
    axis: &Vector3<f64>,
    in_plane: bool,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<State> {
    let (l, ea) = (system.rod.length, system.rod.axial_stiffness());
    let c = STRETCH_SCALE;
    for _ in 0..STRETCH_STAGES {
        let exact = system.eval(&x, 1.0);
        if attained(&exact, params) {
            return Some(x);
        }
        // a stage cuts the exact residual by ~1e-2: it need not be solved much finer
        let stage = SolveParams {
            tolerance: params
                .tolerance
                .max(1e-3 * exact.norm)
                .max(STRETCH_FLOOR.min(params.stall_tolerance)),
            ..*params
        };
        let params = &stage;
        let shift = x.reaction;
        // sideways the tensioned rod is as stiff as 3EI/L³ + T/L (a string's T/L): the
        // spring's bending scale shrinks by that ratio, so that a stage cuts the lateral
        // error by ~c′ too (with 3EI/(c′L³) alone, by 0.08 a stage at the carriages' 600 N)
        let ei = reference_bending(system);
        let tension = shift.fixed_rows::<3>(3).dot(axis).max(0.0);
        let lateral = 3.0 * ei / (l * l * l);
        let scale = c * lateral / (lateral + tension / l);
        x = minimize_spring(
            system,
            scale,
            Some(&shift),
            Some((axis, ea / (c * l))),
            in_plane,
            x,
            params,
            budget,
        )
        .ok()?
        .state;
    }
    Some(x)
}

/// Whether a held tip's spring state `x` needs the stages of [`stretch`], and along which
/// direction: the unit chord u = p_t/|p_t|.
///
/// A rod whose held ends are farther apart than bending alone can span must stretch: an
/// S-bend between parallel clamps offset by d needs ≈ 0.6d²/L. It is then a tensioned beam,
/// stiffer along its chord (EA/L) than sideways (3EI/L³) by ~EA·L²/3EI. The springs of the
/// bending scale leave its tip short along the chord with almost no tension, and the Newton
/// iteration from there must raise the tension by ~EA·Δ/L while the shape changes from a
/// cubic S to the tensioned beam's boundary layers of width √(EI/T): its line search takes
/// steps of 1/16 to 1/32 and it runs out of iterations (`docs/solver.md` §5.2).
///
/// The length bending needs is estimated by the small-slope cubic between the end tangents
/// (the untensioned beam): with a₀, a₁ the parts of the base and tip tangents across the
/// chord c = |p_t|, ℓ = c·(1 + (2|a₀|² − a₀·a₁ + 2|a₁|²)/30) (a pin's free tip tangent at
/// the least, a₁ = a₀/4: ℓ = c·(1 + |a₀|²/16)). Taken when the model is extensible, both
/// slopes are small (|a| ≤ 1/2: a bent rod whose chord is steep to its ends spans its
/// target by bending), ℓ > L, and the tension the stretch needs, EA(ℓ − L)/L, exceeds both
/// the spring's force and the bending scale EI/L² (Newton would have to more than double
/// the force).
pub(crate) fn stretched_chord(system: &System, x: &State) -> Option<Vector3<f64>> {
    if !system.model.is_extensible() {
        return None;
    }
    let (target, tip_tangent) = match system.kind {
        Kind::Pose(t) => (t.position, Some(t.rotation.column(2).into_owned())),
        Kind::Pin(p) => (p, None),
        _ => return None,
    };
    let chord = target.norm();
    if chord.is_nan() || chord <= 0.0 {
        return None;
    }
    let u = target / chord;
    let across = |t: &Vector3<f64>| t - u * t.dot(&u);
    let a0 = across(&Vector3::z());
    let (a1, small) = match tip_tangent {
        Some(t) => {
            let a1 = across(&t);
            let lateral = 2.0 * a0.norm_squared() - a0.dot(&a1) + 2.0 * a1.norm_squared();
            (a1.norm(), lateral / 30.0)
        }
        None => (0.0, a0.norm_squared() / 16.0),
    };
    if a0.norm() > 0.5 || a1 > 0.5 {
        return None;
    }
    let needed_length = chord * (1.0 + small);
    let (l, ea) = (system.rod.length, system.rod.axial_stiffness());
    let ei = system
        .rod
        .bending_stiffness_x()
        .max(system.rod.bending_stiffness_y());
    let force = x.reaction.fixed_rows::<3>(3).norm();
    let needed = ea * (needed_length - l) / l;
    (needed > force.max(ei / (l * l))).then_some(u)
}

/// The tension T·L²/EI beyond which a warm start is polished by [`polish`] before the Newton
/// iteration is tried (the carriages' rod: ~1200; the Newton iteration from a tensioned
/// state stalls near 1e-6 there).
const STRING_REGIME: f64 = 100.0;

/// Whether a warm start `x` of a held tip is a rod in the string regime: an extensible model,
/// pose or pin, and a tension along the chord above [`STRING_REGIME`]·EI/L².
pub(crate) fn in_string_regime(system: &System, x: &State) -> bool {
    let target = match system.kind {
        Kind::Pose(t) => t.position,
        Kind::Pin(p) => p,
        _ => return false,
    };
    let chord = target.norm();
    if !system.model.is_extensible() || chord.is_nan() || chord <= 0.0 {
        return false;
    }
    let (l, ei) = (system.rod.length, reference_bending(system));
    // the reaction is the force the held tip exerts on the rod: along +u in tension
    let tension = x.reaction.fixed_rows::<3>(3).dot(&(target / chord));
    tension * l * l / ei > STRING_REGIME
}

/// From a warm start `warm` near the equilibrium of a stretched rod: the method of
/// multipliers ([`multipliers`]) from its reaction, `None` if it does not converge. (The
/// Newton iterations of [`approach`] cost a jittering engine step more than they save.)
pub(crate) fn polish(
    system: &System,
    warm: &State,
    in_plane: bool,
    params: &SolveParams,
    budget: &mut Budget,
) -> Option<Converged> {
    let target = match system.kind {
        Kind::Pose(t) => t.position,
        Kind::Pin(p) => p,
        _ => return None,
    };
    let used = budget.used;
    let axis = target.normalize();
    let x = multipliers(system, warm.clone(), &axis, in_plane, params, budget)?;
    accepted(system, x, params, budget.used - used)
}

/// The multipliers' final state `x`, found in `iterations`, as a converged solution of the
/// exact problem when its evaluation is [`attained`].
fn accepted(
    system: &System,
    x: State,
    params: &SolveParams,
    iterations: usize,
) -> Option<Converged> {
    let ev = system.eval(&x, 1.0);
    attained(&ev, params).then(|| Converged {
        state: x,
        iterations,
        history: vec![ev.norm],
        residual: ev.norm,
    })
}

/// Whether the exact problem's evaluation passes its residual test, or lies within the
/// multipliers' attainable accuracy ([`STRETCH_FLOOR`], at most the stall tolerance).
fn attained(ev: &Eval, params: &SolveParams) -> bool {
    ev.converged(params.tolerance)
        || (ev.norm.is_finite() && ev.norm <= STRETCH_FLOOR.min(params.stall_tolerance))
}

fn reference_bending(system: &System) -> f64 {
    system
        .rod
        .bending_stiffness_x()
        .max(system.rod.bending_stiffness_y())
}
