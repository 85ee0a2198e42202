//! Heavy cables between a clamp and a pin (issue 18, "Robustness"): the suite's softest
//! catenary rods (L = 1 m, r = 5 mm, ρ = 1000 kg/m³, G = E/3; E = 1e5 Pa on a span of
//! 0.8·L, wL³/EI ≈ 1.6e4, and E = 1e6 Pa on 0.95·L, 1.6e3), clamped at one end and pinned
//! at the other, against the heavy-elastica shooting of the reference crate
//! (`clamped_and_pinned`, the same axial stiffness EA). Before (the previous build's
//! `rodchain solve`, base angles −0.8 to 0.4 rad): with a clamped base the full model
//! diverged at n = 20 at every angle and took 279–400 iterations at n = 50–200, the other
//! models 97–139 (the spring stages left the pin 0.38·L off, too far for the exact
//! iteration, and a restart rescued it); with a pinned base planar- and thin-extensible
//! diverged at n = 20, and E = 1e6 Pa took up to 433 at n = 50–100.

use nalgebra::{Isometry3, Vector3};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, BaseCondition, Problem, SolveParams, TipCondition};
use rodchain_reference::kirchhoff::{Rod as KRod, ShootOptions};
use rodchain_reference::pinned::{clamped_and_pinned, ClampedPinnedRod};

/// The two cables: (E, span / L).
const CABLES: [(f64, f64); 2] = [(1e5, 0.8), (1e6, 0.95)];

const MODELS: [ElementModel; 3] = [
    ElementModel::PlanarExtensible,
    ElementModel::ThinExtensible,
    ElementModel::Full,
];

fn cable(youngs_modulus: f64) -> Rod {
    Rod {
        length: 1.0,
        section: Section::circle(0.005),
        material: Material {
            youngs_modulus,
            shear_modulus: youngs_modulus / 3.0,
            density: 1000.0,
        },
    }
}

/// The shooting of `rod` clamped at base angle γ (tangent (sin γ, 0, cos γ)) and pinned at
/// (0, 0, span), gravity along −x: its end forces and the clamp's moment (its centreline,
/// integrated in one pass from the base, loses the digits a tensioned cable amplifies as
/// e^(kL), and is not compared). Multiple shooting on 8 segments, else 16 or 32 (the
/// softest cable needs 16).
fn shooting(rod: &Rod, span: f64, gamma: f64) -> (f64, ClampedPinnedRod) {
    let (ei, ea) = (
        rod.bending_stiffness_y(),
        rod.material.youngs_modulus * rod.section.area,
    );
    let krod = KRod::isotropic(rod.length, ei, rod.torsional_stiffness())
        .and_then(|r| r.with_strains(ea, f64::INFINITY, f64::INFINITY))
        .expect("rod");
    let w = rod.mass_per_length() * 9.81;
    let mut exact = Err(None);
    for segments in [8, 16, 32] {
        let opts = ShootOptions {
            segments,
            steps: 256 * segments,
            ..ShootOptions::default()
        };
        match clamped_and_pinned(&krod, w, span, gamma, 2, &opts) {
            Ok(x) => {
                exact = Ok(x);
                break;
            }
            Err(err) => {
                exact = Err(Some(err));
            }
        }
    }
    let exact = exact.expect("shooting");
    (w, exact)
}

/// A clamp at the base (angle γ = −0.4 rad) and a pin at (0, 0, span): converged in every
/// model at n = `ns`, the clamp's moment (over wL²) and both forces (over wL) within
/// [`bound`] of the shooting.
fn clamped_base_cables(ns: &[usize]) {
    let gamma = -0.4;
    for (e, span) in CABLES {
        let rod = cable(e);
        for &n in ns {
            let (w, exact) = shooting(&rod, span, gamma);
            for model in MODELS {
                let what = format!("E {e:e}, span {span}, {model}, n {n}");
                let mut problem = Problem::new(
                    rod,
                    model,
                    n,
                    TipCondition::Pin(Vector3::new(0.0, 0.0, span)),
                );
                problem.world_from_base =
                    Isometry3::new(Vector3::zeros(), Vector3::new(0.0, gamma, 0.0));
                problem.gravity = Vector3::new(-9.81, 0.0, 0.0);
                let s = solve(&problem, &SolveParams::default(), None)
                    .unwrap_or_else(|err| panic!("{what}: {err}"));
                let wl = w * rod.length;
                let errors = [
                    (s.base_wrench.moment - exact.base_moment).norm() / (wl * rod.length),
                    (s.base_wrench.force - exact.base_force).norm() / wl,
                    (s.tip_wrench.force - exact.tip_force).norm() / wl,
                ];
                let worst = errors.iter().copied().fold(0.0, f64::max);
                println!(
                    "{what}: {} iterations, largest error {worst:.1e}",
                    s.report.iterations
                );
                assert!(worst < bound(model, n), "{what}: {errors:?}");
            }
        }
    }
}

/// The largest relative error allowed at n: C/n² plus a floor. Planar-extensible and
/// thin-extensible are the shooting's Kirchhoff rod (with EA): measured max·n² 2.0–6.2 at
/// n = 20–100, and ≤ 7e-5 at n = 400–800, where the shooting's own accuracy and the
/// boundary layers' higher orders take over, so 10/n² + 1e-4. The full model adds shear
/// (κGA), which the shooting lacks: measured 0.10 at n = 20 (E = 1e5 Pa), 2–4e-4 at
/// n = 400–800, which it does not fall below, so 50/n² + 5e-4. A wrong branch or a pin
/// force not carrying the weight would be O(1).
fn bound(model: ElementModel, n: usize) -> f64 {
    let n2 = (n * n) as f64;
    match model {
        ElementModel::Full => 50.0 / n2 + 5e-4,
        _ => 10.0 / n2 + 1e-4,
    }
}

#[test]
fn heavy_cables_between_a_clamped_base_and_a_pin_match_the_shooting() {
    clamped_base_cables(&[20, 100, 400]);
}

#[test]
#[ignore = "n = 800 in three models: seconds"]
fn heavy_cables_between_a_clamped_base_and_a_pin_at_n_800() {
    clamped_base_cables(&[800]);
}

/// The same cables with the ends swapped: a pinned base at the origin (the start 0.4 rad
/// below the chord) and a clamped tip at (0, 0, span) along the chord. Reflected in the
/// plane z = span/2 and read from the other end, it is the shooting's clamp at γ = 0 and
/// pin, a force (f_x, f_y, −f_z): the pins' forces within [`bound`], the base moment zero.
#[test]
fn heavy_cables_between_a_pinned_base_and_a_clamp_match_the_shooting() {
    for (e, span) in CABLES {
        let rod = cable(e);
        for n in [20, 100] {
            let (w, exact) = shooting(&rod, span, 0.0);
            let flip = |f: &Vector3<f64>| Vector3::new(f.x, f.y, -f.z);
            for model in MODELS {
                let what = format!("pinned base, E {e:e}, span {span}, {model}, n {n}");
                let mut problem = Problem::new(
                    rod,
                    model,
                    n,
                    TipCondition::Pose(Isometry3::translation(0.0, 0.0, span)),
                );
                problem.base = BaseCondition::Pin;
                problem.world_from_base =
                    Isometry3::new(Vector3::zeros(), Vector3::new(0.0, -0.4, 0.0));
                problem.gravity = Vector3::new(-9.81, 0.0, 0.0);
                let s = solve(&problem, &SolveParams::default(), None)
                    .unwrap_or_else(|err| panic!("{what}: {err}"));
                let wl = w * rod.length;
                let errors = [
                    (s.base_wrench.force - flip(&exact.tip_force)).norm() / wl,
                    (s.tip_wrench.force - flip(&exact.base_force)).norm() / wl,
                ];
                let worst = errors.iter().copied().fold(0.0, f64::max);
                println!(
                    "{what}: {} iterations, largest error {worst:.1e}",
                    s.report.iterations
                );
                assert!(worst < bound(model, n), "{what}: {errors:?}");
                assert!(s.base_wrench.moment.norm() < 1e-6 * wl * rod.length);
            }
        }
    }
}
