//! The tip stiffness from the Newton step's factorisation, for clamp, pin and guide tips on
//! spatial and planar chains under their weight: against the same Schur complement from the
//! dense Newton matrix (the oracle, O(N³)), and against central differences of re-solved
//! equilibria, δF/δξ (the wrench on the rod per twist of the target).

mod common;

use common::paper_rod;
use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, LinearSolver, Problem, Solution, SolveParams, State, TipCondition};

/// A tip condition at a given target pose.
type TipOf = fn(&Isometry3<f64>) -> TipCondition;

fn clamp(g: &Isometry3<f64>) -> TipCondition {
    TipCondition::Pose(*g)
}

fn pin(g: &Isometry3<f64>) -> TipCondition {
    TipCondition::Pin(g.translation.vector)
}

fn guide(g: &Isometry3<f64>) -> TipCondition {
    TipCondition::Guide {
        world_from_guide: *g,
        total_length: 0.115,
    }
}

/// Name, model, tip, target, and the twist axes the chain can follow (W = B here).
type Case = (
    &'static str,
    ElementModel,
    TipOf,
    Isometry3<f64>,
    &'static [usize],
);

const SPATIAL: &[usize] = &[0, 1, 2, 3, 4, 5];
const PLANAR: &[usize] = &[1, 3, 5];

fn cases() -> Vec<Case> {
    let spatial_pose = Isometry3::from_parts(
        Translation3::new(0.02, 0.005, 0.085),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.1, 0.3, 0.05)),
    );
    let planar_pose = Isometry3::from_parts(
        Translation3::new(0.03, 0.0, 0.08),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.6, 0.0)),
    );
    let guide_pose = Isometry3::from_parts(
        Translation3::new(0.03, 0.0, 0.075),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.2, 0.0)),
    );
    vec![
        (
            "spatial clamp",
            ElementModel::ThinExtensible,
            clamp,
            spatial_pose,
            SPATIAL,
        ),
        (
            "spatial pin",
            ElementModel::Thin,
            pin,
            spatial_pose,
            SPATIAL,
        ),
        (
            "spatial guide",
            ElementModel::Thin,
            guide,
            guide_pose,
            SPATIAL,
        ),
        (
            "planar clamp",
            ElementModel::PlanarExtensible,
            clamp,
            planar_pose,
            PLANAR,
        ),
        ("planar pin", ElementModel::Planar, pin, planar_pose, PLANAR),
        (
            "planar guide",
            ElementModel::Planar,
            guide,
            guide_pose,
            PLANAR,
        ),
    ]
}

fn params(solver: LinearSolver) -> SolveParams {
    SolveParams {
        tip_stiffness: true,
        tolerance: 1e-13,
        linear_solver: solver,
        ..SolveParams::default()
    }
}

/// The rod (glass fibre, 0.1 m, under its weight along −x: the rank-3 sweep of dead loads).
fn problem(model: ElementModel, tip: TipOf, target: &Isometry3<f64>) -> Problem {
    let mut p = Problem::new(paper_rod(0.1, 1900.0), model, 30, tip(target));
    p.gravity = Vector3::new(-9.81, 0.0, 0.0);
    p
}

fn solved(name: &str, p: &Problem, solver: LinearSolver, warm: Option<&State>) -> Solution {
    solve(p, &params(solver), warm).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn stiffness(name: &str, s: &Solution) -> Matrix6<f64> {
    s.tip_stiffness
        .unwrap_or_else(|| panic!("{name}: no stiffness"))
}

/// The O(N) stiffness equals the one from the dense Newton matrix to rounding.
#[test]
fn tip_stiffness_from_the_factor_matches_the_dense_oracle() {
    for (name, model, tip, target, _) in cases() {
        let p = problem(model, tip, &target);
        let fast = solved(name, &p, LinearSolver::Structured, None);
        let dense = solved(name, &p, LinearSolver::Dense, Some(&fast.state));
        let (k, kd) = (stiffness(name, &fast), stiffness(name, &dense));
        let err = (k - kd).amax() / kd.amax();
        assert!(
            err < 1e-7,
            "{name}: O(N) vs dense stiffness differ by {err:e}"
        );
    }
}

/// Each column K e_i against (F(ξ + h e_i) − F(ξ − h e_i)) / 2h, the target moved by a
/// twist of 1e-6 rad or m about the tip point (truncation ~1e-12·|K''|; the solver's
/// tolerance 1e-13 relative on the wrench gives ~1e-7 of |K|: tested at 1e-4). A planar
/// chain's target is moved in its plane only.
#[test]
fn tip_stiffness_is_the_derivative_of_the_tip_wrench() {
    let wrench = |s: &Solution| {
        let (m, f) = (s.tip_wrench.moment, s.tip_wrench.force);
        Vector6::new(m.x, m.y, m.z, f.x, f.y, f.z)
    };
    for (name, model, tip, target, axes) in cases() {
        let s0 = solved(
            name,
            &problem(model, tip, &target),
            LinearSolver::Structured,
            None,
        );
        let k = stiffness(name, &s0);
        let h = 1e-6;
        for &axis in axes {
            let moved = |sign: f64| {
                let mut d = Vector6::zeros();
                d[axis] = sign * h;
                let rot = UnitQuaternion::from_scaled_axis(Vector3::new(d[0], d[1], d[2]));
                let p = target.translation.vector + Vector3::new(d[3], d[4], d[5]);
                Isometry3::from_parts(Translation3::from(p), rot * target.rotation)
            };
            let at = |sign: f64| {
                let p = problem(model, tip, &moved(sign));
                wrench(&solved(name, &p, LinearSolver::Structured, Some(&s0.state)))
            };
            let fd = (at(1.0) - at(-1.0)) / (2.0 * h);
            let col: Vector6<f64> = k.column(axis).into_owned();
            let err = (fd - col).amax() / k.amax();
            assert!(
                err < 1e-4,
                "{name}, axis {axis}: stiffness column {:?} vs central difference {:?} ({err:e})",
                col.as_slice(),
                fd.as_slice()
            );
        }
    }
}
