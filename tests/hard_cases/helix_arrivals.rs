//! The 2-turn helix tilted 60° at α = 50–70 (issue 22): where the proportional load path
//! from the straight rod really goes, and where Kirchhoff's helix lies on it.
//!
//! The path reaches λ = 1 three times in turn: first at an equilibrium A 4.7e-2 to 0.1·L
//! off the helix (what `solve` returns: the first arrival), then, past a turning point just
//! above the load (λ = 1.0006 to 1.009), at the closed-form helix H, then, past a turning
//! point below it, at a third C. det K is positive at A and C and negative at H, which is
//! therefore divergence-unstable (`solve::oracle::load_crossings`); det K changes sign
//! only where t_λ does, at the turning points: no branch point on the path. A is checked
//! against a shooting of the continuous rod (`reference::dead_tip`), H against
//! the closed form.

use rodchain::rod::ElementModel;
use rodchain::solve::oracle::load_crossings;
use rodchain::solve::{solve, Problem, SolveParams};

use super::common::{dead, paper_rod};
use super::helices::helix_load;
use super::reference;

/// The 2-turn helix tilted 60° at α = 50, 60 and 70, from the straight rod with default
/// parameters (thin): converged within the default 400 iterations; the first arrival A at
/// λ = 1 within 7e-3·L of the shooting at n = 50 (measured 5.6e-3, 2.5e-3 and 1.8e-3: near
/// the turning point at λ ≈ 1.0006 the chain's 1/n² error is amplified) and second order
/// (n = 100 three to five and a half times closer: measured 4.1 to 4.4), and 2e-2·L or more
/// off the helix (measured 4.7e-2 to 0.10). The path's crossings of λ = 1 (`load_crossings`,
/// n = 50): the first is the solve's answer (its tip within 1e-7·L), det K > 0 there; the
/// second, one turning point later and above λ = 1, is the helix within 6e-3·L (measured
/// 4.8e-3, 2.9e-3, 2.9e-3; 1.1e-3 to 7e-4 at n = 100, second order), det K < 0; the third
/// has det K > 0; no branch point between. The shooting's own error (RK4, h = L/1024 on
/// curvatures |κ| ≤ 4π/L, Richardson-extrapolated) is below 1e-8·L.
///
/// Prints the table of `docs/hard-cases.md` ("The 2-turn helix tilted 60° past α = 40").
#[test]
fn the_two_turn_helix_tilted_60_degrees_is_the_load_paths_second_arrival() {
    println!("| α | iterations | continuation steps | turning points (λ) | A: tip off the shooting / L, n = 50 | n = 100 | A off the helix / L | det K at A | H: turning points before it | H: tip off the helix / L, n = 50 | n = 100 | det K at H | det K at the third |");
    println!("|---:|---:|---:|---|---:|---:|---:|---:|---|---:|---:|---:|---:|");
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let list = |l: &[f64]| {
        l.iter()
            .map(|v| format!("{v:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for alpha in [50.0, 60.0, 70.0] {
        let (force, couple, omega) = helix_load(ei, 1.0, 2.0, 60f64.to_radians(), alpha);
        let helix = super::reference::helix::pure_couple(1.0, ei, gj, omega * ei)
            .expect("helix")
            .position;
        let problem = |n| Problem::new(rod, ElementModel::Thin, n, dead(force, couple));
        let params = SolveParams::default();
        let mut off_shooting = Vec::new();
        let mut off_helix = Vec::new();
        let mut first = None;
        for n in [50, 100] {
            let s = solve(&problem(n), &params, None)
                .unwrap_or_else(|e| panic!("α = {alpha}, n = {n}: {e}"));
            let tip = s.tip.translation.vector;
            let shooting = reference::dead_tip::clamped_tip(ei, gj, force, couple, tip)
                .expect("the shooting converges");
            off_shooting.push((tip - shooting).norm());
            let crossings = load_crossings(&problem(n), &params, 3, 1.9, 4000, n == 50)
                .unwrap_or_else(|e| panic!("α = {alpha}, n = {n}: {e}"));
            assert_eq!(crossings.len(), 3, "α = {alpha}, n = {n}: {crossings:?}");
            assert!(
                (crossings[0].tip - tip).norm() < 1e-7,
                "α = {alpha}, n = {n}: the first crossing is the solve's"
            );
            let signs: Vec<f64> = crossings.iter().map(|c| c.determinant_sign).collect();
            assert_eq!(signs, [1.0, -1.0, 1.0], "α = {alpha}, n = {n}: det K");
            assert!(
                crossings.iter().all(|c| !c.branch_point_passed),
                "α = {alpha}, n = {n}: a branch point"
            );
            let (before, at) = (&crossings[0].turning_points, &crossings[1].turning_points);
            assert!(
                at.len() == before.len() + 1 && at[before.len()] > 1.0,
                "α = {alpha}, n = {n}: turning points {before:?} then {at:?}"
            );
            off_helix.push((crossings[1].tip - helix).norm());
            if n == 50 {
                first = Some((s, (tip - helix).norm(), crossings));
            }
        }
        let (s, a_off, crossings) = first.expect("n = 50");
        println!(
            "| {alpha} | {} | {} | {} | {:.1e} | {:.1e} | {a_off:.1e} | {:+} | {} | {:.1e} | {:.1e} | {:+} | {:+} |",
            s.report.iterations,
            s.report.continuation_steps,
            list(&s.report.turning_points),
            off_shooting[0],
            off_shooting[1],
            crossings[0].determinant_sign,
            list(&crossings[1].turning_points),
            off_helix[0],
            off_helix[1],
            crossings[1].determinant_sign,
            crossings[2].determinant_sign,
        );
        let what = format!("α = {alpha}");
        let turning = &s.report.turning_points;
        assert!(
            turning.len() % 2 == 0 && turning.iter().all(|l| *l > 0.0 && *l < 1.0),
            "{what}: turning points {turning:?}"
        );
        assert!(a_off > 2e-2, "{what}: A is {a_off:e}·L off the helix");
        let order = off_shooting[0] / off_shooting[1];
        assert!(
            off_shooting[0] < 7e-3 && (3.0..5.5).contains(&order),
            "{what}: A off the shooting {off_shooting:?}"
        );
        let order = off_helix[0] / off_helix[1];
        assert!(
            off_helix[0] < 6e-3 && (3.0..5.5).contains(&order),
            "{what}: H off the helix {off_helix:?}"
        );
    }
}

/// The 3-turn helix tilted 60° at α = 40–60, whose chain of 50 elements is 1.2e-3 to
/// 1.3e-3·L off the closed form (`helices_under_…`), with `tolerance` 1e-3 (the user's
/// setting, Richardson n selection): the result is within 1e-4·L of the closed form
/// (measured 1.9e-5 to 5.6e-5, the extrapolated pair (32, 64)), and its own estimate is
/// no less than half the true error (measured 1.0 to 1.9 times it).
#[test]
fn the_three_turn_helix_tilted_60_degrees_meets_1e_3_with_a_tolerance() {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    for alpha in [40.0, 50.0, 60.0] {
        let (force, couple, omega) = helix_load(ei, 1.0, 3.0, 60f64.to_radians(), alpha);
        let helix = super::reference::helix::pure_couple(1.0, ei, gj, omega * ei)
            .expect("helix")
            .position;
        let problem = Problem::new(rod, ElementModel::Thin, 50, dead(force, couple));
        let (s, r) = rodchain::solve::solve_to_tolerance(&problem, 1e-3, &SolveParams::default())
            .unwrap_or_else(|e| panic!("α = {alpha}: {e}"));
        let tip = r
            .extrapolated
            .as_ref()
            .map_or(s.tip.translation.vector, |e| e.tip.translation.vector);
        let error = (tip - helix).norm();
        println!(
            "3 turns, 60°, α = {alpha}, tolerance 1e-3: n = {}{}, estimated {:.1e}, true {error:.1e}, {} iterations",
            r.segments,
            if r.extrapolated.is_some() { " (extrapolated)" } else { "" },
            r.estimated_error,
            s.report.iterations
        );
        assert!(
            error < 1e-4 && r.estimated_error > 0.5 * error,
            "α = {alpha}: {error:e} off, estimated {:e}",
            r.estimated_error
        );
    }
}

/// The turning points a solve reports are the path's, not its steps': at the jump bounds
/// 0.3 (the default), 0.1 and 0.03, the same number, each within 5e-3 in λ of the default's
/// (measured up to 2.6e-3, the estimate λ* from dλ/ds linear over a step being second order
/// in the step) — for
/// the narrow fold pair of the 2-turn helix tilted 30° at α = 30 (λ = 0.619, 0.618), the
/// 2-turn 30° at α = 50, and none at all for the 3-turn helices tilted 30° at α = 40 and
/// 60° at α = 30, whose continuation in λ spent its 100 iterations without a fold; and
/// through the narrow pair the walk from the straight rod passes no branch point (det K,
/// dense, at the default bound).
#[test]
fn the_turning_points_do_not_depend_on_the_step() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    for (turns, tilt, alpha, count) in [
        (2.0, 30.0, 30.0, 2),
        (2.0, 30.0, 50.0, 2),
        (3.0, 30.0, 40.0, 0),
        (3.0, 60.0, 30.0, 0),
    ] {
        let (force, couple, _) = helix_load(ei, 1.0, turns, f64::to_radians(tilt), alpha);
        let problem = Problem::new(rod, ElementModel::Thin, 50, dead(force, couple));
        let mut first: Option<Vec<f64>> = None;
        for jump in [0.3, 0.1, 0.03] {
            let what = format!("{turns} turns, {tilt}°, α = {alpha}, jump {jump}");
            let params = SolveParams {
                max_continuation_jump: jump,
                ..SolveParams::default()
            };
            let s = solve(&problem, &params, None).unwrap_or_else(|e| panic!("{what}: {e}"));
            let turning = s.report.turning_points;
            assert_eq!(turning.len(), count, "{what}: {turning:?}");
            let reference = first.get_or_insert_with(|| turning.clone());
            assert!(
                turning
                    .iter()
                    .zip(reference.iter())
                    .all(|(a, b)| (a - b).abs() < 5e-3),
                "{what}: {turning:?} against {reference:?}"
            );
        }
        if alpha != 30.0 || turns != 2.0 {
            continue;
        }
        let walk = load_crossings(&problem, &SolveParams::default(), 1, 1.0, 2000, true)
            .unwrap_or_else(|e| panic!("{turns} turns, {tilt}°, α = {alpha}: {e}"));
        assert!(
            walk[0].turning_points.len() == count && !walk[0].branch_point_passed,
            "{turns} turns, {tilt}°, α = {alpha}: the walk's {walk:?}"
        );
    }
}
