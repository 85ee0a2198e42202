//! Richardson extrapolation on (n, 2n) is fourth order — the tip pose combined on SE(3), the
//! guide's effective length and end wrench, the shape at every point — against the exact
//! elastica, helix, fixed–guided rod and circle; and the fine solve, warm-started from the
//! coarse one carried over, takes a few Newton iterations.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve_richardson, Problem, SolveParams, TipCondition};

use crate::common::{dead, loglog_slope, paper_rod};
use crate::reference;

/// Coarse n of the pairs (n, 2n).
const PAIRS: [usize; 4] = [8, 16, 32, 64];

fn pair(problem: &Problem, n: usize) -> (usize, rodchain::solve::Extrapolated) {
    let (_, fine, e) = solve_richardson(
        &Problem {
            segments: n,
            ..*problem
        },
        &SolveParams::default(),
        None,
    )
    .unwrap_or_else(|error| panic!("n = {n}: {error}"));
    (fine.report.iterations, e)
}

#[test]
fn extrapolated_tip_of_the_alpha_10_cantilever_is_fourth_order() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let exact =
        reference::elastica::cantilever_tip_force(1.0, ei, 10.0 * ei, 0.0).expect("elastica");
    let problem = Problem::new(
        rod,
        ElementModel::Planar,
        1,
        dead(Vector3::new(10.0 * ei, 0.0, 0.0), Vector3::zeros()),
    );
    let points: Vec<(usize, f64)> = PAIRS
        .iter()
        .map(|&n| {
            (
                n,
                (pair(&problem, n).1.tip.translation.vector - exact.position).norm(),
            )
        })
        .collect();
    let slope = loglog_slope(&points);
    // A fourth-order result: slope −4; measured −4.006, e(32, 64) = 1.20e-7·L. The plain
    // chain at n = 64 is 6.3e-5·L off (tests/accuracy.rs), so 2e-7 can only be met at O(h⁴).
    assert!((slope + 4.0).abs() < 0.2, "slope {slope} from {points:?}");
    assert!(
        points[2].1 < 2e-7,
        "R(32, 64): tip error {:e}·L",
        points[2].1
    );
}

#[test]
fn extrapolated_tip_pose_of_the_helix_is_fourth_order_in_position_and_rotation() {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let m = reference::helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let exact = reference::helix::pure_couple(1.0, ei, gj, m).expect("helix");
    let problem = Problem::new(rod, ElementModel::Thin, 1, dead(Vector3::zeros(), m));
    let mut position = Vec::new();
    let mut rotation = Vec::new();
    for n in [16, 32, 64, 128] {
        let (_, e) = pair(&problem, n);
        position.push((n, (e.tip.translation.vector - exact.position).norm()));
        let exact_rotation = UnitQuaternion::from_rotation_matrix(&exact.rotation);
        rotation.push((n, (exact_rotation.inverse() * e.tip.rotation).angle()));
    }
    // Measured slopes −4.00 (position, 7.8e-6·L at (16, 32)) and −4.02 (rotation, 1.7e-5 rad).
    for (what, points) in [("position", &position), ("rotation", &rotation)] {
        let slope = loglog_slope(points);
        assert!(
            (slope + 4.0).abs() < 0.3,
            "helix {what}: slope {slope} from {points:?}"
        );
    }
}

#[test]
fn extrapolated_effective_length_and_guide_wrench_are_fourth_order() {
    let rod = paper_rod(0.1, 0.0);
    let ei = rod.bending_stiffness_y();
    let exact = reference::guided::fixed_guided_through(ei, 0.03, 0.075).expect("fixed-guided");
    let guide = TipCondition::Guide {
        world_from_guide: Isometry3::from_parts(
            Translation3::new(0.03, 0.0, 0.075),
            UnitQuaternion::identity(),
        ),
        total_length: 0.115,
    };
    let problem = Problem::new(rod, ElementModel::Planar, 1, guide);
    let mut length = Vec::new();
    let mut force = Vec::new();
    let mut its = Vec::new();
    for n in PAIRS {
        let (it, e) = pair(&problem, n);
        its.push(it);
        length.push((
            n,
            (e.length - exact.effective_length).abs() / exact.effective_length,
        ));
        force.push((
            n,
            (e.tip_wrench.force.x - exact.lateral_force).abs() / exact.lateral_force.abs(),
        ));
    }
    // Measured slopes −4.01 (length) and −4.02 (force); the fine solves took 2–3 iterations.
    for (what, points) in [("effective length", &length), ("lateral force", &force)] {
        let slope = loglog_slope(points);
        assert!(
            (slope + 4.0).abs() < 0.2,
            "guide {what}: slope {slope} from {points:?}"
        );
    }
    assert!(
        its.iter().all(|&i| i <= 3),
        "fine solves from the coarse state: {its:?} iterations"
    );
}

#[test]
fn extrapolated_shape_of_the_half_circle_is_fourth_order_at_every_point() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let moment = PI * ei;
    let problem = Problem::new(
        rod,
        ElementModel::Planar,
        1,
        dead(Vector3::zeros(), Vector3::new(0.0, moment, 0.0)),
    );
    let mut points = Vec::new();
    for n in PAIRS {
        let (_, e) = pair(&problem, n);
        let worst = e
            .shape
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, p)| {
                let s = k as f64 / (2 * n) as f64;
                let exact = reference::elastica::pure_moment_circle(s, ei, moment)
                    .expect("circle")
                    .position;
                (p.coords - exact).norm()
            })
            .fold(0.0, f64::max);
        points.push((n, worst));
    }
    // The odd points carry interpolated corrections: fourth order all the same (measured −4.00).
    let slope = loglog_slope(&points);
    assert!(
        (slope + 4.0).abs() < 0.2,
        "circle shape: slope {slope} from {points:?}"
    );
}

#[test]
fn fine_solve_from_the_coarse_state_takes_at_most_3_iterations_for_a_load_and_a_pose() {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let m = reference::helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let exact = reference::helix::pure_couple(1.0, ei, gj, m).expect("helix");
    let pose = Isometry3::from_parts(
        Translation3::from(exact.position),
        UnitQuaternion::from_rotation_matrix(&exact.rotation),
    );
    for (model, tip) in [
        (ElementModel::Thin, dead(Vector3::zeros(), m)),
        (ElementModel::ThinExtensible, TipCondition::Pose(pose)),
    ] {
        let problem = Problem::new(rod, model, 1, tip);
        for n in [10, 40] {
            let (iterations, _) = pair(&problem, n);
            assert!(
                iterations <= 3,
                "{model} n = {n} → {}: {iterations} iterations",
                2 * n
            );
        }
    }
}
