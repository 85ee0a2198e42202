//! Slender strips past lateral–torsional buckling (issue 22): under a dead tip force along
//! its stiff bending direction, a strip of aspect ratio b/h buckles sideways and twists
//! above P_cr = 4.013·√(EI_x·GJ)/L² (Timoshenko & Gere §6.2, the cantilever with a tip load
//! at the centroid). The stable-branch search leaves the planar saddle along its lowest
//! mode and descends, patiently, onto the buckled state, which a Kirchhoff shooting of the
//! reference crate confirms.

use nalgebra::{Vector3, Vector6};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, Problem, SolveParams, Stability};

use super::common::dead;
use super::reference::kirchhoff::{self, ShootOptions};

/// A steel strip 1 m long, h = 1 mm thick and b = ratio·h wide (its wide side across x:
/// the weak bending is about x), J = bh³/3·(1 − 0.63h/b) (Roark), and its P_cr.
fn strip(ratio: f64) -> (Rod, f64) {
    let h = 1e-3;
    let b = ratio * h;
    let (ixx, iyy) = (b * h.powi(3) / 12.0, h * b.powi(3) / 12.0);
    let j = b * h.powi(3) / 3.0 * (1.0 - 0.63 * h / b);
    let rod = Rod {
        length: 1.0,
        section: Section::general(b * h, ixx, iyy, j),
        material: Material {
            youngs_modulus: 200e9,
            shear_modulus: 80e9,
            density: 0.0,
        },
    };
    let pcr = 4.013 * (rod.bending_stiffness_x() * rod.torsional_stiffness()).sqrt();
    (rod, pcr)
}

/// The buckled state's tip by Kirchhoff shooting (multiple shooting, RK4 with Richardson,
/// no code shared with the solver), the load path λ·f + λ(1 − λ)·δ·|f|·e_y leaving the
/// planar branch by a lateral imperfection that vanishes at λ = 1 (side: the sign of δ).
fn shooting(rod: &Rod, force: Vector3<f64>, side: f64) -> Vector3<f64> {
    let kr = kirchhoff::Rod::new(
        rod.length,
        rod.bending_stiffness_x(),
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
    )
    .expect("rod");
    let (l, e) = (rod.length, kr.ei_ref());
    let imperfection = Vector3::y() * (0.05 * side * force.norm());
    let residual = move |lambda: f64, end: &kirchhoff::RodState| {
        let load = force * lambda + imperfection * (lambda * (1.0 - lambda));
        let rf = (end.force - load) * (l * l / e);
        let rm = end.moment * (l / e);
        Vector6::new(rf.x, rf.y, rf.z, rm.x, rm.y, rm.z)
    };
    let guess = (force, Vector3::z().cross(&force) * l);
    kirchhoff::shoot(
        &kr,
        &Vector3::zeros(),
        guess,
        &residual,
        &ShootOptions::default(),
    )
    .expect("shooting")
    .tip_position
}

/// Strips of b/h = 30, 50 and 100 at 1.05, 1.2, 2 and 3·P_cr (thin, n = 60, from the
/// straight rod, default parameters): every one `stable`, its tip within 1e-3·L of the
/// shooting (measured 1.5e-4 to 3.2e-4: the chain's 1/n² error), in at most 250 iterations
/// (measured 24 to 201). Before, b/h = 30 from 3·P_cr, 50 from 1.2 and 100 from 1.05 ended
/// `unstable` in the planar state: each restart of the stable-branch search had one
/// continuation step's 25 iterations.
///
/// Prints the table of `docs/hard-cases.md` ("Slender strips past lateral–torsional
/// buckling").
#[test]
fn slender_strips_past_lateral_torsional_buckling_find_the_stable_buckled_state() {
    println!("| b/h | P / P_cr | result | iterations | tip / L | shooting | distance / L |");
    println!("|---:|---:|---|---:|---|---|---:|");
    for ratio in [30.0, 50.0, 100.0] {
        let (rod, pcr) = strip(ratio);
        for factor in [1.05, 1.2, 2.0, 3.0] {
            let force = Vector3::new(factor * pcr, 0.0, 0.0);
            let problem = Problem::new(rod, ElementModel::Thin, 60, dead(force, Vector3::zeros()));
            let what = format!("b/h = {ratio}, {factor}·P_cr");
            let s = solve(&problem, &SolveParams::default(), None)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let tip = s.tip.translation.vector;
            let exact = shooting(&rod, force, tip.y.signum());
            let error = (tip - exact).norm() / rod.length;
            let stable = matches!(s.report.stability, Stability::Stable { .. });
            println!(
                "| {ratio} | {factor} | {} | {} | ({:.4}, {:.4}, {:.4}) | ({:.4}, {:.4}, {:.4}) | {error:.1e} |",
                if stable { "stable" } else { "not stable" },
                s.report.iterations,
                tip.x, tip.y, tip.z, exact.x, exact.y, exact.z
            );
            assert!(stable, "{what}: {:?}", s.report.stability);
            assert!(error < 1e-3, "{what}: tip {tip:?}, shooting {exact:?}");
            assert!(
                s.report.iterations <= 250,
                "{what}: {} iterations",
                s.report.iterations
            );
        }
    }
}
