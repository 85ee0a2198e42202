//! Accuracy against independent references: the elliptic-integral elastica, the circle of
//! a pure moment, the helix of a pure couple and the fixed–guided rod, each derived in
//! the `rodchain-reference` crate (`reference/`) without any of the solver's code; and the
//! 1/n² convergence order.

use rodchain_reference as reference;

mod common;
#[path = "accuracy/richardson.rs"]
mod richardson;
#[path = "accuracy/tolerance.rs"]
mod tolerance;

use std::f64::consts::PI;

use common::{dead, loglog_slope, paper_rod, planar_angle, solved};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rodchain::rod::ElementModel;
use rodchain::solve::TipCondition;

const NS: [usize; 5] = [10, 20, 40, 80, 160];

/// |p_chain(n) − p_elastica| / L for a planar cantilever under a dead tip force of load
/// parameter α = PL²/EI at angle β to the rod's axis.
fn cantilever_error(alpha: f64, beta: f64, model: ElementModel, n: usize) -> f64 {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let p = alpha * ei / (rod.length * rod.length);
    let (fx, fz) = (p * beta.sin(), p * beta.cos());
    let exact =
        reference::elastica::cantilever_tip_force(rod.length, ei, fx, fz).expect("elastica");
    let s = solved(
        rod,
        model,
        n,
        dead(Vector3::new(fx, 0.0, fz), Vector3::zeros()),
    );
    (s.tip.translation.vector - exact.position).norm() / rod.length
}

#[test]
fn tip_deflection_matches_elastica_at_alpha_10_within_5e_4_at_n_50() {
    // An ideal second-order chain has error c/n²; the figure asked for is 5e-4·L at n = 50.
    let err = cantilever_error(10.0, PI / 2.0, ElementModel::Planar, 50);
    assert!(err < 5e-4, "tip error {err:e}·L at n = 50");
    // the spatial models give the same planar answer (thin) or a better one (full: shear joints)
    let thin = cantilever_error(10.0, PI / 2.0, ElementModel::Thin, 50);
    assert!(
        (thin - err).abs() < 1e-12,
        "thin {thin:e} vs planar {err:e}"
    );
    let full = cantilever_error(10.0, PI / 2.0, ElementModel::Full, 50);
    assert!(full < 5e-4, "full model tip error {full:e}·L");
}

#[test]
fn tip_deflection_matches_elastica_from_alpha_half_to_50_perpendicular_and_at_135_degrees() {
    for (alpha, beta) in [
        (0.5, 90.0),
        (2.0, 90.0),
        (10.0, 90.0),
        (50.0, 90.0),
        (0.5, 135.0),
        (10.0, 135.0),
        (50.0, 135.0),
    ] {
        let err = cantilever_error(alpha, beta * PI / 180.0, ElementModel::Planar, 50);
        // c/n² with c ≈ 0.4 at α = 10; stiffer curvature at α = 50 raises c to ≈ 2.
        assert!(
            err < 1.5e-3,
            "α = {alpha}, β = {beta}°: tip error {err:e}·L at n = 50"
        );
    }
}

#[test]
fn tip_rotation_passes_90_degrees_under_a_135_degree_force() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let beta = 135f64.to_radians();
    let p = 10.0 * ei;
    let exact = reference::elastica::cantilever_tip_force(1.0, ei, p * beta.sin(), p * beta.cos())
        .expect("elastica");
    let s = solved(
        rod,
        ElementModel::Planar,
        80,
        dead(
            Vector3::new(p * beta.sin(), 0.0, p * beta.cos()),
            Vector3::zeros(),
        ),
    );
    let angle = planar_angle(&s.tip);
    assert!(
        exact.angle > PI / 2.0 && angle > PI / 2.0,
        "angles {angle} (chain), {} (exact)",
        exact.angle
    );
    assert!(
        (angle - exact.angle).abs() < 1e-3,
        "tip angle {angle} vs {}",
        exact.angle
    );
}

#[test]
fn cantilever_error_falls_as_one_over_n_squared() {
    let points: Vec<(usize, f64)> = NS
        .iter()
        .map(|&n| (n, cantilever_error(10.0, PI / 2.0, ElementModel::Planar, n)))
        .collect();
    let slope = loglog_slope(&points);
    assert!((slope + 2.0).abs() < 0.2, "slope {slope} from {points:?}");
}

#[test]
fn pure_moment_rolls_the_rod_into_half_and_full_circles() {
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    for model in [ElementModel::Planar, ElementModel::Thin] {
        // full circle: the chain's boundary points lie on one circle, so it closes exactly
        let s = solved(
            rod,
            model,
            40,
            dead(Vector3::zeros(), Vector3::new(0.0, 2.0 * PI * ei, 0.0)),
        );
        let exact =
            reference::elastica::pure_moment_circle(1.0, ei, 2.0 * PI * ei).expect("circle");
        assert!(
            (s.tip.translation.vector - exact.position).norm() < 1e-12,
            "{model}: full circle tip {:?}",
            s.tip.translation
        );
        let turned = (s.tip.rotation.angle()).abs();
        assert!(
            turned < 1e-9,
            "{model}: full circle tip rotation {turned} rad from identity"
        );
    }
    let mut points = Vec::new();
    for n in NS {
        let s = solved(
            rod,
            ElementModel::Planar,
            n,
            dead(Vector3::zeros(), Vector3::new(0.0, PI * ei, 0.0)),
        );
        let exact = reference::elastica::pure_moment_circle(1.0, ei, PI * ei).expect("circle");
        points.push((n, (s.tip.translation.vector - exact.position).norm()));
        assert!(
            (planar_angle(&s.tip).abs() - PI).abs() < 1e-9,
            "half circle tip angle"
        );
    }
    let slope = loglog_slope(&points);
    assert!(
        (slope + 2.0).abs() < 0.2,
        "half circle: slope {slope} from {points:?}"
    );
}

/// |p_chain(n) − p_helix| / L for the 1.5-turn helix of a pure couple on an isotropic rod.
fn helix_error(n: usize) -> f64 {
    let rod = paper_rod(1.0, 0.0);
    let (ei, gj) = (rod.bending_stiffness_y(), rod.torsional_stiffness());
    let m = reference::helix::one_and_a_half_turn_moment(1.0, ei, gj);
    let exact = reference::helix::pure_couple(1.0, ei, gj, m).expect("helix");
    let s = solved(rod, ElementModel::Thin, n, dead(Vector3::zeros(), m));
    (s.tip.translation.vector - exact.position).norm()
}

#[test]
fn helix_tip_within_2e_3_at_n_50_and_second_order() {
    let err = helix_error(50);
    assert!(err < 2e-3, "1.5-turn helix: tip error {err:e}·L at n = 50");
    let points: Vec<(usize, f64)> = NS.iter().map(|&n| (n, helix_error(n))).collect();
    let slope = loglog_slope(&points);
    assert!(
        (slope + 2.0).abs() < 0.2,
        "helix: slope {slope} from {points:?}"
    );
}

/// The guide problem at (x_g, 0, z_g) against the antisymmetric fixed–guided closed form.
fn guide_errors(x_g: f64, z_g: f64, model: ElementModel, n: usize) -> (f64, f64, f64) {
    let rod = paper_rod(0.1, 0.0);
    let ei = rod.bending_stiffness_y();
    let exact = reference::guided::fixed_guided_through(ei, x_g, z_g).expect("fixed-guided");
    let guide = Isometry3::from_parts(Translation3::new(x_g, 0.0, z_g), UnitQuaternion::identity());
    let s = solved(
        rod,
        model,
        n,
        TipCondition::Guide {
            world_from_guide: guide,
            total_length: 0.115,
        },
    );
    let l = s.state.length;
    (
        (l - exact.effective_length).abs() / exact.effective_length,
        (s.tip_wrench.force.x - exact.lateral_force).abs() / exact.lateral_force.abs(),
        (s.tip_wrench.moment.y - exact.moment).abs() / exact.moment.abs(),
    )
}

#[test]
fn guide_effective_length_matches_fixed_guided_closed_form_within_5e_4() {
    for (x_g, z_g) in [(0.01, 0.08), (0.03, 0.075), (0.05, 0.06)] {
        for model in [ElementModel::Planar, ElementModel::Thin] {
            let (el, ef, em) = guide_errors(x_g, z_g, model, 50);
            assert!(
                el < 5e-4,
                "{model} guide at ({x_g}, {z_g}): effective length error {el:e}"
            );
            assert!(
                ef < 5e-3 && em < 5e-3,
                "{model} guide: force error {ef:e}, moment error {em:e}"
            );
        }
    }
}

#[test]
fn guide_effective_length_error_falls_as_one_over_n_squared() {
    let points: Vec<(usize, f64)> = NS
        .iter()
        .map(|&n| (n, guide_errors(0.03, 0.075, ElementModel::Planar, n).0))
        .collect();
    let slope = loglog_slope(&points);
    assert!(
        (slope + 2.0).abs() < 0.2,
        "guide: slope {slope} from {points:?}"
    );
}
