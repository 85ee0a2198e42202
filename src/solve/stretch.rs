//! A rod stretched between its held ends: the tension stage of the way from the straight
//! rod (`cold`) (`docs/solver.md` §5.2).
//!
//! Held ends farther apart than bending can span (an S-bend between parallel clamps offset
//! sideways) make the rod a tensioned beam: bending is a boundary layer of width √(EI/T) at
//! each end, and the rod is stiffer along its chord (EA/L) than sideways (3EI/L³ untensioned,
//! ~T/L tensioned) by orders of magnitude. The continuation spring of the bending scale
//! (`System::spring`) is ~EA·L²/3EI times too soft along the chord, so its stages leave the
//! tip short with almost no tension, and the Newton iteration from there must raise the
//! tension by ~EA·Δ/L while the shape changes from a cubic S to the boundary layers (its line
//! search then takes short steps: without this stage the sweep of
//! `tests/hard_cases/stretched.rs` takes up to 81 iterations where it takes 35 with it).
//! So one more descent stage makes the spring as stiff along the chord as the rod is (over
//! c); the exact constraint is then the bordered Newton iteration's, exact on a tensioned
//! rod in body coordinates (`system::body`).

use nalgebra::Vector3;

use super::descent::minimize_spring;
use super::newton::Budget;
use super::params::SolveParams;
use super::report::State;
use super::system::{Kind, System};

/// The tension stage of a stretched rod from the spring state `start` of the stages of
/// scale c (`docs/solver.md` §5.2): energy descent with the spring of scale c made as stiff
/// along the chord u as the rod (over c), EA/(cL), so that the tension rises to within
/// c/(1 + c) of what the target needs. The exact constraint is then the bordered Newton
/// iteration's, whose step on a tensioned rod is taken in body coordinates
/// (`system::body`). Returns the state and the number of continuation steps taken (1).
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
    let x = minimize_spring(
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
    Some((x, 1))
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
