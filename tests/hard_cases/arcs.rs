//! Clamped arcs and whole turns: planar states judged in 3-D against the second variation of
//! the Kirchhoff rod, loops and twists given as rotation vectors.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, Solution, SolveError, SolveParams, Stability, TipCondition};

use super::common::paper_rod;
use rodchain_reference::second_variation::critical_arc_angle;

/// The pose of the end of a circular arc of angle Θ (length 1, in the x–z plane), with its
/// turns: the target a pure moment EIΘ/L about y bends the rod to.
fn arc_tip(theta: f64) -> TipCondition {
    let rho = 1.0 / theta;
    TipCondition::TurnedPose {
        position: Vector3::new(rho * (1.0 - theta.cos()), 0.0, rho * theta.sin()),
        rotation_vector: Vector3::new(0.0, theta, 0.0),
    }
}

/// The largest out-of-plane deflection of a solution's centreline.
fn out_of_plane(s: &Solution) -> f64 {
    s.shape.iter().map(|p| p.y.abs()).fold(0.0, f64::max)
}

/// The clamped circular arc of Θ turns is stable out of its plane below a critical angle and
/// unstable above it; the finite-element second variation of the Kirchhoff rod (N = 120,
/// second order: Θ_c within ~3e-4) puts Θ_c at one full turn for this rod. For arcs 2 % or
/// more either side, every model's verdict agrees: planar models judged in 3-D (an
/// out-of-plane-unstable planar state is returned as unstable, exit 5), the spatial models
/// either unstable or moved off the plane to a stable equilibrium, never stable in the plane.
/// Below Θ_c the moment is the arc's EIΘ/L about y and the force vanishes, to the
/// discretisation error (the chain's arc of n = 60 equal joints misses the continuum arc's
/// end pose by O((Θ/n)²): measured below 1e-3 of M and 5e-3 of M/L at half a turn).
#[test]
fn clamped_arcs_are_judged_in_3d_as_the_second_variation_says() {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let critical = critical_arc_angle(1.0, ei, gj, 120, PI, 3.0 * PI).expect("Θ_c");
    assert!(
        (critical / (2.0 * PI) - 1.0).abs() < 1e-3,
        "Θ_c = {} turns",
        critical / (2.0 * PI)
    );
    for turns in [0.5, 0.75, 0.9, 0.98, 1.02, 1.1, 1.5] {
        let theta = 2.0 * PI * turns;
        let stable = theta < critical;
        for model in [
            ElementModel::Planar,
            ElementModel::PlanarExtensible,
            ElementModel::ThinExtensible,
            ElementModel::Full,
        ] {
            let problem = Problem::new(rod, model, 60, arc_tip(theta));
            let result = solve(&problem, &SolveParams::default(), None);
            let what = format!("{turns} turns, {model}");
            match result {
                Ok(s) if stable => {
                    assert!(
                        matches!(s.report.stability, Stability::Stable { .. }),
                        "{what}"
                    );
                    let moment = s.tip_wrench.moment;
                    let exact = ei * theta;
                    assert!(
                        (moment.y - exact).abs() < 2e-3 * exact
                            && s.tip_wrench.force.norm() < 1e-2 * exact,
                        "{what}: tip wrench {:?} vs the arc's moment {exact}",
                        s.tip_wrench
                    );
                    assert!(out_of_plane(&s) < 1e-9, "{what}: left the plane");
                }
                Ok(s) => {
                    // found another, stable equilibrium: off the plane, or not this arc
                    let arc = (s.tip_wrench.moment.y - ei * theta).abs() < 1e-2 * ei * theta;
                    assert!(
                        out_of_plane(&s) > 1e-3 || !arc,
                        "{what}: the unstable arc returned as stable ({:?})",
                        s.report.stability
                    );
                    assert!(
                        matches!(s.report.stability, Stability::Stable { .. }),
                        "{what}"
                    );
                }
                Err(SolveError::Unstable { solution, .. }) => {
                    assert!(!stable, "{what}: a stable arc called unstable");
                    assert!(matches!(
                        solution.report.stability,
                        Stability::Unstable { .. }
                    ));
                }
                Err(e) => panic!("{what}: {e}"),
            }
        }
    }
}

/// Whole turns: the tip back at the base turned once about y is the one-loop circle, twice
/// the doubly covered circle of half the radius; a pure moment EI·2πk/L with no force holds
/// them (the circle under a pure moment, κ = M/EI). A rotation matrix could not ask for
/// either (both are the identity). Stability is not asserted: one turn is exactly critical
/// (see above) and two are beyond it.
#[test]
fn loops_are_asked_for_by_their_turns() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let params = SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    };
    for loops in [1.0, 2.0] {
        for model in [ElementModel::PlanarExtensible, ElementModel::ThinExtensible] {
            let tip = TipCondition::TurnedPose {
                position: Vector3::zeros(),
                rotation_vector: Vector3::new(0.0, 2.0 * PI * loops, 0.0),
            };
            let s = solve(&Problem::new(rod, model, 80, tip), &params, None)
                .unwrap_or_else(|e| panic!("{loops} loops, {model}: {e}"));
            let exact = ei * 2.0 * PI * loops;
            let m = s.tip_wrench.moment;
            assert!(
                (m.y - exact).abs() < 2e-3 * exact && s.tip_wrench.force.norm() < 1e-3 * exact,
                "{loops} loops, {model}: tip wrench {:?} vs the circle's moment {exact}",
                s.tip_wrench
            );
            // every centreline point on the circle of radius L/(2πk) through the base
            let radius = 1.0 / (2.0 * PI * loops);
            let centre = Vector3::new(radius, 0.0, 0.0);
            let worst = s
                .shape
                .iter()
                .map(|p| ((p.coords - centre).norm() - radius).abs())
                .fold(0.0, f64::max);
            // the element boundaries of a chain of equal joint angles θ = 2πk/n lie on a circle
            // whose radius differs from L/2πk by O(θ²): 5e-3 at n = 80
            assert!(
                worst < 5e-3 * radius,
                "{loops} loops, {model}: off the circle by {worst:e}"
            );
        }
    }
}

/// Twist by whole turns about the rod's axis, the tip held at the straight rod's end. The
/// straight twisted rod carries the torque GJφ/L; clamped at both ends its second variation
/// loses positive definiteness when ML/2EI reaches 4.4934, the first positive root of
/// tan x = x (Greenhill's problem with clamped ends, Zajac 1962; the ends held L apart do not
/// change it: the end-to-end distance changes only at second order, against a zero axial
/// force). One turn (ML/2EI = πGJ/EI = 2.41) stays straight and stable; two turns (4.83) are
/// beyond it, and the rod leaves the straight state for a helix whose amplitude stretching
/// bounds (EA ≫ EI/L²), instead of being returned straight. That coil is `neutral`, not
/// stable: the round rod's coil turned about the clamps' common axis is an equilibrium of
/// the same energy (both clamps are on the axis and turned about it); the straight rod is
/// its own turn, and stable.
#[test]
fn whole_twists_are_straight_below_greenhill_and_coil_above() {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let critical = super::reference::brent(
        |x| x.tan() - x,
        PI + 1e-9,
        1.5 * PI - 1e-9,
        1e-14,
        "tan x = x",
    )
    .expect("root");
    for turns in [1.0, 2.0] {
        let phi = 2.0 * PI * turns;
        let tip = TipCondition::TurnedPose {
            position: Vector3::new(0.0, 0.0, 1.0),
            rotation_vector: Vector3::new(0.0, 0.0, phi),
        };
        let s = solve(
            &Problem::new(rod, ElementModel::ThinExtensible, 60, tip),
            &SolveParams::default(),
            None,
        )
        .unwrap_or_else(|e| panic!("{turns} turns: {e}"));
        let straight = gj * phi / (2.0 * ei) < critical;
        assert!(
            if straight {
                matches!(s.report.stability, Stability::Stable { .. })
            } else {
                matches!(s.report.stability, Stability::Neutral { .. })
            },
            "{turns} turns: {:?}",
            s.report.stability
        );
        let bent = s.shape.iter().map(|p| p.x.hypot(p.y)).fold(0.0, f64::max);
        if straight {
            let torque = s.tip_wrench.moment.z;
            assert!(
                (torque - gj * phi).abs() < 1e-6 * gj * phi,
                "{turns} turns: torque {torque}"
            );
            assert!(bent < 1e-9, "{turns} turns: not straight ({bent:e})");
        } else {
            assert!(
                bent > 1e-5,
                "{turns} turns: the straight rod returned beyond Greenhill ({bent:e})"
            );
        }
    }
}
