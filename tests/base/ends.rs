//! Identities and closed forms of the other base conditions: a pinned base with a clamped
//! tip is the reversed clamp–pin rod, a free base with a clamped tip the reversed
//! cantilever, a pinned rod with a free tip a pendulum hanging along its weight, a guided
//! base the fixed–guided beam on a spring; a rod held nowhere is refused.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::{
    solve, BaseCondition, Problem, Solution, SolveError, SolveParams, Stability, TipCondition,
};

use crate::common::{dead, paper_rod};

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// The largest distance between `a`'s centreline and `b`'s reversed, over L.
fn reversed_distance(a: &Solution, b: &Solution) -> f64 {
    a.shape
        .iter()
        .zip(b.shape.iter().rev())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// The frame a reversed rod starts from at an end frame `g`: the same point, the tangent
/// reversed (turned by π about the end's x axis: d₁ kept, d₂ and d₃ reversed).
fn reversed(g: &Isometry3<f64>) -> Isometry3<f64> {
    g * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
}

fn solved(problem: &Problem) -> Solution {
    solve(problem, &SolveParams::default(), None).unwrap_or_else(|e| panic!("{e}"))
}

/// A heavy rod (wL³/EI ≈ 1.3) pinned at the origin and clamped at a spatial pose is the
/// rod clamped at that pose, reversed, with its far end pinned at the origin: the same
/// centreline (reversed), the pin's force and the clamp's wrench swapped, and the base
/// frame found is the reversed rod's tip frame reversed. The discrete chain is symmetric
/// under reversal, so this holds at every n to the outer iteration's tolerance (the base
/// moment to 1e-8 EI/L, measured: shape 6e-11 L, forces 2e-8 of the weight, frame 2e-9
/// rad), not only in the limit.
#[test]
fn pinned_base_with_a_clamped_tip_is_the_reversed_clamp_pin_rod() {
    let rod = paper_rod(1.0, 1900.0);
    let tip = Isometry3::from_parts(
        Translation3::new(0.3, 0.2, 0.8),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.3, 0.2)),
    );
    for n in [20, 40] {
        let mut pinned = Problem::new(rod, ElementModel::Thin, n, TipCondition::Pose(tip));
        pinned.base = BaseCondition::Pin;
        pinned.gravity = G;
        let a = solved(&pinned);
        let mut backwards = Problem::new(
            rod,
            ElementModel::Thin,
            n,
            TipCondition::Pin(Vector3::zeros()),
        );
        backwards.world_from_base = reversed(&tip);
        backwards.gravity = G;
        let b = solved(&backwards);
        let shape = reversed_distance(&a, &b);
        let force = (a.base_wrench.force - b.tip_wrench.force).norm()
            + (a.tip_wrench.force - b.base_wrench.force).norm();
        let moment = (a.tip_wrench.moment - b.base_wrench.moment).norm();
        let frame = (reversed(&b.tip).rotation.inverse() * a.base.rotation).angle();
        let scale = a.weight.force.norm();
        assert!(shape < 1e-9, "n {n}: shape {shape:e}");
        assert!(
            force < 1e-7 * scale && moment < 1e-7 * scale * rod.length,
            "n {n}: {force:e} {moment:e}"
        );
        assert!(frame < 1e-8, "n {n}: frame {frame:e}");
        assert!(a.base_wrench.moment.norm() < 1e-8 * rod.bending_stiffness_y());
    }
}

/// A rod pinned at its base with a free tip is a pendulum: from level it swings to hang
/// straight along gravity (exactly, at any n: the hanging inextensible rod is straight and
/// L long), the pin carrying the weight, neutral (turning the hanging rod about the
/// vertical changes nothing: the one zero of H, every other direction stiff); started
/// standing up (an equilibrium, but unstable as a pendulum though the clamped rod under its
/// weight is stable, wL³/EI ≈ 1.3 < 7.84) it is turned over and found hanging.
#[test]
fn pinned_rod_with_a_free_tip_hangs_along_gravity_from_level_and_from_upright() {
    let rod = paper_rod(1.0, 1900.0);
    let zero = dead(Vector3::zeros(), Vector3::zeros());
    for (start, searched) in [(FRAC_PI_2, false), (0.0, true)] {
        let mut problem = Problem::new(rod, ElementModel::Thin, 30, zero);
        problem.base = BaseCondition::Pin;
        problem.gravity = G;
        problem.world_from_base = Isometry3::new(Vector3::zeros(), Vector3::new(0.0, start, 0.0));
        let s = solved(&problem);
        let hanging = (s.tip.translation.vector - Vector3::new(0.0, 0.0, -1.0)).norm();
        assert!(hanging < 1e-9, "start {start}: tip {:?}", s.tip.translation);
        let w = rod.mass_per_length() * 9.81;
        assert!((s.base_wrench.force - Vector3::new(0.0, 0.0, w)).norm() < 1e-9 * w);
        assert!(s.base_wrench.moment.norm() < 1e-9 * w);
        assert!(
            matches!(s.report.stability, Stability::Neutral { .. }),
            "{:?}",
            s.report.stability
        );
        assert_eq!(s.report.stable_branch_search, searched);
    }
}

/// A free base with a clamped tip is the cantilever clamped there, reversed: a heavy rod
/// held level at its tip droops as the same rod clamped level at its base.
#[test]
fn free_base_with_a_clamped_tip_is_the_reversed_cantilever() {
    let rod = paper_rod(1.0, 1900.0);
    // the tip at the origin, its tangent along −x: the rod lies along +x
    let tip = Isometry3::new(Vector3::zeros(), Vector3::new(0.0, -FRAC_PI_2, 0.0));
    let n = 30;
    let mut free = Problem::new(rod, ElementModel::Thin, n, TipCondition::Pose(tip));
    free.base = BaseCondition::Free;
    free.gravity = G;
    // the guess: drooping by about wL⁴/8EI, level
    free.world_from_base = Isometry3::new(
        Vector3::new(0.98, 0.0, -0.15),
        Vector3::new(0.0, -FRAC_PI_2, 0.0),
    );
    let a = solved(&free);
    let mut cantilever = Problem::new(
        rod,
        ElementModel::Thin,
        n,
        dead(Vector3::zeros(), Vector3::zeros()),
    );
    cantilever.world_from_base = reversed(&tip);
    cantilever.gravity = G;
    let b = solved(&cantilever);
    let shape = reversed_distance(&a, &b);
    let w = a.weight.force.norm();
    assert!(a.base_wrench.force.norm() < 1e-8 * w && a.base_wrench.moment.norm() < 1e-8 * w);
    assert!(shape < 1e-9, "shape {shape:e}");
    assert!((a.tip_wrench.force - b.base_wrench.force).norm() < 1e-7 * w);
}

/// A base on a carriage sliding along x held by a spring k = 1200EI/L³, the tip clamped
/// δ aside, at the height z_end(e) of the inextensible fixed–guided rod at offset e = 0.2 L
/// (elliptic integrals, `reference::guided`): the carriage travels s = P(e)/k with
/// δ = e + P(e)/k, P the fixed–guided rod's lateral force, and the base does not turn. To
/// the discretisation error, O(1/n²), with a large constant (measured err·n² ≈ 46): the
/// tip's height is the continuous rod's, the chain's shortening differs by O(1/n²), and the
/// inextensible rod turns that into an axial force that changes P.
#[test]
fn guided_base_on_a_spring_travels_to_the_fixed_guided_force() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let k = 1200.0 * ei;
    let e = 0.2;
    let exact = rodchain_reference::guided::fixed_guided(1.0, ei, e).expect("elastica");
    let travel = exact.lateral_force / k;
    let tip = Isometry3::translation(e + travel, 0.0, exact.z_end);
    for n in [20, 40] {
        let mut problem = Problem::new(rod, ElementModel::Thin, n, TipCondition::Pose(tip));
        problem.base = BaseCondition::Guide {
            axis: Vector3::x(),
            force: 0.0,
            stiffness: k,
        };
        let s = solved(&problem);
        let found = s.base.translation.vector;
        let err = (found - Vector3::new(travel, 0.0, 0.0)).norm() / travel;
        assert!(
            err < 70.0 / (n * n) as f64,
            "n {n}: travel {found:?}, exact {travel}"
        );
        assert!(s.base.rotation.angle() < 1e-12);
    }
}

/// A free base with a loaded tip is held nowhere: refused, naming the field.
#[test]
fn free_base_with_a_loaded_tip_is_refused_as_a_mechanism() {
    let mut problem = Problem::new(
        paper_rod(1.0, 0.0),
        ElementModel::Thin,
        10,
        dead(Vector3::x(), Vector3::zeros()),
    );
    problem.base = BaseCondition::Free;
    match solve(&problem, &SolveParams::default(), None) {
        Err(SolveError::Invalid { field, message }) => {
            assert_eq!(field, "base.hold");
            assert!(message.contains("mechanism"), "{message}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// The tip stiffness of a rod with a pinned base (the clamped rod's, less what the base's
/// turning takes off it) against central differences of whole pinned solves with the tip
/// target moved (h = 1e-5 rad or m: truncation O(h²)·|∂³W| ~ 1e-10 and the solves' rounding
/// 1e-8·|W|/h of the stiffness scale, far below the 1e-4 allowed; the clamped rod's own
/// stiffness differs by O(1)).
#[test]
fn pinned_base_tip_stiffness_matches_central_differences_of_pinned_solves() {
    let rod = paper_rod(1.0, 1900.0);
    let tip = Isometry3::from_parts(
        Translation3::new(0.3, 0.2, 0.8),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.4, -0.3, 0.2)),
    );
    let mut problem = Problem::new(rod, ElementModel::Thin, 20, TipCondition::Pose(tip));
    problem.base = BaseCondition::Pin;
    problem.gravity = G;
    let params = SolveParams {
        tip_stiffness: true,
        ..SolveParams::default()
    };
    let s = solve(&problem, &params, None).expect("solves");
    let k = s.tip_stiffness.expect("a held tip's stiffness");
    let quiet = SolveParams {
        assess_stability: false,
        ..SolveParams::default()
    };
    let h = 1e-5;
    let mut fd = nalgebra::Matrix6::zeros();
    for c in 0..6 {
        let mut w = nalgebra::Vector6::zeros();
        for sign in [1.0, -1.0] {
            let mut d = Vector3::zeros();
            d[c % 3] = sign * h;
            let moved = if c < 3 {
                Isometry3::from_parts(
                    tip.translation,
                    UnitQuaternion::from_scaled_axis(d) * tip.rotation,
                )
            } else {
                Isometry3::from_parts(Translation3::from(tip.translation.vector + d), tip.rotation)
            };
            let p = Problem {
                tip: TipCondition::Pose(moved),
                ..problem
            };
            let sp = solve(&p, &quiet, Some(&s.state)).expect("moved");
            w += sp.tip_wrench.as_vector() * (sign / (2.0 * h));
        }
        fd.set_column(c, &w);
    }
    let scale = fd.amax();
    let err = (k - fd).amax() / scale;
    assert!(err < 1e-4, "K {k:.4e}\nfd {fd:.4e}\nerror {err:e}");
    let clamped = Problem {
        base: BaseCondition::Clamp,
        world_from_base: s.base,
        ..problem
    };
    let kc = solve(&clamped, &params, None)
        .expect("clamped")
        .tip_stiffness
        .expect("K");
    assert!(
        (kc - fd).amax() / scale > 0.1,
        "the base's turning changes K"
    );
}
