//! Held tips on every model: inextensible rods solved (the classical clamped and pinned
//! elastica), only a target that leaves the axial force indeterminate refused, and targets
//! beyond reach unreachable whatever the model.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveError, SolveParams, Stability, TipCondition};

use super::common::{paper_rod, MODELS};
use super::reference::elastica::cantilever_tip_force;

/// The tip of the α = 3 cantilever elastica (a dead perpendicular force P = 3EI/L²) clamped
/// at its pose, and pinned at its point: every model, inextensible ones included, returns
/// the force P along +x and no moment, to the discretisation error, which falls as 1/n²
/// (measured: 34/n² of P for the clamp; n = 60 → 120 four times smaller, within 15 %).
/// Stable in 3-D, and at most 12 iterations from cold.
#[test]
fn held_tips_of_inextensible_rods_return_the_elastica_load() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let p = 3.0 * ei;
    let exact = cantilever_tip_force(1.0, ei, p, 0.0).expect("elastica");
    let pose = Isometry3::from_parts(
        Translation3::from(exact.position),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, exact.angle, 0.0)),
    );
    for model in MODELS {
        for tip in [TipCondition::Pose(pose), TipCondition::Pin(exact.position)] {
            let kind = if matches!(tip, TipCondition::Pin(_)) {
                "pin"
            } else {
                "clamp"
            };
            let mut errors = Vec::new();
            for n in [60, 120] {
                let s = solve(
                    &Problem::new(rod, model, n, tip),
                    &SolveParams::default(),
                    None,
                )
                .unwrap_or_else(|e| panic!("{model} {kind}: {e}"));
                let f = s.tip_wrench.force;
                let moment = s.tip_wrench.moment.norm() / p;
                errors.push((f - Vector3::new(p, 0.0, 0.0)).norm() / p);
                assert!(moment < 1e-3, "{model} {kind}: tip moment {moment:e}·P·L");
                assert!(
                    matches!(s.report.stability, Stability::Stable { .. }),
                    "{model} {kind}: {:?}",
                    s.report.stability
                );
                assert!(
                    s.report.iterations <= 12,
                    "{model} {kind}: {} iterations",
                    s.report.iterations
                );
            }
            let ratio = errors[0] / errors[1];
            assert!(
                errors[1] < 3e-3 && (3.5..4.6).contains(&ratio),
                "{model} {kind}: force errors {errors:?} (n = 60, 120), ratio {ratio}"
            );
        }
    }
}

/// A held tip at the straight rod's own tip: an inextensible rod can only be straight there
/// and its axial force is indeterminate, so the problem is refused naming the target and
/// saying so; an extensible model solves it (the straight rod, no force).
#[test]
fn a_straight_target_for_an_inextensible_rod_is_refused_for_its_indeterminate_axial_force() {
    let rod = paper_rod(1.0, 0.0);
    let straight = Vector3::new(0.0, 0.0, 1.0);
    for model in MODELS {
        for tip in [
            TipCondition::Pose(Isometry3::translation(0.0, 0.0, 1.0)),
            TipCondition::Pin(straight),
        ] {
            let result = solve(
                &Problem::new(rod, model, 20, tip),
                &SolveParams::default(),
                None,
            );
            match (model.is_extensible(), result) {
                (false, Err(SolveError::Invalid { field, message })) => {
                    assert!(field.starts_with("tip."), "{model}: field {field}");
                    assert!(
                        message.contains("axial force") && message.contains("extensible"),
                        "{model}: {message}"
                    );
                }
                (true, Ok(s)) => assert!(s.tip_wrench.force.norm() < 1e-9, "{model}"),
                (_, other) => panic!("{model}: {other:?}"),
            }
        }
    }
}

/// A pin and a clamp 1.5·L from the base are unreachable (exit 3) for every model, with
/// the distance and the reach in the error.
#[test]
fn targets_beyond_reach_are_unreachable_for_every_model() {
    let rod = paper_rod(1.0, 0.0);
    let far = Vector3::new(0.9, 0.0, 1.2);
    for model in MODELS {
        for tip in [
            TipCondition::Pin(far),
            TipCondition::Pose(Isometry3::translation(far.x, far.y, far.z)),
        ] {
            match solve(
                &Problem::new(rod, model, 20, tip),
                &SolveParams::default(),
                None,
            ) {
                Err(e @ SolveError::Unreachable { distance, reach }) => {
                    assert!(
                        (distance - 1.5).abs() < 1e-12 && reach <= 1.01,
                        "{model}: {e}"
                    );
                    assert_eq!(e.status(), "unreachable");
                }
                other => panic!("{model}: expected unreachable, got {other:?}"),
            }
        }
    }
}

/// A stretched S-bend: parallel clamps 0.3 m apart along the axis and 24.6 mm aside, so the
/// 0.3 m glass-fibre rod must stretch (~600 N of tension). Solved cold with the stability
/// assessment off (as the engine solves) as with it on: the cold path's fall-back after a
/// failed Newton iteration once judged its restarts by the caller's switch and so accepted
/// none with it off. Checked against the tensioned beam between guided ends,
/// F = T·d·k / (kL − 2 tanh(kL/2)), k² = T/EI (T the rod's own axial force; small slopes, so
/// to 2 %). Such a stretched S-bend once took 256 iterations from cold, and all 400 without
/// the rod's weight; `solve::stretch` now takes 24 and 28 (`stretched.rs`).
#[test]
fn a_stretched_s_bend_solves_with_the_stability_assessment_off_too() {
    // the pose a rapier scene reached (tests/data/limits/carriages.urdf), its weight along it
    let rod = paper_rod(0.3, 1900.0);
    let d = 0.024_604_427;
    let tip = TipCondition::Pose(Isometry3::from_parts(
        Translation3::new(d, 0.0, 0.3),
        UnitQuaternion::identity(),
    ));
    let mut problem = Problem::new(rod, ElementModel::ThinExtensible, 50, tip);
    problem.gravity = Vector3::new(0.0, 0.0, -9.81);
    let ei = rod.bending_stiffness_y();
    for assess_stability in [true, false] {
        let params = SolveParams {
            assess_stability,
            ..SolveParams::default()
        };
        let s = solve(&problem, &params, None)
            .unwrap_or_else(|e| panic!("assessment {assess_stability}: {e}"));
        let (lateral, tension) = (-s.tip_wrench.force.x, s.tip_wrench.force.z);
        assert!(tension > 100.0, "stretched: tension {tension} N");
        let k = (tension / ei).sqrt();
        let kl = k * rod.length;
        let expected = tension * d * k / (kl - 2.0 * (0.5 * kl).tanh());
        assert!(
            (lateral.abs() - expected).abs() < 2e-2 * expected,
            "assessment {assess_stability}: lateral force {lateral} N, the tensioned beam's {expected} N"
        );
    }
}
