//! `tolerance` chooses n and whether to extrapolate: 1e-6·L on the α = 10 cantilever is met
//! (against the exact elastica) in less time than a plain n = 400 solve, and the estimated
//! error is within a factor 3 of the true one.

use std::f64::consts::PI;
use std::time::Instant;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve, solve_to_tolerance_with, Extrapolation, Problem, Resolution, Solution, SolveParams,
    TipCondition,
};

use crate::common::{dead, paper_rod};
use crate::reference;

fn alpha_10() -> (Problem, Vector3<f64>) {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let exact =
        reference::elastica::cantilever_tip_force(1.0, ei, 10.0 * ei, 0.0).expect("elastica");
    let tip = dead(Vector3::new(10.0 * ei, 0.0, 0.0), Vector3::zeros());
    (
        Problem::new(rod, ElementModel::Planar, 400, tip),
        exact.position,
    )
}

/// The tip position of a tolerance result: the extrapolated one when there is one.
fn tip_of(solution: &Solution, resolution: &Resolution) -> Vector3<f64> {
    resolution
        .extrapolated
        .as_ref()
        .map_or(solution.tip.translation.vector, |e| {
            e.tip.translation.vector
        })
}

/// The best of 3 wall times of `run` [s].
fn best_of_3<T>(mut run: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..3 {
        let start = Instant::now();
        let out = run();
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(out);
    }
    (best, last.expect("three runs"))
}

#[test]
fn tolerance_1e_6_on_the_alpha_10_cantilever_is_met_faster_than_plain_n_400() {
    let (problem, exact) = alpha_10();
    let params = SolveParams::default();
    let (plain_seconds, plain) = best_of_3(|| solve(&problem, &params, None).expect("n = 400"));
    let (tolerance_seconds, (solution, resolution)) = best_of_3(|| {
        solve_to_tolerance_with(&problem, 1e-6, &params, Extrapolation::Allowed).expect("1e-6")
    });
    let error = (tip_of(&solution, &resolution) - exact).norm();
    let plain_error = (plain.tip.translation.vector - exact).norm();
    // Measured in the test profile, stability assessed in both: 0.5 ms against 40 ms (the
    // cold n = 400 solve continues from the straight rod; the tolerance's solves after the
    // first start from the last one), and the extrapolated (32, 64) pair is 1.2e-7·L off
    // where n = 400 is 2.5e-6·L off. A wide margin on a ratio measured in one run.
    assert!(resolution.extrapolated.is_some(), "{resolution:?}");
    assert!(error <= 1e-6, "tip error {error:e}·L > 1e-6");
    assert!(
        tolerance_seconds < plain_seconds,
        "tolerance 1e-6: {tolerance_seconds:.2e} s, plain n = 400: {plain_seconds:.2e} s (error {plain_error:e})"
    );
}

/// The true error of what the estimate measures, as a fraction of the length.
type TrueError = Box<dyn Fn(&Solution, &Resolution) -> f64>;

/// (what, problem, its true error).
fn problems() -> Vec<(&'static str, Problem, TrueError)> {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let (cantilever, exact_cantilever) = alpha_10();
    let circle = reference::elastica::pure_moment_circle(1.0, ei, PI * ei).expect("circle");
    let m = reference::helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let helix = reference::helix::pure_couple(1.0, ei, gj, m).expect("helix");
    let short = paper_rod(0.1, 0.0);
    let guided = reference::guided::fixed_guided_through(ei, 0.03, 0.075).expect("fixed-guided");
    let guide = TipCondition::Guide {
        world_from_guide: Isometry3::from_parts(
            Translation3::new(0.03, 0.0, 0.075),
            UnitQuaternion::identity(),
        ),
        total_length: 0.115,
    };
    let tip_error = move |exact: Vector3<f64>| {
        Box::new(move |s: &Solution, r: &Resolution| (tip_of(s, r) - exact).norm()) as TrueError
    };
    vec![
        ("cantilever α = 10", cantilever, tip_error(exact_cantilever)),
        (
            "half circle",
            Problem::new(
                rod,
                ElementModel::Planar,
                1,
                dead(Vector3::zeros(), Vector3::new(0.0, PI * ei, 0.0)),
            ),
            tip_error(circle.position),
        ),
        (
            "1.5-turn helix",
            Problem::new(rod, ElementModel::Thin, 1, dead(Vector3::zeros(), m)),
            tip_error(helix.position),
        ),
        (
            // the free end moves with the effective length: |δl|, over rod.length (0.1 m)
            "guide",
            Problem::new(short, ElementModel::Planar, 1, guide),
            Box::new(move |s: &Solution, r: &Resolution| {
                let l = r.extrapolated.as_ref().map_or(s.state.length, |e| e.length);
                (l - guided.effective_length).abs() / 0.1
            }),
        ),
    ]
}

#[test]
fn estimated_error_is_within_a_factor_3_of_the_true_error_plain_and_extrapolated() {
    // Measured ratios 0.96 to 1.06 (the estimates are a posteriori, over the widest gap
    // solved); a factor 3 is what the report promises.
    let params = SolveParams::default();
    for (what, problem, true_error) in problems() {
        for tolerance in [1e-4, 1e-6] {
            for extrapolation in [Extrapolation::Allowed, Extrapolation::Never] {
                let (s, r) = solve_to_tolerance_with(&problem, tolerance, &params, extrapolation)
                    .unwrap_or_else(|e| panic!("{what}, {tolerance:e}: {e}"));
                let error = true_error(&s, &r);
                let ratio = r.estimated_error / error;
                assert!(
                    (1.0 / 3.0..=3.0).contains(&ratio),
                    "{what}, tolerance {tolerance:e}, {extrapolation:?}: estimated {:e}, true {error:e}",
                    r.estimated_error
                );
            }
        }
    }
}
