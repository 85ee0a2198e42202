//! Error estimates for what users read (issue 22): near full reach a held tip's tension is
//! decided in a boundary layer √(EI/T) one or two elements wide, and its error is far
//! above the position's; the per-quantity estimates (the same results at n, 2n, … as the
//! position's) say so, `tolerance_on` bounds them, and the case output warns of the layer.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::case::{parse, solve_case, validate, CaseOutput};
use rodchain::rod::ElementModel;
use rodchain::solve::{
    prolong, solve, solve_to_tolerance_on, Extrapolation, Problem, Resolution, Solution,
    SolveParams, TipCondition, ToleranceOn,
};

use super::common::paper_rod;

/// The glass-fibre rod (L = 1 m, r = 1 mm, EA/(EI/L²) = 4·10⁶) held at a chord c·L from
/// its base, 30° off its axis, and turned by 30° (clamp) or free to turn (pin).
fn near_full_reach(chord: f64, clamp: bool) -> Problem {
    let beta = 30f64.to_radians();
    let p = Vector3::new(chord * beta.sin(), 0.0, chord * beta.cos());
    let tip = if clamp {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.0, beta, 0.0)),
        ))
    } else {
        TipCondition::Pin(p)
    };
    Problem::new(paper_rod(1.0, 0.0), ElementModel::PlanarExtensible, 8, tip)
}

/// The tip force of the result a resolution answered with (the extrapolated one when a
/// pair), and its relative error against `truth`.
fn force_error(s: &Solution, r: &Resolution, truth: &Solution) -> f64 {
    let f = r
        .extrapolated
        .as_ref()
        .map_or(s.tip_wrench.force, |e| e.tip_wrench.force);
    let exact = truth.tip_wrench.force;
    (f - exact).norm() / exact.norm()
}

/// The reference: the same problem at n = 3200 from the answer carried over (`prolong`:
/// the same branch). Its own error falls as 1/n²: from the plain errors measured at n = 256
/// (at most 1.3e-2 of the tension, at 0.999·L) it is at most 1.3e-2·(256/3200)² = 9e-5 of
/// the tension, under 5 % of the smallest error compared below (2e-3).
fn reference(problem: &Problem, s: &Solution) -> Solution {
    let n = 3200;
    let warm = prolong(&s.state, problem.model, n);
    solve(
        &Problem {
            segments: n,
            ..*problem
        },
        &SolveParams::default(),
        warm.as_ref(),
    )
    .expect("the n = 3200 reference")
}

/// `tolerance` 1e-4 on the position: the position estimate is met (3e-5 to 6e-5), while
/// the tension is off by 0.2 % to 2.9 % (the boundary layer is 1.5 elements wide at
/// n = 32 at 0.997·L); the tip force's estimate, from the same results, is within a
/// factor 3 of that true error (measured 0.64 to 1.5) for the clamp and the pin at 0.995,
/// 0.997 and 0.999·L, and far above the position's.
///
/// Prints the table of `docs/hard-cases.md` ("Error estimates near full reach"), with the
/// plain n = 50 solve's tension error beside it.
#[test]
fn near_full_reach_the_tension_estimate_is_within_3x_of_its_true_error() {
    let params = SolveParams::default();
    println!("| held tip | chord / L | T (N) | √(EI/T) / δ at n = 50 | tension error, n = 50 | n chosen | estimated_error (position) | tension error | its estimate | estimate / error |");
    println!("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|");
    for (chord, clamp) in [
        (0.995, true),
        (0.997, true),
        (0.999, true),
        (0.995, false),
        (0.997, false),
        (0.999, false),
    ] {
        let problem = near_full_reach(chord, clamp);
        let (s, r) = solve_to_tolerance_on(
            &problem,
            1e-4,
            ToleranceOn::Position,
            &params,
            Extrapolation::Allowed,
        )
        .unwrap_or_else(|e| panic!("{chord}·L: {e}"));
        let truth = reference(&problem, &s);
        let error = force_error(&s, &r, &truth);
        let estimate = r.estimates.tip_force;
        let what = format!("{chord}·L, clamp {clamp}, n = {}", r.segments);
        assert!(r.estimated_error <= 1e-4, "{what}: {r:?}");
        assert_eq!(r.estimates.position, r.estimated_error, "{what}");
        assert!(
            (error / 3.0..=3.0 * error).contains(&estimate),
            "{what}: tension error {error:e}, estimated {estimate:e}"
        );
        assert!(
            error > 10.0 * r.estimated_error,
            "{what}: the tension error {error:e} is not hidden behind {:e}",
            r.estimated_error
        );
        // the base carries the same force (no weight): the same estimate
        assert!((r.estimates.base_force - estimate).abs() <= 1e-9 * estimate);
        let at_50 = solve(
            &Problem {
                segments: 50,
                ..problem
            },
            &params,
            prolong(&s.state, problem.model, 50).as_ref(),
        )
        .expect("n = 50");
        let tension = truth.tip_wrench.force.norm();
        let ei = problem.rod.bending_stiffness_y();
        let chosen = r
            .extrapolated
            .as_ref()
            .map_or(format!("{}", r.segments), |e| {
                format!("({}, {})", e.segments.0, e.segments.1)
            });
        println!(
            "| {} | {chord} | {tension:.1} | {:.2} | {:.1} % | {chosen} | {:.1e} | {:.2} % | {:.2} % | {:.2} |",
            if clamp { "clamp" } else { "pin" },
            (ei / tension).sqrt() / (problem.rod.length / 50.0),
            100.0 * (at_50.tip_wrench.force - truth.tip_wrench.force).norm() / tension,
            r.estimated_error,
            100.0 * error,
            100.0 * estimate,
            estimate / error
        );
    }
}

/// `tolerance_on: force`: the tolerance bounds the end forces' estimate (1e-3 asked at the
/// 0.997·L clamp), n is chosen for it, and the true tension error is within 3 times it.
#[test]
fn a_tolerance_on_the_force_bounds_the_tension() {
    let problem = near_full_reach(0.997, true);
    let (s, r) = solve_to_tolerance_on(
        &problem,
        1e-3,
        ToleranceOn::Force,
        &SolveParams::default(),
        Extrapolation::Allowed,
    )
    .expect("solves");
    assert_eq!(r.tolerance_on, ToleranceOn::Force);
    assert!(r.estimates.of(ToleranceOn::Force) <= 1e-3, "{r:?}");
    let error = force_error(&s, &r, &reference(&problem, &s));
    assert!(error <= 3e-3, "tension error {error:e} ({r:?})");
}

fn case(extra: &str) -> String {
    format!(
        r#"{{ "rod": {{ "length": 1.0, "section": {{ "circle": {{ "radius": 0.001 }} }},
             "youngs_modulus": 56.0e9, "shear_modulus": 21.5e9 }},
           "model": "planar-extensible", {extra}
           "tip": {{ "pose": {{ "position": [0.4995, 0, 0.8651593783806543], "rotation": [[0.8660254037844387, 0, 0.5], [0, 1, 0], [-0.5, 0, 0.8660254037844387]] }} }} }}"#
    )
}

/// The case format: at n = 50 the clamp at 0.999·L (T ≈ 90 N, √(EI/T) ≈ 0.022 m, 1.1
/// elements of 0.02 m) is converged with a warning naming the layer; `tolerance_on` is
/// validated (a name it does not know, or with `segments`, is an error naming it), and a
/// tolerance run prints every estimate.
#[test]
fn the_case_output_warns_of_an_unresolved_layer_and_prints_every_estimate() {
    let run = |text: &str| {
        let case = validate(&parse(text, "near-reach").expect("parses"))?;
        Ok::<_, rodchain::case::CaseError>(CaseOutput::of(&solve_case(
            &case,
            &SolveParams::default(),
        )))
    };
    let out = run(&case(r#""segments": 50,"#)).expect("valid");
    assert_eq!(out.status, "converged");
    assert_eq!(out.warnings.len(), 1, "{:?}", out.warnings);
    assert!(
        out.warnings[0].contains("boundary layer"),
        "{:?}",
        out.warnings
    );
    let out = run(&case(r#""tolerance": 1e-4, "tolerance_on": "force","#)).expect("valid");
    assert_eq!(
        out.tolerance_on,
        Some("force"),
        "{:?} {:?}",
        out.status,
        out.message
    );
    let e = out.estimated_errors.expect("estimates");
    assert!(e.tip_force <= 1e-4 && e.position == out.estimated_error.expect("position"));
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    for (bad, why) in [
        (
            r#""tolerance": 1e-4, "tolerance_on": "tension","#,
            "must be one of",
        ),
        (
            r#""segments": 50, "tolerance_on": "force","#,
            "goes with `tolerance`",
        ),
    ] {
        let error = run(&case(bad)).expect_err(bad).to_string();
        assert!(
            error.contains("tolerance_on") && error.contains(why),
            "{bad}: {error}"
        );
    }
}
