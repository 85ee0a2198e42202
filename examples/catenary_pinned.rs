//! A heavy rod hanging between two pins, nine catenary variants after cosseratbench's (L = 1 m,
//! r = 1 cm, ρ = 1000 kg/m³; the suite's moduli E = 1e5, 1e6, 1e7 Pa; spans 0.8, 0.9, 0.95 L;
//! the suite's own rod, r = 5 mm on spans 0.6–0.95 L, runs through the adapter: README, "The
//! cosseratbench suite"), solved with a
//! pinned base and a pinned tip and measured against the heavy-elastica shooting of
//! `rodchain-reference` (the same rod, extensible with EA = E·A).
//!
//! `cargo run --release --example catenary_pinned [n]` (default n = 50) prints, per variant,
//! wL³/EI, whether the solve converged, its Newton iterations (every clamped solve of the
//! base's outer iteration) and time, and the errors against the shooting: the base angle
//! [rad], the pins' forces (over wL) and the mid-span sag (over L).

use std::time::Instant;

use nalgebra::{Isometry3, Vector3};
use rodchain::rod::{ElementModel, Material, Rod, Section};
use rodchain::solve::{solve, BaseCondition, Problem, SolveParams, TipCondition};
use rodchain_reference::kirchhoff::{Rod as KRod, ShootOptions};
use rodchain_reference::pinned::hanging_between_pins;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(50);
    let g = 9.81;
    println!(
        "n = {n}, planar-extensible, pinned base (start 0.5 rad below the chord) and pinned tip"
    );
    println!();
    println!("| E [Pa] | span/L | wL³/EI | converged | iterations | time [ms] | base angle err [rad] | pin force err / wL | sag err / L |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for e in [1e5, 1e6, 1e7] {
        for span in [0.8, 0.9, 0.95] {
            let rod = Rod {
                length: 1.0,
                section: Section::circle(0.01),
                material: Material {
                    youngs_modulus: e,
                    shear_modulus: e / 3.0,
                    density: 1000.0,
                },
            };
            let w = rod.mass_per_length() * g;
            let ei = rod.bending_stiffness_y();
            let mut problem = Problem::new(
                rod,
                ElementModel::PlanarExtensible,
                n,
                TipCondition::Pin(Vector3::new(0.0, 0.0, span)),
            );
            problem.base = BaseCondition::Pin;
            problem.world_from_base =
                Isometry3::new(Vector3::zeros(), Vector3::new(0.0, -0.5, 0.0));
            problem.gravity = Vector3::new(-g, 0.0, 0.0);
            let start = Instant::now();
            let solved = solve(&problem, &SolveParams::default(), None);
            let ms = start.elapsed().as_secs_f64() * 1e3;
            let krod = KRod::isotropic(1.0, ei, rod.torsional_stiffness())
                .and_then(|r| r.with_strains(e * rod.section.area, f64::INFINITY, f64::INFINITY));
            let exact =
                krod.and_then(|r| hanging_between_pins(&r, w, span, 2, &ShootOptions::default()));
            let head = format!("| {e:.0e} | {span} | {:.0} |", w / ei);
            match (solved, exact) {
                (Ok(s), Ok(x)) => {
                    let t = s.base.rotation * Vector3::z();
                    let angle = t.x.atan2(t.z);
                    let force = (s.base_wrench.force - x.base_force)
                        .norm()
                        .max((s.tip_wrench.force - x.tip_force).norm())
                        / w;
                    let sag = (s.shape[n / 2].x - x.centreline[1].x).abs();
                    println!(
                        "{head} yes | {} | {ms:.0} | {:.1e} | {force:.1e} | {sag:.1e} |",
                        s.report.iterations,
                        (angle - x.base_angle).abs()
                    );
                }
                (Ok(s), Err(r)) => println!(
                    "{head} yes | {} | {ms:.0} | shooting failed: {r} | | |",
                    s.report.iterations
                ),
                (Err(err), _) => println!("{head} no: {err} | | {ms:.0} | | | |"),
            }
        }
    }
}
