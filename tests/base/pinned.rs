//! A rod pinned at both ends: compressed (the pinned–pinned elastica) and heavy (the
//! catenary with bending stiffness), against independent references.

use nalgebra::{Isometry3, Vector3};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, BaseCondition, Problem, SolveParams, Stability, TipCondition};
use rodchain_reference::kirchhoff::{Rod as KRod, ShootOptions};
use rodchain_reference::pinned::{hanging_between_pins, pinned_pinned_elastica, HangingRod};

use crate::common::{loglog_slope, paper_rod, planar_angle};

/// A rod pinned at the origin and at (0, 0, d), the base's rotation a guess turned by
/// `guess` about y.
fn pinned_pinned(rod: Rod, model: ElementModel, n: usize, d: f64, guess: f64) -> Problem {
    let mut problem = Problem::new(rod, model, n, TipCondition::Pin(Vector3::new(0.0, 0.0, d)));
    problem.base = BaseCondition::Pin;
    problem.world_from_base = Isometry3::new(Vector3::zeros(), Vector3::new(0.0, guess, 0.0));
    problem
}

/// The compressed pinned–pinned elastica at end rotation α = 1 rad (chord d from
/// `pinned_pinned_elastica`): the base turns to α (it started at 0.8 α) with zero base
/// moment, the end force is P = 4K(k)²EI/L², and both errors fall as 1/n². The measured
/// constants are err(α)·n² ≈ 0.042 and err(P)/P·n² ≈ 0.83; the bounds leave 50 % over
/// them, while a wrong base condition (a clamp's moment left, the wrong branch) is off
/// by O(1).
#[test]
fn pinned_pinned_elastica_end_rotation_and_force_converge_as_one_over_n_squared() {
    let alpha = 1.0;
    let (p, d) = pinned_pinned_elastica(alpha).expect("elastica");
    let rod = paper_rod(1.0, 0.0);
    let ei = rod.bending_stiffness_y();
    let (mut e_angle, mut e_force) = (Vec::new(), Vec::new());
    for n in [20, 40, 80] {
        let problem = pinned_pinned(rod, ElementModel::Planar, n, d, 0.8 * alpha);
        let s = solve(&problem, &SolveParams::default(), None).expect("solves");
        let angle = planar_angle(&s.base);
        let force = -s.tip_wrench.force.z * rod.length.powi(2) / ei;
        let n2 = (n * n) as f64;
        assert!((angle - alpha).abs() < 0.063 / n2, "n {n}: α {angle}");
        assert!((force - p).abs() / p < 1.25 / n2, "n {n}: P {force} vs {p}");
        assert!(
            s.base_wrench.moment.norm() < 1e-8 * ei,
            "{:?}",
            s.base_wrench
        );
        assert!(s.tip_wrench.moment.norm() < 1e-8 * ei);
        // the tip's angle mirrors the base's (the first mode is symmetric)
        assert!((planar_angle(&s.tip) + alpha).abs() < 0.063 / n2);
        assert!(
            matches!(s.report.stability, Stability::Stable { .. }),
            "{:?}",
            s.report.stability
        );
        e_angle.push((n, (angle - alpha).abs()));
        e_force.push((n, (force - p).abs()));
    }
    for (what, e) in [("α", e_angle), ("P", e_force)] {
        let slope = loglog_slope(&e);
        assert!((-2.2..-1.8).contains(&slope), "{what}: slope {slope}");
    }
}

/// A heavy rod (L = 1 m, ρ = 1000 kg/m³, radius r, Young's modulus E, G = E/3), its weight per
/// length w under g = 9.81, and the heavy-elastica shooting of it between pins `span` apart
/// (the same axial stiffness EA).
fn hanging_rod(radius: f64, youngs_modulus: f64, span: f64) -> (Rod, f64, HangingRod) {
    let rod = Rod {
        length: 1.0,
        section: Section::circle(radius),
        material: Material {
            youngs_modulus,
            shear_modulus: youngs_modulus / 3.0,
            density: 1000.0,
        },
    };
    let (ei, ea) = (
        rod.bending_stiffness_y(),
        rod.material.youngs_modulus * rod.section.area,
    );
    let w = rod.mass_per_length() * 9.81;
    let krod = KRod::isotropic(1.0, ei, rod.torsional_stiffness())
        .and_then(|r| r.with_strains(ea, f64::INFINITY, f64::INFINITY))
        .expect("rod");
    let exact =
        hanging_between_pins(&krod, w, span, 2, &ShootOptions::default()).expect("shooting");
    (rod, w, exact)
}

/// A catenary rod after cosseratbench's (L = 1 m, r = 1 cm, ρ = 1000 kg/m³, E = 1 MPa:
/// wL³/EI ≈ 390) hanging between pins 0.9 m apart, against the heavy-elastica shooting
/// (the same axial stiffness EA): base angle, the pins' forces and the sag. The errors
/// fall as 1/n² (measured constant below); the pins carry the weight wL by statics at
/// any n.
#[test]
fn heavy_rod_between_pins_matches_the_heavy_elastica_shooting() {
    let span = 0.9;
    let (rod, w, exact) = hanging_rod(0.01, 1e6, span);
    let sag = exact.centreline[1].x;
    let mut errors = Vec::new();
    for n in [25, 50, 100] {
        let mut problem = pinned_pinned(rod, ElementModel::PlanarExtensible, n, span, -0.5);
        problem.gravity = Vector3::new(-9.81, 0.0, 0.0);
        let s = solve(&problem, &SolveParams::default(), None).expect("solves");
        let angle = planar_angle(&s.base);
        let mid = s.shape[n / 2].x;
        let e = [
            (angle - exact.base_angle).abs(),
            (s.base_wrench.force - exact.base_force).norm() / (w * rod.length),
            (s.tip_wrench.force - exact.tip_force).norm() / (w * rod.length),
            (mid - sag).abs() / rod.length,
        ];
        // measured max(e)·n² ≈ 1.7–1.9 (the base angle's error)
        assert!(e.iter().all(|e| *e < 2.8 / (n * n) as f64), "n {n}: {e:?}");
        let vertical = s.base_wrench.force.x + s.tip_wrench.force.x;
        assert!((vertical - w * rod.length).abs() < 1e-9 * w, "{vertical}");
        assert!(
            s.report.stability.is_stable_or_neutral(),
            "{:?}",
            s.report.stability
        );
        errors.push((n, e.iter().copied().fold(0.0, f64::max)));
    }
    let slope = loglog_slope(&errors);
    assert!((-2.3..-1.7).contains(&slope), "slope {slope}: {errors:?}");
}

/// The suite's own catenary rod at its softest (r = 5 mm, E = 1e5 Pa: wL³/EI ≈ 1.6e4, nearly a
/// cable) between pins 0.6 m apart: from the straight rod at its full weight the base's outer
/// iteration finds no way, and the weight ramp (a quarter of it, then a half, …) does. Against
/// the heavy-elastica shooting at n = 50: the base angle and the pins' forces (measured
/// below), the weight carried by statics.
#[test]
fn a_nearly_cable_like_rod_between_pins_is_found_by_the_weight_ramp() {
    let span = 0.6;
    let (rod, w, exact) = hanging_rod(0.005, 1e5, span);
    let n = 50;
    let mut problem = pinned_pinned(rod, ElementModel::PlanarExtensible, n, span, -0.5);
    problem.gravity = Vector3::new(-9.81, 0.0, 0.0);
    let s = solve(&problem, &SolveParams::default(), None).expect("solves");
    let e = [
        (planar_angle(&s.base) - exact.base_angle).abs(),
        (s.base_wrench.force - exact.base_force).norm() / (w * rod.length),
        (s.tip_wrench.force - exact.tip_force).norm() / (w * rod.length),
    ];
    // measured: 1.7e-3 rad, 4.9e-4 and 4.9e-4 (the base angle's error·n² ≈ 4: the bending
    // layers at the pins are a few elements wide)
    assert!(e[0] < 3e-3 && e[1] < 1e-3 && e[2] < 1e-3, "{e:?}");
    let vertical = s.base_wrench.force.x + s.tip_wrench.force.x;
    assert!((vertical - w * rod.length).abs() < 1e-9 * w, "{vertical}");
}

/// The same elastica in the spatial thin model: the turn about the chord is a neutral
/// direction (nothing lies off the chord), so the base keeps the start's plane (the
/// buckled rod stays in x–z, the answer nearest the given frame) and the verdict is neutral;
/// the in-plane answer is the planar model's to 1e-9 (same chain, same equations).
#[test]
fn spatial_pinned_pinned_elastica_keeps_its_plane_and_is_neutral_about_the_chord() {
    let alpha = 1.0;
    let (_, d) = pinned_pinned_elastica(alpha).expect("elastica");
    let rod = paper_rod(1.0, 0.0);
    let planar = solve(
        &pinned_pinned(rod, ElementModel::Planar, 20, d, 0.8 * alpha),
        &SolveParams::default(),
        None,
    )
    .expect("planar");
    let s = solve(
        &pinned_pinned(rod, ElementModel::Thin, 20, d, 0.8 * alpha),
        &SolveParams::default(),
        None,
    )
    .expect("spatial");
    let off_plane = s.shape.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
    assert!(off_plane < 1e-9, "{off_plane:e}");
    assert!((planar_angle(&s.base) - planar_angle(&planar.base)).abs() < 1e-9);
    assert!(
        matches!(s.report.stability, Stability::Neutral { .. }),
        "{:?}",
        s.report.stability
    );
}
