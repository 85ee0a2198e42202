//! Snap-through of a bistable arch under displacement control: a strip buckled into an arch
//! between clamps 0.9·L apart, both clamps turned by α in opposite senses, step by step,
//! every solve warm-started from the last.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, Solution, SolveParams, Stability, State, TipCondition};

use super::shortening::{clamped_elastica, strip};

/// The arch with both clamps turned by α (the base by −α about y, the tip by +α), clamps
/// 0.9 m apart; the middle's deflection along x tells the branch.
fn arch(alpha: f64) -> Problem {
    let tip = TipCondition::Pose(Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.9),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, alpha, 0.0)),
    ));
    let mut problem = Problem::new(strip(), ElementModel::PlanarExtensible, 60, tip);
    problem.world_from_base = Isometry3::rotation(Vector3::new(0.0, -alpha, 0.0));
    problem
}

fn lowest(s: &Solution) -> f64 {
    match s.report.stability {
        Stability::Stable { min_eigenvalue } => min_eigenvalue,
        ref other => panic!("not stable: {other:?}"),
    }
}

/// From α = 0 (the arch bulging +x, the clamped elastica's first mode) up to α = 1 in steps
/// of 0.05 and back: the +x branch is followed warm until its lowest eigenvalue has fallen
/// below a tenth of its start (a limit point ahead, where this branch and an unstable one
/// meet); the next step cannot follow the warm state, says so (`warm_start_lost`) and lands
/// on the other branch, bulging −x, stable; that branch is followed on, and back down to
/// α = 0, where it is the mirror image of the first: both match the elastica's middle
/// deflection ±kL/K(k) to the discretisation error (2e-3 at n = 60). Every step is stable.
#[test]
fn a_bistable_arch_snaps_through_at_its_limit_point_and_says_so() {
    let (_, _, w) = clamped_elastica(strip().bending_stiffness_y(), 0.9);
    let params = SolveParams::default();
    let first = solve(&arch(0.0), &params, None).expect("the arch");
    let middle = |s: &Solution| s.shape[30].x;
    assert!(
        (middle(&first) - w).abs() < 2e-3 * w,
        "α = 0: {} vs {w}",
        middle(&first)
    );
    let start = lowest(&first);
    let mut warm: State = first.state.clone();
    let (mut last_lowest, mut snapped) = (start, None);
    let mut alphas: Vec<f64> = (1..=20).map(|k| 0.05 * k as f64).collect();
    alphas.extend((0..20).rev().map(|k| 0.05 * k as f64));
    for (step, &alpha) in alphas.iter().enumerate() {
        let s = solve(&arch(alpha), &params, Some(&warm))
            .unwrap_or_else(|e| panic!("α = {alpha}: {e}"));
        let e = lowest(&s);
        match (snapped, s.report.warm_start_lost) {
            (None, false) => {
                assert!(middle(&s) > 0.0, "α = {alpha}: left the +x branch silently");
                assert!(e < last_lowest, "α = {alpha}: the lowest eigenvalue grew");
            }
            (None, true) => {
                assert!(
                    middle(&s) < 0.0,
                    "α = {alpha}: lost the warm start but not the branch"
                );
                assert!(
                    last_lowest < 0.1 * start,
                    "α = {alpha}: snapped far from a limit point ({last_lowest} of {start})"
                );
                snapped = Some(step);
            }
            (Some(_), lost) => {
                assert!(!lost && middle(&s) < 0.0, "α = {alpha}: left the −x branch");
            }
        }
        last_lowest = e;
        warm = s.state.clone();
        if step + 1 == alphas.len() {
            assert!(
                (middle(&s) + w).abs() < 2e-3 * w,
                "back at α = 0: {} vs {}",
                middle(&s),
                -w
            );
        }
    }
    assert!(snapped.is_some(), "never snapped through up to α = 1");
}
