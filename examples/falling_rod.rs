//! Drops two free 0.1 kg balls joined by a heavy clamped steel rod (158 g, with its weight) without joints or floor, and measures whether they fall together at g without turning or separating.
//!
//! `cargo run --release --example falling_rod`: 1 s of free fall at dt = 1/60 and 1/240
//! with `rodchain simulate`'s 32 substeps × 8 sweeps, the scene built with
//! `RodLinkBuilder::clamp` as `docs/from-rust.md` and the `Rods` docs show. The rod's mass
//! is lumped into the balls (`docs/coupling.md`, "The rod's own mass"): a = g. Without it the
//! rod's weight alone would pull them down at g (1 + m_rod/(m_a + m_b)): the last row, with
//! `Rods::lump_mass = false`. The lumping leaves
//! a turn of the bodies, θ = wL³/(48EI) at rest in the falling frame, up to twice that for
//! each body and four times between them (`Fall::turn_bound`), printed next to the measured
//! turns.

#[path = "scenes/motion.rs"]
mod motion;

use motion::{dt_label, fall, G};

fn main() {
    println!("| dt (s) | rod mass lumped | m_rod / (m_a + m_b) | a of each body (m/s²) | (mean a − g)/g | weight without mass: a (m/s²) | largest turn (rad) | largest relative turn (rad) | turn bound 2θ / 4θ (rad) | separation change (m) | failed rod steps | a = g within 1e-3 |");
    println!("|---|---|---:|---|---:|---:|---:|---:|---|---:|---:|---|");
    for (dt, lump) in [(1.0 / 60.0, true), (1.0 / 240.0, true), (1.0 / 60.0, false)] {
        let f = match fall(dt, 32, 8, 1.0, lump) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("falling_rod: {e}");
                std::process::exit(2);
            }
        };
        let mean = 0.5 * (f.accelerations[0] + f.accelerations[1]);
        let error = (mean - G) / G;
        println!(
            "| {} | {} | {:.3} | {:.5}, {:.5} | {:.1e} | {:.4} | {:.2e} | {:.2e} | {:.1e} / {:.1e} | {:.1e} | {} | {} |",
            dt_label(f.dt),
            if f.lumped { "yes" } else { "no (`Rods::lump_mass = false`)" },
            f.mass_ratio,
            f.accelerations[0],
            f.accelerations[1],
            error,
            f.weight_without_mass,
            f.rotation,
            f.relative_rotation,
            2.0 * f.turn_bound,
            4.0 * f.turn_bound,
            f.separation_change,
            f.failed,
            if error.abs() <= 1e-3 { "pass" } else { "FAIL" },
        );
    }
}
