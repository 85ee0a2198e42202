//! Marginal is marginal (issue 22): an equilibrium whose smallest eigenvalue is zero within
//! the Hessian's rounding is `neutral`, not `stable`; a nearby one that is stable, or
//! unstable, by more than rounding keeps its verdict.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::case::{parse, solve_case, validate, CaseOutput};
use rodchain::rod::{ElementModel, Rod, Section};
use rodchain::solve::{solve, Problem, Solution, SolveError, SolveParams, Stability, TipCondition};

use super::common::{dead, paper_rod};

/// The solver's rounding threshold 16·D·ε·h for these columns: D = 3 coordinates per
/// element (the thin model, and a planar chain's spatial twin) and h = 2EI/δ = 2EI·n/L,
/// the largest diagonal entry of the Hessian in body coordinates (each body's rotation is
/// held by the two joints beside it).
fn rounding(rod: &Rod, n: usize) -> f64 {
    16.0 * 3.0 * f64::EPSILON * 2.0 * rod.bending_stiffness_y() * n as f64 / rod.length
}

/// The column's tip angle θ₀ from the vertical, √α = K(sin(θ₀/2)) (the buckled cantilever
/// elastica under an axial dead load, α = PL²/EI).
fn elastica_tip_angle(alpha: f64) -> f64 {
    let k_of = |t: f64| {
        let k = (0.5 * t).sin();
        super::reference::elliptic::complete_agm((1.0 - k * k).sqrt()).0
    };
    super::reference::brent(|t| k_of(t) - alpha.sqrt(), 1e-6, PI - 1e-6, 1e-14, "θ₀").expect("root")
}

fn column(rod: Rod, model: ElementModel, n: usize, alpha: f64, lean: f64, turn: f64) -> Solution {
    let p = alpha * rod.bending_stiffness_y() / (rod.length * rod.length);
    let mut problem = Problem::new(
        rod,
        model,
        n,
        dead(Vector3::new(lean * p, 0.0, -p), Vector3::zeros()),
    );
    problem.world_from_base = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, turn)),
    );
    solve(&problem, &SolveParams::default(), None).unwrap_or_else(|e| panic!("{model} n={n}: {e}"))
}

/// The perfect round column at 2·P_cr (P_cr = π²EI/4L²): its buckled shape turned about
/// the load axis is an equilibrium of the same energy (the section is round and the load
/// axial), so the energy has a neutral direction and the verdict is `neutral`, with a
/// smallest eigenvalue within rounding of zero — for the planar model judged in 3-D and for
/// the thin model, at n = 60 and 200, with the base itself turned about the axis by 0 and
/// 1 rad. The shape is the elastica's (tip angle within the 1/n² discretisation error,
/// measured 3e-4 rad at n = 60).
#[test]
fn the_round_column_buckled_and_turned_about_its_axis_is_neutral() {
    let rod = paper_rod(1.0, 0.0);
    let alpha = 2.0 * PI * PI / 4.0;
    let exact = elastica_tip_angle(alpha);
    for model in [ElementModel::Planar, ElementModel::Thin] {
        for n in [60, 200] {
            for turn in [0.0, 1.0] {
                let s = column(rod, model, n, alpha, 0.0, turn);
                let what = format!("{model}, n = {n}, base turned {turn} rad");
                let Stability::Neutral { min_eigenvalue } = s.report.stability else {
                    panic!("{what}: {:?}", s.report.stability)
                };
                assert!(
                    min_eigenvalue.abs() <= rounding(&rod, n),
                    "{what}: λ_min {min_eigenvalue:e}"
                );
                let angle = (s.tip.rotation * Vector3::z()).z.acos();
                assert!(
                    (angle - exact).abs() < 2e-3,
                    "{what}: tip angle {angle} vs the elastica's {exact}"
                );
            }
        }
    }
}

/// Breaking the symmetry by more than rounding keeps the verdict `stable`: the same column
/// leaning by 1e-6 and 1e-9 of its load (the turn now costs the lean's work, so the
/// smallest eigenvalue is proportional to the lean: ×1e-3 within 1 %, and 1e-9 gives
/// ~1.5e-12 at n = 60, 27 times the rounding threshold), and a column of a flat section
/// (I_xx = 2·I_yy, buckling about y: turning it about the axis bends it about its stiff
/// axis).
#[test]
fn a_column_whose_symmetry_is_broken_stays_stable() {
    let rod = paper_rod(1.0, 0.0);
    let alpha = 2.0 * PI * PI / 4.0;
    let n = 60;
    let eigen = |lean: f64| {
        let s = column(rod, ElementModel::Thin, n, alpha, lean, 0.0);
        match s.report.stability {
            Stability::Stable { min_eigenvalue } => min_eigenvalue,
            other => panic!("lean {lean:e}: {other:?}"),
        }
    };
    let (big, small) = (eigen(1e-6), eigen(1e-9));
    assert!(
        small > 20.0 * rounding(&rod, n),
        "lean 1e-9: λ_min {small:e}"
    );
    assert!(
        (small / big / 1e-3 - 1.0).abs() < 1e-2,
        "λ_min {small:e} (1e-9) against {big:e} (1e-6)"
    );
    let (area, iyy) = (PI * 1e-6, PI * 1e-12 / 4.0);
    let flat = Rod {
        section: Section::general(area, 2.0 * iyy, iyy, 2.0 * iyy),
        ..rod
    };
    let s = column(flat, ElementModel::Thin, n, alpha, 0.0, 0.0);
    assert!(
        matches!(s.report.stability, Stability::Stable { min_eigenvalue } if min_eigenvalue > 1e3 * rounding(&flat, n)),
        "flat column: {:?}",
        s.report.stability
    );
}

/// A clearly unstable equilibrium stays `unstable`: the clamped arc of 1.1 turns
/// (planar-extensible, judged in 3-D, beyond the critical turn of the second variation,
/// `arcs.rs`), its smallest eigenvalue far below rounding.
#[test]
fn a_clearly_unstable_arc_stays_unstable() {
    let rod = paper_rod(1.0, 0.0);
    let theta = 2.0 * PI * 1.1;
    let rho = 1.0 / theta;
    let tip = TipCondition::TurnedPose {
        position: Vector3::new(rho * (1.0 - theta.cos()), 0.0, rho * theta.sin()),
        rotation_vector: Vector3::new(0.0, theta, 0.0),
    };
    let problem = Problem::new(rod, ElementModel::PlanarExtensible, 60, tip);
    match solve(&problem, &SolveParams::default(), None) {
        Err(SolveError::Unstable { min_eigenvalue, .. }) => assert!(
            min_eigenvalue < -1e6 * rounding(&rod, 60),
            "λ_min {min_eigenvalue:e}"
        ),
        other => panic!("{other:?}"),
    }
}

/// Through the case format: the round column's output says `"verdict": "neutral"`, with
/// `stable` null and the eigenvalue printed, and the status is `converged` (exit 0).
#[test]
fn the_case_output_names_a_neutral_verdict() {
    let rod = paper_rod(1.0, 0.0);
    let p = 2.0 * PI * PI / 4.0 * rod.bending_stiffness_y();
    let text = format!(
        r#"{{ "rod": {{ "length": 1.0, "section": {{ "circle": {{ "radius": 0.001 }} }},
             "youngs_modulus": 56.0e9, "shear_modulus": 21.5e9 }},
           "segments": 60, "model": "thin",
           "tip": {{ "load": {{ "force": [0, 0, {}], "frame": "world" }} }} }}"#,
        -p
    );
    let case = validate(&parse(&text, "column").expect("parses")).expect("valid");
    let out = CaseOutput::of(&solve_case(&case, &SolveParams::default()));
    assert_eq!(out.status, "converged");
    let stability = out.stability.expect("assessed");
    assert_eq!(stability.verdict, "neutral");
    assert_eq!(stability.stable, None);
    assert!(stability.assessed && stability.min_eigenvalue.is_some());
}
