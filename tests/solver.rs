//! Solver behaviour: statics against Kirchhoff shooting with gravity, the dense oracle path,
//! warm starts, unreachable targets, failures that leave no NaN, and buckling.

use rodchain_reference as reference;

mod common;

use std::f64::consts::PI;

use common::{dead, paper_rod, planar_angle, solved};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve, LinearSolver, Problem, SolveError, SolveParams, Stability, TipCondition,
};

/// A spatial cantilever under its weight (gravity along −x, q = ρAg ≈ 0.06 N/m, qL³/EI ≈ 1.3)
/// and a 3D tip load, against the multiple-shooting Kirchhoff solution with the same
/// distributed load: tip and base reaction agree to the discretisation error (c/n²).
#[test]
fn weight_and_tip_load_match_kirchhoff_shooting_in_tip_and_base_reaction() {
    let rod = paper_rod(1.0, 1900.0);
    let ei = rod.bending_stiffness_y();
    let g = Vector3::new(-9.81, 0.0, 0.0);
    let f = Vector3::new(0.5, 1.0, -0.2) * ei;
    let m = Vector3::new(0.1, 0.0, 0.3) * ei;
    let mut problem = Problem::new(rod, ElementModel::Thin, 100, dead(f, m));
    problem.gravity = g;
    let s = solve(&problem, &SolveParams::default(), None).expect("solves");
    let krod =
        reference::kirchhoff::Rod::isotropic(1.0, ei, rod.torsional_stiffness()).expect("rod");
    let exact = reference::kirchhoff::solve_load(&krod, &f, &m, &(g * rod.mass_per_length()))
        .expect("shooting");
    let tip_err = (s.tip.translation.vector - exact.tip_position).norm();
    assert!(tip_err < 2e-4, "tip error {tip_err:e}·L");
    let scale_f = f.norm() + rod.mass_per_length() * 9.81;
    let base_f = (s.base_wrench.force - exact.base_force).norm() / scale_f;
    let base_m = (s.base_wrench.moment - exact.base_moment).norm() / (scale_f * rod.length);
    // the base force is exact (statics: it is −(f + total weight)); the moment carries the
    // centreline's discretisation error times the forces
    assert!(base_f < 1e-12, "base force error {base_f:e}");
    assert!(base_m < 5e-4, "base moment error {base_m:e}");
    // statics of the output: base + tip moved to the base + weight = 0
    let p = s.tip.translation.vector;
    let total_f = s.base_wrench.force + s.tip_wrench.force + s.weight.force;
    let total_m =
        s.base_wrench.moment + s.tip_wrench.moment + p.cross(&s.tip_wrench.force) + s.weight.moment;
    assert!(
        total_f.norm() < 1e-9 * scale_f && total_m.norm() < 1e-9 * scale_f,
        "unbalanced {total_f:?} {total_m:?}"
    );
}

#[test]
fn dense_oracle_path_gives_the_same_equilibrium() {
    let rod = paper_rod(1.0, 1900.0);
    let ei = rod.bending_stiffness_y();
    let tip = dead(
        Vector3::new(2.0, 1.0, 0.0) * ei,
        Vector3::new(0.0, 0.0, 0.5) * ei,
    );
    let mut problem = Problem::new(rod, ElementModel::Full, 12, tip);
    problem.gravity = Vector3::new(0.0, -9.81, 0.0);
    let fast = solve(&problem, &SolveParams::default(), None).expect("structured");
    let params = SolveParams {
        linear_solver: LinearSolver::Dense,
        ..SolveParams::default()
    };
    let dense = solve(&problem, &params, None).expect("dense");
    let dq = (&fast.state.q - &dense.state.q).amax() / fast.state.q.amax();
    assert!(dq < 1e-9, "joint coordinates differ by {dq:e} (relative)");
}

#[test]
fn warm_start_after_a_small_boundary_move_converges_in_at_most_3_iterations() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let params = SolveParams::default();
    // load
    let problem = Problem::new(
        rod,
        ElementModel::Thin,
        50,
        dead(Vector3::new(10.0 * ei, 0.0, 0.0), Vector3::zeros()),
    );
    let s = solve(&problem, &params, None).expect("load");
    let moved = Problem {
        tip: dead(Vector3::new(10.1 * ei, 0.2 * ei, 0.0), Vector3::zeros()),
        ..problem
    };
    let w = solve(&moved, &params, Some(&s.state)).expect("warm load");
    assert!(
        w.report.iterations <= 3,
        "load: {} iterations",
        w.report.iterations
    );
    // pose: move the clamp by 1 mm and turn it by 1 mrad
    let pose_problem = Problem::new(
        rod,
        ElementModel::ThinExtensible,
        50,
        TipCondition::Pose(s.tip),
    );
    let p = solve(&pose_problem, &params, None).expect("pose");
    let nudge = Isometry3::from_parts(
        Translation3::new(1e-3, -1e-3, 5e-4),
        UnitQuaternion::from_scaled_axis(Vector3::new(1e-3, 0.0, 5e-4)),
    );
    let moved = Problem {
        tip: TipCondition::Pose(nudge * s.tip),
        ..pose_problem
    };
    let w = solve(&moved, &params, Some(&p.state)).expect("warm pose");
    assert!(
        w.report.iterations <= 3,
        "pose: {} iterations",
        w.report.iterations
    );
    // guide: move the guide by 0.1 mm
    let short = paper_rod(0.1, 0.0);
    let guide = |x: f64| TipCondition::Guide {
        world_from_guide: Isometry3::from_parts(
            Translation3::new(x, 0.0, 0.075),
            UnitQuaternion::identity(),
        ),
        total_length: 0.115,
    };
    let g = solve(
        &Problem::new(short, ElementModel::Planar, 50, guide(0.03)),
        &params,
        None,
    )
    .expect("guide");
    let w = solve(
        &Problem::new(short, ElementModel::Planar, 50, guide(0.0301)),
        &params,
        Some(&g.state),
    )
    .expect("warm guide");
    assert!(
        w.report.iterations <= 3,
        "guide: {} iterations",
        w.report.iterations
    );
}

#[test]
fn pin_beyond_the_rods_reach_is_unreachable_with_the_distance() {
    let rod = paper_rod(1.0, 0.0);
    let problem = Problem::new(
        rod,
        ElementModel::ThinExtensible,
        20,
        TipCondition::Pin(Vector3::new(0.9, 0.0, 1.2)),
    );
    match solve(&problem, &SolveParams::default(), None) {
        Err(SolveError::Unreachable { distance, reach }) => {
            assert!(
                (distance - 1.5).abs() < 1e-12 && reach < 1.02,
                "distance {distance}, reach {reach}"
            );
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn a_solve_that_cannot_converge_reports_diverged_with_a_finite_residual() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let problem = Problem::new(
        rod,
        ElementModel::Thin,
        30,
        dead(Vector3::new(40.0 * ei, 0.0, 0.0), Vector3::zeros()),
    );
    let params = SolveParams {
        max_iterations: 2,
        min_continuation_step: 0.3,
        ..SolveParams::default()
    };
    match solve(&problem, &params, None) {
        Err(SolveError::Diverged {
            residual,
            iterations,
            load_fraction,
            ..
        }) => {
            assert!(
                residual.is_finite() && iterations > 0 && load_fraction < 1.0,
                "{residual} {iterations} {load_fraction}"
            );
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
}

/// No error value carries a NaN or an infinity: loads so large that the evaluation
/// overflows (1e300·EI), non-finite targets and loads, and a budget too small to converge,
/// on free, clamped and guided tips. Every error's numbers (and an unstable one's solution)
/// are finite.
#[test]
fn no_error_carries_a_nan_or_an_infinity() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let tight = SolveParams {
        max_iterations: 2,
        min_continuation_step: 0.3,
        ..SolveParams::default()
    };
    let huge = dead(Vector3::new(1e300 * ei, 0.0, 1e300 * ei), Vector3::zeros());
    let nan = dead(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros());
    let far = Isometry3::translation(f64::INFINITY, 0.0, 0.5);
    let cases: Vec<(&str, TipCondition, SolveParams)> = vec![
        ("overflowing load", huge, SolveParams::default()),
        ("NaN load", nan, SolveParams::default()),
        (
            "infinite clamp target",
            TipCondition::Pose(far),
            SolveParams::default(),
        ),
        (
            "infinite guide",
            TipCondition::Guide {
                world_from_guide: far,
                total_length: 1.2,
            },
            SolveParams::default(),
        ),
        (
            "tight budget",
            dead(Vector3::new(40.0 * ei, 0.0, 0.0), Vector3::zeros()),
            tight,
        ),
    ];
    for (name, tip, params) in cases {
        let problem = Problem::new(rod, ElementModel::Thin, 30, tip);
        match solve(&problem, &params, None) {
            Ok(s) => assert!(s.is_finite(), "{name}: a solution that is not finite"),
            Err(e) => assert!(e.is_finite(), "{name}: {e:?}"),
        }
    }
}

/// A column under an axial dead load 1.3× the Euler load π²EI/4L²: the straight rod is a
/// saddle of the energy; descent leaves it along its negative curvature onto the buckled
/// equilibrium (neutral: stable but for its turn about the load axis), whose tip angle θ₀ solves √α = K(sin(θ₀/2)) (the elastica of a
/// buckled cantilever column).
#[test]
fn compressed_column_above_euler_load_buckles_to_the_stable_elastica() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let alpha = 1.3 * PI * PI / 4.0;
    let s = solved(
        rod,
        ElementModel::Planar,
        80,
        dead(Vector3::new(0.0, 0.0, -alpha * ei), Vector3::zeros()),
    );
    // neutral, not stable: judged in 3-D, the round column's buckled shape turned about
    // its load axis is an equilibrium of the same energy
    assert!(
        matches!(s.report.stability, Stability::Neutral { .. }),
        "{:?}",
        s.report.stability
    );
    let theta = planar_angle(&s.tip).abs();
    let k_of = |t: f64| {
        let k = (0.5 * t).sin();
        reference::elliptic::complete_agm((1.0 - k * k).sqrt()).0
    };
    let exact = reference::brent(|t| k_of(t) - alpha.sqrt(), 1e-6, PI - 1e-6, 1e-14, "column")
        .expect("root");
    assert!(
        (theta - exact).abs() < 2e-3,
        "buckled tip angle {theta} vs elastica {exact}"
    );
}

/// A `Solver` stepped along a moving target, as an engine drives it (each step warm from the
/// last equilibrium, one Newton iteration or a few), gives at every step the equilibrium and
/// tip stiffness of a cold solve of that step's problem by the dense oracle
/// (`LinearSolver::Dense`: the dense Newton matrix, S from six dense solves): clamp and pin
/// on a spatial thin-extensible rod (blocks of three and of one coordinate) and a guide on a
/// planar rod (all blocks of one), all under their weight (the dead-force rank of the sweep).
/// Every step after the first takes the warm path (`continuation_steps` 1). Tolerance 1e-13
/// on the residual; the states agree to 1e-11 of their largest coordinate and the
/// stiffnesses to 1e-9 of their largest entry (measured: ≤ 1.5e-13 and ≤ 1.1e-12, the pin's).
#[test]
fn warm_solver_steps_match_cold_dense_solves_for_clamp_pin_and_guide() {
    let rod = paper_rod(0.1, 2500.0);
    let params = SolveParams {
        tip_stiffness: true,
        tolerance: 1e-13,
        ..SolveParams::default()
    };
    let dense = SolveParams {
        linear_solver: LinearSolver::Dense,
        ..params
    };
    let clamp_at = |t: f64| {
        Isometry3::from_parts(
            Translation3::new(0.02 + 1e-3 * t, 0.005, 0.085 - 5e-4 * t),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.3 + 0.01 * t, 0.05)),
        )
    };
    type Case = (&'static str, ElementModel, Box<dyn Fn(f64) -> TipCondition>);
    let cases: Vec<Case> = vec![
        (
            "clamp",
            ElementModel::ThinExtensible,
            Box::new(move |t| TipCondition::Pose(clamp_at(t))),
        ),
        (
            "pin",
            ElementModel::ThinExtensible,
            Box::new(move |t| TipCondition::Pin(clamp_at(t).translation.vector)),
        ),
        (
            "guide",
            ElementModel::Planar,
            Box::new(|t| TipCondition::Guide {
                world_from_guide: Isometry3::from_parts(
                    Translation3::new(0.03 + 2e-4 * t, 0.0, 0.075 - 1e-4 * t),
                    UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.01 * t, 0.0)),
                ),
                total_length: 0.115,
            }),
        ),
    ];
    for (name, model, tip) in cases {
        let mut problem = Problem::new(rod, model, 30, tip(0.0));
        problem.gravity = Vector3::new(0.0, 0.0, -9.81);
        let mut solver = rodchain::solve::Solver::new();
        for step in 0..6 {
            let t = step as f64;
            let p = Problem {
                tip: tip(t),
                ..problem
            };
            let warm = solver
                .solve(&p, &params)
                .unwrap_or_else(|e| panic!("{name}, step {step}: {e}"))
                .clone();
            let cold = solve(&p, &dense, None).unwrap_or_else(|e| panic!("{name}: {e}"));
            let dq = (&warm.state.q - &cold.state.q).amax() / cold.state.q.amax();
            if step > 0 {
                assert_eq!(warm.report.continuation_steps, 1, "{name}: not warm");
            }
            assert!(dq < 1e-11, "{name}, step {step}: states differ by {dq:e}");
            let kc = cold.tip_stiffness.expect("a cold stiffness");
            let dk = (warm.tip_stiffness.expect("a warm stiffness") - kc).amax() / kc.amax();
            assert!(
                dk < 1e-9,
                "{name}, step {step}: stiffnesses differ by {dk:e}"
            );
        }
    }
}
