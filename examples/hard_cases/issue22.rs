//! The hard_cases example's rows of issue 22: helices under a dead force and couple,
//! whose load path folds (pseudo-arclength continuation), and slender strips past
//! lateral–torsional buckling, each against its reference.

use std::f64::consts::PI;

use nalgebra::Vector3;
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::Problem;
use rodchain_reference as reference;

use super::{dead, Row};

/// A strip's buckled tip by Kirchhoff shooting, the load path λf + λ(1 − λ)·0.05·|f|·e_y
/// leaving the planar branch towards `side` (as in tests/hard_cases/strips.rs).
fn strip_shooting(rod: &Rod, force: Vector3<f64>, side: f64) -> Vector3<f64> {
    use reference::kirchhoff::{self, RodState, ShootOptions};
    let Ok(kr) = kirchhoff::Rod::new(
        rod.length,
        rod.bending_stiffness_x(),
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
    ) else {
        return Vector3::repeat(f64::NAN);
    };
    let (l, e) = (rod.length, kr.ei_ref());
    let imperfection = Vector3::y() * (0.05 * side * force.norm());
    let residual = move |lambda: f64, end: &RodState| {
        let load = force * lambda + imperfection * (lambda * (1.0 - lambda));
        let rf = (end.force - load) * (l * l / e);
        let rm = end.moment * (l / e);
        nalgebra::Vector6::new(rf.x, rf.y, rf.z, rm.x, rm.y, rm.z)
    };
    let guess = (force, Vector3::z().cross(&force) * l);
    kirchhoff::shoot(
        &kr,
        &Vector3::zeros(),
        guess,
        &residual,
        &ShootOptions::default(),
    )
    .map_or(Vector3::repeat(f64::NAN), |s| s.tip_position)
}

/// Adds the rows of issue 22 (`rod` the glass-fibre rod, its EI and GJ).
pub(super) fn push_rows(rows: &mut Vec<Row>, rod: Rod, ei: f64, gj: f64) {
    // Kirchhoff's helix of N turns about an axis tilted ϑ from the clamp's, held by the dead
    // force P = C·w·k and couple EI·w·k + C·e₃ (w = 2πN/L, α = PL²/EI;
    // tests/hard_cases/helices.rs): the proportional load path folds on the way
    for (turns, tilt, alpha) in [(2.0, 30.0, 50.0), (3.0, 60.0, 70.0)] {
        let theta = f64::to_radians(tilt);
        let k = Vector3::new(theta.sin(), 0.0, theta.cos());
        let w = 2.0 * PI * turns;
        let c = alpha * ei / w;
        let case: &'static str = Box::leak(
            format!("{turns}-turn helix tilted {tilt}°: dead force α = {alpha} and couple")
                .into_boxed_str(),
        );
        rows.push(Row {
            case,
            problem: Problem::new(
                rod,
                ElementModel::Thin,
                50,
                dead(k * (c * w), k * (ei * w) + Vector3::z() * c),
            ),
            check: Box::new(move |s| {
                let n = s.shape.len() - 1;
                let off = s
                    .shape
                    .iter()
                    .enumerate()
                    .skip(1)
                    .map(|(i, p)| {
                        let at = i as f64 / n as f64;
                        reference::helix::pure_couple(at, ei, gj, k * (w * ei))
                            .map_or(f64::INFINITY, |h| (p.coords - h.position).norm())
                    })
                    .fold(0.0, f64::max);
                (
                    format!(
                        "centreline off the helix / L ({} turning points)",
                        s.report.turning_points.len()
                    ),
                    0.0,
                    off,
                )
            }),
            reference: "Kirchhoff's helix (closed form)",
        });
    }
    // the 2-turn helix tilted 60° at α = 50: the load path reaches λ = 1 first on another
    // equilibrium (the helix is its second arrival, past a turning point at λ ≈ 1.0006;
    // tests/hard_cases/helix_arrivals.rs), checked against a shooting
    {
        let theta = f64::to_radians(60.0);
        let k = Vector3::new(theta.sin(), 0.0, theta.cos());
        let w = 2.0 * PI * 2.0;
        let c = 50.0 * ei / w;
        let (force, couple) = (k * (c * w), k * (ei * w) + Vector3::z() * c);
        rows.push(Row {
            case:
                "2-turn helix tilted 60°: dead force α = 50 and couple (the path's first arrival)",
            problem: Problem::new(rod, ElementModel::Thin, 50, dead(force, couple)),
            check: Box::new(move |s| {
                let tip = s.tip.translation.vector;
                let off = reference::dead_tip::clamped_tip(ei, gj, force, couple, tip)
                    .map_or(f64::INFINITY, |p| (p - tip).norm());
                (
                    format!(
                        "tip off the shooting's / L ({} turning points)",
                        s.report.turning_points.len()
                    ),
                    0.0,
                    off,
                )
            }),
            reference: "Kirchhoff shooting (from the solution's tip)",
        });
    }
    // slender steel strips (h = 1 mm, b = ratio·h) under a dead tip force along their stiff
    // bending direction, past P_cr = 4.013·√(EI_x·GJ)/L² (tests/hard_cases/strips.rs)
    for (ratio, factor) in [(50.0, 1.2), (100.0, 3.0)] {
        let (h, b) = (1e-3, ratio * 1e-3);
        let (ixx, iyy) = (b * h * h * h / 12.0, h * b * b * b / 12.0);
        let j = b * h * h * h / 3.0 * (1.0 - 0.63 * h / b);
        let steel = Rod {
            length: 1.0,
            section: Section::general(b * h, ixx, iyy, j),
            material: Material {
                youngs_modulus: 200e9,
                shear_modulus: 80e9,
                density: 0.0,
            },
        };
        let pcr = 4.013 * (steel.bending_stiffness_x() * steel.torsional_stiffness()).sqrt();
        let force = Vector3::new(factor * pcr, 0.0, 0.0);
        let case: &'static str = Box::leak(
            format!("strip b/h = {ratio} at {factor}·P_cr (lateral–torsional)").into_boxed_str(),
        );
        rows.push(Row {
            case,
            problem: Problem::new(steel, ElementModel::Thin, 60, dead(force, Vector3::zeros())),
            check: Box::new(move |s| {
                let tip = s.tip.translation.vector;
                let exact = strip_shooting(&steel, force, tip.y.signum());
                (
                    "tip off the shooting's / L".into(),
                    0.0,
                    (tip - exact).norm(),
                )
            }),
            reference: "Kirchhoff shooting (buckled branch)",
        });
    }
}
