//! Held tips at 0.999 L, 0.5 rad off the base's axis: a pin, and a clamp with the base's
//! orientation, at a distance the rod spans only by bending sharply near its held ends, so
//! that it stretches (extensible) and is taut: a tensioned rod whose bending is a boundary
//! layer of width √(EI/T). Against the Reissner shooting of the `rodchain-reference` crate
//! (extensible, continuous).

use std::time::Instant;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use rodchain::rod::ElementModel;
use rodchain::solve::{solve, Problem, SolveParams, TipCondition};

use super::common::paper_rod;
use super::reference::kirchhoff::{self, RodState, ShootOptions};

/// The angle of the target's direction from the base's axis \[rad\].
const ANGLE: f64 = 0.5;
/// The target's distance from the base over L.
const CHORD: f64 = 0.999;

fn target(length: f64) -> Vector3<f64> {
    Vector3::new(ANGLE.sin(), 0.0, ANGLE.cos()) * CHORD * length
}

fn problem(n: usize, pin: bool) -> Problem {
    let rod = paper_rod(0.3, 0.0);
    let t = target(rod.length);
    let tip = if pin {
        TipCondition::Pin(t)
    } else {
        TipCondition::Pose(Isometry3::from_parts(
            Translation3::from(t),
            UnitQuaternion::identity(),
        ))
    };
    Problem::new(rod, ElementModel::ThinExtensible, n, tip)
}

/// The continuous extensible rod from the base clamp to the target (λ moves it there from
/// (0, 0, L) along an arc about the base), with a moment-free tip (pin) or the base's orientation
/// (clamp): its tip force.
fn shooting(pin: bool) -> Vector3<f64> {
    let rod = paper_rod(0.3, 0.0);
    let (l, ei, gj, ea) = (
        rod.length,
        rod.bending_stiffness_y(),
        rod.torsional_stiffness(),
        rod.axial_stiffness(),
    );
    let reference = kirchhoff::Rod::isotropic(l, ei, gj)
        .and_then(|r| r.with_strains(ea, f64::INFINITY, f64::INFINITY))
        .expect("rod");
    let t = target(l);
    let start = Vector3::new(0.0, 0.0, l);
    // the tip along the arc of radius L(1 − λ(1 − CHORD)) turning by λ·ANGLE
    let on_path = move |lambda: f64| {
        let a = lambda * ANGLE;
        Vector3::new(a.sin(), 0.0, a.cos()) * l * (1.0 - lambda * (1.0 - CHORD))
    };
    let residual = move |lambda: f64, end: &RodState| {
        let p = (end.position - on_path(lambda)) / l;
        let r = if pin {
            end.moment * (l / ei)
        } else {
            super::reference::rotation_vector(&end.rotation)
        };
        Vector6::new(p.x, p.y, p.z, r.x, r.y, r.z)
    };
    // linear guess per unit λ: a cantilever's lateral tip force 3EI·Δx/L³ (a clamp's
    // 12EI·Δx/L³), the axial EA·Δz/L; the base moment of that force at the tip (half of it
    // between clamps)
    let d = t - start;
    let lateral = if pin { 3.0 } else { 12.0 } * ei * d.x / (l * l * l);
    let n0 = Vector3::new(lateral, 0.0, ea * d.z / l);
    let m0 = start.cross(&n0) * if pin { 1.0 } else { 0.5 };
    let options = ShootOptions {
        segments: 32,
        ..ShootOptions::default()
    };
    kirchhoff::shoot(&reference, &Vector3::zeros(), (n0, m0), &residual, &options)
        .unwrap_or_else(|e| panic!("shooting, pin {pin}: {e}"))
        .tip_force
}

/// Pin and clamp converge from the straight rod at n = 50 to 1600, each within 60
/// iterations, and at n = 200 their tip force is the shooting's within 1 %: the chain is a
/// second-order discretisation, its error falling 4× per doubling of n (measured 8 %,
/// 1.9 %, 0.45 %, 0.10 %, 0.022 % for the pin at n = 50 to 800 at kL = 24; 14 %, 3.3 %,
/// 0.81 %, 0.20 %, 0.051 % for the clamp at kL = 32).
#[test]
fn pin_and_pose_at_0999_length_converge_at_every_n_with_the_shootings_tension() {
    for pin in [true, false] {
        let reference = shooting(pin);
        let ei = paper_rod(0.3, 0.0).bending_stiffness_y();
        let kl = 0.3 * (reference.norm() / ei).sqrt();
        for n in [50, 100, 200, 400, 800, 1600] {
            let clock = Instant::now();
            let s = solve(&problem(n, pin), &SolveParams::default(), None)
                .unwrap_or_else(|e| panic!("pin {pin}, n = {n}: {e}"));
            let f = s.tip_wrench.force;
            let error = (f - reference).norm() / reference.norm();
            println!(
                "pin {pin:5} n = {n:4}: {:3} iterations, {:6.1} ms, |f| = {:8.3} N (shooting {:8.3}, kL = {kl:.1}), error {error:.1e}",
                s.report.iterations,
                clock.elapsed().as_secs_f64() * 1e3,
                f.norm(),
                reference.norm()
            );
            assert!(
                s.report.iterations <= 60,
                "pin {pin}, n = {n}: {} iterations",
                s.report.iterations
            );
            if n == 200 {
                assert!(
                    error < 1e-2,
                    "pin {pin}: tip force {f:?}, the shooting's {reference:?}"
                );
            }
        }
    }
}
